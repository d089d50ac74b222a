#include "railval/reports/html_escape.hpp"

#include <fmt/format.h>

#include <cmath>
#include <cstdlib>

namespace railval::reports {

std::string html_escape(std::string_view text) {
  std::string out;
  out.reserve(text.size());
  for (const char c : text) {
    switch (c) {
      case '&': out += "&amp;"; break;
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      case '"': out += "&quot;"; break;
      case '\'': out += "&#39;"; break;
      default: out += c;
    }
  }
  return out;
}

nlohmann::json json_number(double value, int significant_digits) {
  if (!std::isfinite(value)) return nullptr;
  if (significant_digits >= 17) return value;
  // Through the shortest decimal with that many digits: nlohmann then writes
  // the shortest text that reads back to it ("0.1234568", not 17 digits).
  // strtod, not stod: a subnormal result sets ERANGE, which stod would throw.
  return std::strtod(fmt::format("{:.{}g}", value, significant_digits).c_str(), nullptr);
}

std::string json_for_script(const nlohmann::json& j) {
  const std::string text = j.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace);
  std::string out;
  out.reserve(text.size() + text.size() / 16);
  for (std::size_t k = 0; k < text.size(); ++k) {
    const char c = text[k];
    if (c == '<') {
      out += "\\u003c";
    } else if (c == '>') {
      out += "\\u003e";
    } else if (c == '&') {
      out += "\\u0026";
    } else if (c == '\xE2' && k + 2 < text.size() && text[k + 1] == '\x80' &&
               (text[k + 2] == '\xA8' || text[k + 2] == '\xA9')) {
      // U+2028/U+2029: valid in JSON, line terminators in older JavaScript.
      out += text[k + 2] == '\xA8' ? "\\u2028" : "\\u2029";
      k += 2;
    } else {
      out += c;
    }
  }
  return out;
}

}  // namespace railval::reports
