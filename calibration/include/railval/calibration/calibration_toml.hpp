#pragma once
// Calibration TOML files (schema "railval-calibration", schema_version 1,
// docs/formats.md). Doubles are written in their shortest
// round-trip form, so write -> read gives back the same bits.

#include <filesystem>
#include <string>
#include <string_view>

#include "railval/calibration/calibration.hpp"

namespace railval::calibration {

inline constexpr std::string_view kCalibrationSchema = "railval-calibration";
inline constexpr int kCalibrationSchemaVersion = 1;

// TOML text of a calibration.
std::string format_calibration_toml(const Calibration& calibration);
// Writes through a temporary file renamed onto `path` (no partial file on failure).
void write_calibration_toml(const Calibration& calibration, const std::filesystem::path& path);

// Reads and validates: schema and version, every key present with the right
// type, finite numbers, units consistent with strain_unit, valid wheel ids
// and groups, no duplicate matrix, S invertible and within the file's own
// fit_options.max_condition. Throws InputError naming file, line and key with
// the expected form.
Calibration read_calibration_toml(const std::filesystem::path& path);
Calibration parse_calibration_toml(std::string_view text, const std::string& name);

}  // namespace railval::calibration
