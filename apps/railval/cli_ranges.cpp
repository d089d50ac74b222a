#include "railval/cli_ranges.hpp"

#include <cmath>
#include <string>

#include "railval/acquisition/input_error.hpp"
#include "railval/acquisition/number_format.hpp"

namespace railval::app {
namespace {

std::vector<double> split_numbers(std::string_view text, std::string_view option,
                                  std::size_t expected, std::string_view form) {
  std::vector<double> values;
  std::size_t start = 0;
  while (true) {
    const auto colon = text.find(':', start);
    const auto part = text.substr(start, colon == std::string_view::npos ? text.npos : colon - start);
    double value = 0.0;
    if (!acquisition::parse_double(part, value) || !std::isfinite(value)) {
      throw_input_error({"command line", 0, option},
                        "expected " + std::string(form) + ", got '" + std::string(text) + "'");
    }
    values.push_back(value);
    if (colon == std::string_view::npos) break;
    start = colon + 1;
  }
  if (values.size() != expected) {
    throw_input_error({"command line", 0, option},
                      "expected " + std::string(form) + ", got '" + std::string(text) + "'");
  }
  return values;
}

}  // namespace

Interval parse_interval(std::string_view text, std::string_view option) {
  const auto v = split_numbers(text, option, 2, "T0:T1");
  if (!(v[0] < v[1])) {
    throw_input_error({"command line", 0, option},
                      "expected T0 < T1, got '" + std::string(text) + "'");
  }
  return {v[0], v[1]};
}

std::vector<double> parse_range(std::string_view text, std::string_view option) {
  const auto v = split_numbers(text, option, 3, "START:STEP:STOP");
  const double start = v[0], step = v[1], stop = v[2];
  if (!(step > 0.0) || start > stop) {
    throw_input_error({"command line", 0, option},
                      "expected STEP > 0 and START <= STOP, got '" + std::string(text) + "'");
  }
  const double count = std::floor((stop - start) / step + 1e-9);
  if (count > 1e7) {
    throw_input_error({"command line", 0, option},
                      "range '" + std::string(text) + "' has more than 1e7 points");
  }
  std::vector<double> grid;
  grid.reserve(static_cast<std::size_t>(count) + 1);
  // Multiply rather than accumulate so the grid points carry no summed rounding.
  for (std::size_t i = 0; i <= static_cast<std::size_t>(count); ++i) {
    grid.push_back(start + static_cast<double>(i) * step);
  }
  return grid;
}

}  // namespace railval::app
