#pragma once
// TOML text pieces shared by every reader and writer of railval's TOML files
// (calibrations, standard profiles, settings echoes).

#include <toml++/toml.h>

#include <string>
#include <string_view>

namespace railval::acquisition {

// Shortest text that reads back to the same double, made a TOML float
// ("50" -> "50.0"); non-finite values become nan / inf / -inf.
std::string toml_float(double v);
// Basic string with the escapes TOML requires (", \ and control characters).
std::string toml_string(std::string_view text);
// A key as written: bare when it may be, else quoted.
std::string toml_key(std::string_view key);

// What a TOML value is, in words for "expected X, got Y" messages.
inline std::string_view toml_type_name(const toml::node& node) {
  switch (node.type()) {
    case toml::node_type::table:
      return "a table";
    case toml::node_type::array:
      return "an array";
    case toml::node_type::string:
      return "a string";
    case toml::node_type::integer:
      return "an integer";
    case toml::node_type::floating_point:
      return "a float";
    case toml::node_type::boolean:
      return "a boolean";
    case toml::node_type::date:
      return "a date";
    case toml::node_type::time:
      return "a time";
    case toml::node_type::date_time:
      return "a date-time";
    default:
      return "nothing";
  }
}

}  // namespace railval::acquisition
