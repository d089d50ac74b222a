// libFuzzer target: arbitrary bytes into the calibration TOML parser.
// InputError (bad input, named) is the expected outcome; any other exception
// escapes and crashes the fuzzer, as do sanitizer findings.
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "railval/acquisition/input_error.hpp"
#include "railval/calibration/calibration_toml.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  try {
    const auto cal = railval::calibration::parse_calibration_toml(text, "fuzz.toml");
    // An accepted file must write back to text that parses to the same size.
    const auto again = railval::calibration::parse_calibration_toml(
        railval::calibration::format_calibration_toml(cal), "fuzz-again.toml");
    if (again.matrices.size() != cal.matrices.size()) __builtin_trap();
  } catch (const railval::InputError&) {
  }
  return 0;
}
