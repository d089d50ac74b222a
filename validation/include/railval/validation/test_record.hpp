#pragma once
// A test record as wheel forces: read, and converted in memory when it holds
// strain (with the calibration named beside it), as `railval compare` and
// `railval identify` take them.

#include <filesystem>
#include <optional>
#include <utility>

#include "railval/acquisition/input_error.hpp"
#include "railval/acquisition/record.hpp"

namespace railval::validation {

// True when the record has bridge strain channels (W<n>.<side>.eps_P/eps_Q).
bool holds_strain(const acquisition::RecordHeader& header);

// Reads `record`; a strain record is converted with `calibration` (its
// offsets measured over zero_from_s [s] when given). Throws InputError at
// `where` (the manifest or setup, its line) for a strain record without a
// calibration; the readers' own errors name the record.
acquisition::Record read_test_record(const std::filesystem::path& record,
                                     const std::optional<std::filesystem::path>& calibration,
                                     const std::optional<std::pair<double, double>>& zero_from_s,
                                     const InputLocation& where);

}  // namespace railval::validation
