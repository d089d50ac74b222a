#include "railval/acquisition/number_format.hpp"

#include <charconv>
#include <cstring>

#include "number_parse.hpp"

namespace railval::acquisition {

std::size_t format_double(double v, char* out) {
  // std::to_chars without a format gives the shortest text that reads back to
  // exactly v (round trip guaranteed by the standard); NaN/Inf come out as
  // "nan"/"inf"/"-inf".
  const auto result = std::to_chars(out, out + kMaxDoubleChars, v);
  return static_cast<std::size_t>(result.ptr - out);
}

std::string format_double(double v) {
  char buffer[kMaxDoubleChars];
  return std::string(buffer, format_double(v, buffer));
}

bool parse_double(std::string_view text, double& value) {
  if (text.empty()) return false;
  const char* begin = text.data();
  const char* end = begin + text.size();
  // A ',' inside text is not a field separator here: the whole text must be the number.
  if (std::memchr(begin, ',', text.size()) != nullptr) return false;
  double parsed = 0.0;
  if (detail::parse_number_field(begin, end, parsed) != end) return false;
  value = parsed;
  return true;
}

}  // namespace railval::acquisition
