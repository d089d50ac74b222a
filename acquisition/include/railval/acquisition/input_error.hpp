#pragma once
// Errors for bad input (tier 1 of the house style): the message names the
// file, the row (1-based line in the file, 0 when not row-specific) and the
// channel, and says what was expected and what was found.

#include <cstdint>
#include <stdexcept>
#include <string>
#include <string_view>

namespace railval {

class InputError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Where in an input a problem was found. Empty fields are left out of the message.
struct InputLocation {
  std::string_view file;
  std::int64_t row = 0;          // 1-based line number in the file; 0 = whole file
  std::string_view channel = {};  // channel, column or key name
};

// Builds "FILE: row R, channel C: WHAT" and throws InputError.
[[noreturn]] void throw_input_error(const InputLocation& where, std::string_view what);

// Formats the message without throwing (for Summaries and tests).
std::string format_input_error(const InputLocation& where, std::string_view what);

}  // namespace railval
