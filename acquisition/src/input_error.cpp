#include "railval/acquisition/input_error.hpp"

#include <fmt/format.h>

namespace railval {

std::string format_input_error(const InputLocation& where, std::string_view what) {
  std::string message(where.file.empty() ? std::string_view("<input>") : where.file);
  if (where.row > 0) message += fmt::format(": row {}", where.row);
  if (!where.channel.empty()) {
    message += fmt::format("{} channel '{}'", where.row > 0 ? "," : ":", where.channel);
  }
  message += ": ";
  message += what;
  return message;
}

void throw_input_error(const InputLocation& where, std::string_view what) {
  throw InputError(format_input_error(where, what));
}

}  // namespace railval
