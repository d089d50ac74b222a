#include "railval/cli_ranges.hpp"

#include <algorithm>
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

// Decimal places a number's text shows: "0.1" 1, "-8" 0, "2.5e-3" 4.
int decimals_of(std::string_view text) {
  const auto e = text.find_first_of("eE");
  const std::string_view mantissa = text.substr(0, e);
  const auto dot = mantissa.find('.');
  int places = dot == std::string_view::npos ? 0 : static_cast<int>(mantissa.size() - dot - 1);
  if (e != std::string_view::npos) places -= std::stoi(std::string(text.substr(e + 1)));
  return std::max(places, 0);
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
  const auto first_colon = text.find(':'), second_colon = text.find(':', first_colon + 1);
  const int places =
      std::max(decimals_of(text.substr(0, first_colon)),
               decimals_of(text.substr(first_colon + 1, second_colon - first_colon - 1)));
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
  // start + i step, not a sum (no accumulated rounding), then rounded to the
  // decimals START and STEP are written with: -8 + 78 x 0.1 is -0.2, not
  // -0.1999999999999993 (a point as written, the nearest double to it).
  const double scale = std::pow(10.0, places);
  for (std::size_t i = 0; i <= static_cast<std::size_t>(count); ++i) {
    const double x = start + static_cast<double>(i) * step;
    grid.push_back(places <= 15 ? std::round(x * scale) / scale + 0.0 : x);  // + 0.0: no -0
  }
  return grid;
}

}  // namespace railval::app
