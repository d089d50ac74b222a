#pragma once
// What a TOML value is, in words for "expected X, got Y" messages; shared by
// every reader of railval's TOML files (calibrations, standard profiles).

#include <string_view>

#include <toml++/toml.h>

namespace railval::acquisition {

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
