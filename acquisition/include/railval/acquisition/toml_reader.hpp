#pragma once
// Checked reading of railval's TOML input files (vehicle library, simulation
// cases): every value by key with its unit and range, unknown keys refused
// (a typo would otherwise be ignored), and every error an InputError naming
// the file, the line and the dotted key ("carbody.mass_kg"), saying what was
// expected and what was found.

#include <fmt/format.h>
#include <toml++/toml.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <initializer_list>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "railval/acquisition/input_error.hpp"
#include "railval/acquisition/toml_text.hpp"

namespace railval::acquisition {

// Parses a whole TOML file; `what` names it in messages ("vehicle file").
// Throws InputError for an unreadable file or a syntax error (with its line).
toml::table parse_toml_file(const std::filesystem::path& file, std::string_view what);

namespace detail {

// "a, b, c" (append, not operator+: GCC 12 reports a false -Wrestrict there).
template <class Range>
inline std::string join_names(const Range& names) {
  std::string list;
  for (const auto& name : names) {
    if (!list.empty()) list.append(", ");
    list.append(std::string_view(name));
  }
  return list;
}

}  // namespace detail

// Range a number must lie in.
enum class TomlBound { kAny, kPositive, kNonNegative };

namespace detail {

inline bool within(double v, TomlBound bound) {
  switch (bound) {
    case TomlBound::kPositive:
      return v > 0.0;
    case TomlBound::kNonNegative:
      return v >= 0.0;
    default:
      return true;
  }
}

inline std::string_view bound_text(TomlBound bound) {
  return bound == TomlBound::kPositive ? " > 0" : bound == TomlBound::kNonNegative ? " >= 0" : "";
}

// " in kg" or "" for a dimensionless value.
inline std::string in_unit(std::string_view unit) {
  return unit.empty() ? std::string() : fmt::format(" in {}", unit);
}

inline std::string with_unit(double v, std::string_view unit) {
  return unit.empty() ? fmt::format("{}", v) : fmt::format("{} {}", v, unit);
}

// Reads the values of one TOML table, naming keys "<prefix><key>" in errors
// (prefix "carbody." for [carbody], "" for the top level).
}  // namespace detail

class TomlTableReader {
 public:
  TomlTableReader(const toml::table& table, std::string file, std::string prefix)
      : table_(table), file_(std::move(file)), prefix_(std::move(prefix)) {}

  std::string key(std::string_view k) const { return fmt::format("{}{}", prefix_, k); }
  const std::string& prefix() const { return prefix_; }
  const toml::table& raw() const { return table_; }  // the table read
  bool has(std::string_view k) const { return table_.get(k) != nullptr; }
  // The line of key k's value, else of the table (for checks made later).
  std::int64_t line_of(std::string_view k) const {
    const toml::node* node = table_.get(k);
    return static_cast<std::int64_t>((node != nullptr ? node : &table_)->source().begin.line);
  }

  [[noreturn]] void fail(std::string_view k, const toml::node* node, std::string_view what) const {
    // The offending value's line, else the key's, else the table's.
    const toml::node* where = node != nullptr ? node : table_.get(k);
    if (where == nullptr) where = &table_;
    const std::string name = key(k);
    // A node keeps the file it was parsed from (a library variant's tables
    // merge nodes of two files).
    const auto& path = where->source().path;
    throw_input_error({path ? std::string_view(*path) : std::string_view(file_),
                       static_cast<std::int64_t>(where->source().begin.line), name},
                      what);
  }

  const toml::node& require(std::string_view k, std::string_view expected) const {
    const toml::node* node = table_.get(k);
    if (node == nullptr) {
      const std::string table =
          prefix_.empty() ? std::string("the top level") : fmt::format("[{}]", table_name());
      fail(k, nullptr, fmt::format("missing key in {}: expected {}", table, expected));
    }
    return *node;
  }

  std::string string(std::string_view k) const {
    const toml::node& node = require(k, "a string");
    const auto* s = node.as_string();
    if (s == nullptr)
      fail(k, &node, fmt::format("expected a string, got {}", toml_type_name(node)));
    return s->get();
  }

  // A number (TOML integer or float) in `unit`, within `bound`.
  double number(std::string_view k, std::string_view unit,
                TomlBound bound = TomlBound::kAny) const {
    const toml::node& node =
        require(k, fmt::format("a number{}{}", detail::in_unit(unit), detail::bound_text(bound)));
    return number_of(k, node, unit, bound);
  }

  std::optional<double> optional_number(std::string_view k, std::string_view unit,
                                        TomlBound bound = TomlBound::kAny) const {
    const toml::node* node = table_.get(k);
    if (node == nullptr) return std::nullopt;
    return number_of(k, *node, unit, bound);
  }

  // An array of exactly three numbers in `unit`, each within `bound`;
  // `components` names them for the message ("x, y, z").
  std::array<double, 3> vector3(std::string_view k, std::string_view unit, TomlBound bound,
                                std::string_view components) const {
    const std::string expected =
        fmt::format("an array of 3 numbers{} [{}]{}", detail::in_unit(unit), components,
                    detail::bound_text(bound));
    const toml::node& node = require(k, expected);
    const auto* array = node.as_array();
    if (array == nullptr)
      fail(k, &node, fmt::format("expected {}, got {}", expected, toml_type_name(node)));
    if (array->size() != 3)
      fail(k, &node, fmt::format("expected {}, got an array of {}", expected, array->size()));
    std::array<double, 3> v;
    for (std::size_t i = 0; i < 3; ++i) {
      const toml::node& element = *array->get(i);
      const std::optional<double> x = as_double(element);
      if (!x) {
        fail(k, &element,
             fmt::format("expected {}, got {} at position {}", expected, toml_type_name(element),
                         i + 1));
      }
      if (!std::isfinite(*x) || !detail::within(*x, bound)) {
        fail(k, &element,
             fmt::format("expected {}, got {} at position {}", expected,
                         detail::with_unit(*x, unit), i + 1));
      }
      v[i] = *x;
    }
    return v;
  }

  TomlTableReader table(std::string_view k) const {
    const toml::node& node = require(k, "a table");
    return table_of(k, node);
  }

  std::optional<TomlTableReader> optional_table(std::string_view k) const {
    const toml::node* node = table_.get(k);
    if (node == nullptr) return std::nullopt;
    return table_of(k, *node);
  }

  // Refuses keys outside `known` (a typo would otherwise be silently ignored).
  void only(std::initializer_list<std::string_view> known) const {
    for (const auto& [k, node] : table_) {
      if (std::find(known.begin(), known.end(), k.str()) == known.end()) {
        const std::string list = detail::join_names(known);
        const std::string table =
            prefix_.empty() ? std::string("the top level") : fmt::format("[{}]", table_name());
        fail(k.str(), &node, fmt::format("unknown key in {}: expected one of {}", table, list));
      }
    }
  }

  // An array of tables ([[key]] or key = [{...}, ...]), each named
  // "<prefix><key>[i]." in errors (i from 1).
  std::vector<TomlTableReader> table_array(std::string_view k) const {
    const toml::node& node = require(k, "an array of tables");
    const auto* array = node.as_array();
    if (array == nullptr)
      fail(k, &node, fmt::format("expected an array of tables, got {}", toml_type_name(node)));
    std::vector<TomlTableReader> out;
    for (std::size_t i = 0; i < array->size(); ++i) {
      const toml::node& element = *array->get(i);
      const auto* t = element.as_table();
      if (t == nullptr)
        fail(
            k, &element,
            fmt::format("expected a table at position {}, got {}", i + 1, toml_type_name(element)));
      out.emplace_back(*t, file_, fmt::format("{}{}[{}].", prefix_, k, i + 1));
    }
    return out;
  }

  // An array of two-number arrays ([[a, b], ...]); `components` names the
  // pair for the message ("time_s, km/h").
  std::vector<std::pair<double, double>> number_pairs(std::string_view k,
                                                      std::string_view components) const {
    const std::string expected = fmt::format("an array of [{}] pairs", components);
    const toml::node& node = require(k, expected);
    const auto* array = node.as_array();
    if (array == nullptr || array->empty())
      fail(k, &node, fmt::format("expected {}, got {}", expected, toml_type_name(node)));
    std::vector<std::pair<double, double>> out;
    for (std::size_t i = 0; i < array->size(); ++i) {
      const auto* pair = array->get(i)->as_array();
      std::optional<double> a, b;
      if (pair != nullptr && pair->size() == 2) {
        a = as_double(*pair->get(0));
        b = as_double(*pair->get(1));
      }
      if (!a || !b || !std::isfinite(*a) || !std::isfinite(*b))
        fail(k, array->get(i),
             fmt::format("expected {}, got something else at position {}", expected, i + 1));
      out.emplace_back(*a, *b);
    }
    return out;
  }

  // An array of numbers in `unit` (at least one).
  std::vector<double> numbers(std::string_view k, std::string_view unit) const {
    const std::string expected = fmt::format("an array of numbers{}", detail::in_unit(unit));
    const toml::node& node = require(k, expected);
    const auto* array = node.as_array();
    if (array == nullptr || array->empty())
      fail(k, &node, fmt::format("expected {}, got {}", expected, toml_type_name(node)));
    std::vector<double> out;
    for (std::size_t i = 0; i < array->size(); ++i) {
      const std::optional<double> x = as_double(*array->get(i));
      if (!x || !std::isfinite(*x))
        fail(k, array->get(i),
             fmt::format("expected {}, got {} at position {}", expected,
                         toml_type_name(*array->get(i)), i + 1));
      out.push_back(*x);
    }
    return out;
  }

  bool is_string(std::string_view k) const {
    const toml::node* node = table_.get(k);
    return node != nullptr && node->is_string();
  }

  // The table's keys in file order.
  std::vector<std::string> keys() const {
    std::vector<std::string> out;
    for (const auto& [k, node] : table_) out.emplace_back(k.str());
    return out;
  }

  bool boolean(std::string_view k) const {
    const toml::node& node = require(k, "true or false");
    const auto* b = node.as_boolean();
    if (b == nullptr)
      fail(k, &node, fmt::format("expected true or false, got {}", toml_type_name(node)));
    return b->get();
  }

 private:
  std::string table_name() const { return prefix_.substr(0, prefix_.size() - 1); }

  static std::optional<double> as_double(const toml::node& node) {
    if (const auto* f = node.as_floating_point()) return f->get();
    if (const auto* i = node.as_integer()) return static_cast<double>(i->get());
    return std::nullopt;
  }

  double number_of(std::string_view k, const toml::node& node, std::string_view unit,
                   TomlBound bound) const {
    const std::optional<double> v = as_double(node);
    if (!v) {
      fail(k, &node,
           fmt::format("expected a number{}, got {}", detail::in_unit(unit), toml_type_name(node)));
    }
    if (!std::isfinite(*v)) {
      fail(k, &node, fmt::format("expected a finite number{}, got {}", detail::in_unit(unit), *v));
    }
    if (!detail::within(*v, bound)) {
      fail(k, &node,
           fmt::format("expected a value{}{}{}, got {}", detail::bound_text(bound),
                       unit.empty() ? "" : " ", unit, detail::with_unit(*v, unit)));
    }
    return *v;
  }

  TomlTableReader table_of(std::string_view k, const toml::node& node) const {
    const auto* t = node.as_table();
    if (t == nullptr) fail(k, &node, fmt::format("expected a table, got {}", toml_type_name(node)));
    return TomlTableReader(*t, file_, fmt::format("{}{}.", prefix_, k));
  }

  const toml::table& table_;
  std::string file_;
  std::string prefix_;
};

}  // namespace railval::acquisition
