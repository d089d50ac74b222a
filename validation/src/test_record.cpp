#include "railval/validation/test_record.hpp"

#include <fmt/format.h>

#include "railval/acquisition/record_io.hpp"
#include "railval/calibration/calibration_toml.hpp"
#include "railval/calibration/strain_converter.hpp"

namespace railval::validation {

bool holds_strain(const acquisition::RecordHeader& h) {
  for (const acquisition::Channel& c : h.channels)
    if (c.name.find(".eps_P") != std::string::npos || c.name.find(".eps_Q") != std::string::npos)
      return true;
  return false;
}

acquisition::Record read_test_record(const std::filesystem::path& file,
                                     const std::optional<std::filesystem::path>& calibration,
                                     const std::optional<std::pair<double, double>>& zero_from_s,
                                     const InputLocation& where) {
  acquisition::Record record = acquisition::read_record(file);
  if (!holds_strain(record.header)) return record;
  if (!calibration)
    throw_input_error(where, fmt::format("{} holds strain: expected calibration = \"CAL.toml\" to "
                                         "convert it",
                                         file.string()));
  calibration::ConvertOptions convert;
  convert.zero_from_s = zero_from_s;
  convert.progress = false;
  return calibration::convert_strain_record(record, calibration::read_calibration_toml(*calibration),
                                            convert, file.string())
      .record;
}

}  // namespace railval::validation
