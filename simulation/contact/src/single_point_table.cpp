#include "railval/simulation/contact/single_point_table.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>
#include <sstream>
#include <stdexcept>
#include <string_view>

#include "railval/acquisition/input_error.hpp"
#include "railval/acquisition/input_files.hpp"
#include "railval/acquisition/number_format.hpp"

namespace railval::simulation::contact {
namespace {

// RSGEO's lateral contact position is given plus 0.75 m, its O's distance
// from the wheelset centre.
constexpr double kRsgeoHalfDistance = 0.75;  // m
constexpr std::array<std::string_view, 13> kRsgeoColumns = {
    "y",   "N",   "contact angle", "a",           "b",     "contact position + 0.75", "R0", "C11",
    "C22", "C23", "contact z",     "penetration", "unused"};

std::string_view trim(std::string_view s) {
  const auto b = s.find_first_not_of(" \t\r");
  if (b == std::string_view::npos) return {};
  return s.substr(b, s.find_last_not_of(" \t\r") - b + 1);
}

// Row values by linear interpolation at lateral y (inside the table).
SinglePointRow at_lateral(const SinglePointTable& t, double y) {
  const auto& r = t.rows;
  const double f =
      std::clamp((y - r.front().lateral) / t.lateral_step, 0.0, static_cast<double>(r.size() - 1));
  const std::size_t i = std::min(static_cast<std::size_t>(f), r.size() - 2);
  const double u = f - static_cast<double>(i);
  const SinglePointRow &a = r[i], &b = r[i + 1];
  const auto mix = [u](double p, double q) { return (1.0 - u) * p + u * q; };
  SinglePointRow out;
  out.lateral = y;
  out.contact_offset = mix(a.contact_offset, b.contact_offset);
  out.rolling_radius = mix(a.rolling_radius, b.rolling_radius);
  out.contact_z = mix(a.contact_z, b.contact_z);
  return out;
}

// Height of O above the rail top when the wheel touches at roll rho (outward
// side up): the contact point sits r cos(rho) - dy sin(rho) below O.
double touch_height(const SinglePointRow& row, double rho) {
  return row.contact_z + row.rolling_radius * std::cos(rho) - row.contact_offset * std::sin(rho);
}

}  // namespace

SinglePointTable read_rsgeo_table(const std::string& path) {
  std::istringstream in(acquisition::read_input_text(path, "RSGEO contact table"));
  SinglePointTable table;
  table.source = path;
  std::string line;
  std::int64_t number = 0;
  int header_lines = 0;
  while (std::getline(in, line)) {
    ++number;
    const std::string_view s = trim(line);
    if (s.empty()) continue;
    if (s.front() == '#' || s.front() == '"') {
      if (!table.rows.empty()) {
        throw_input_error({path, number}, "expected a data row, got a header line after the data");
      }
      ++header_lines;
      continue;
    }
    std::array<double, kRsgeoColumns.size()> v{};
    std::size_t k = 0, i = 0;
    while (i < s.size()) {
      while (i < s.size() && (s[i] == ' ' || s[i] == '\t')) ++i;
      const std::size_t b = i;
      while (i < s.size() && s[i] != ' ' && s[i] != '\t') ++i;
      if (i == b) break;
      if (k == v.size()) {
        throw_input_error({path, number},
                          fmt::format("expected {} columns, got more", kRsgeoColumns.size()));
      }
      const std::string_view field = s.substr(b, i - b);
      if (!acquisition::parse_double(field, v[k]) || !std::isfinite(v[k])) {
        throw_input_error({path, number, kRsgeoColumns[k]},
                          fmt::format("expected a finite number, got '{}'", field));
      }
      ++k;
    }
    if (k != v.size()) {
      throw_input_error({path, number},
                        fmt::format("expected {} columns, got {}", kRsgeoColumns.size(), k));
    }
    for (const std::size_t c : {1u, 3u, 4u, 6u, 11u}) {
      if (!(v[c] > 0.0)) {
        throw_input_error({path, number, kRsgeoColumns[c]},
                          fmt::format("expected a positive value, got {}", v[c]));
      }
    }
    if (!(std::abs(v[2]) < 0.5 * std::numbers::pi)) {
      throw_input_error({path, number, kRsgeoColumns[2]},
                        fmt::format("expected an angle within +-pi/2 rad, got {}", v[2]));
    }
    SinglePointRow r;
    r.lateral = v[0];
    r.normal_force = v[1];
    r.contact_angle = v[2];
    r.semi_axis_x = v[3];
    r.semi_axis_y = v[4];
    r.contact_offset = v[5] - kRsgeoHalfDistance;
    r.rolling_radius = v[6];
    r.c11 = v[7];
    r.c22 = v[8];
    r.c23 = v[9];
    r.contact_z = v[10];
    r.penetration = v[11];
    if (!table.rows.empty() && !(r.lateral > table.rows.back().lateral)) {
      throw_input_error({path, number, "y"},
                        fmt::format("expected y increasing, got {} m after {} m", r.lateral,
                                    table.rows.back().lateral));
    }
    table.rows.push_back(r);
  }
  if (header_lines == 0) {
    throw_input_error({path}, "expected the RSGEO header ('#' line and quoted column names)");
  }
  if (table.rows.size() < 3) {
    throw_input_error({path, number},
                      fmt::format("expected at least 3 data rows, got {}", table.rows.size()));
  }
  const double y0 = table.rows.front().lateral;
  table.lateral_step =
      (table.rows.back().lateral - y0) / static_cast<double>(table.rows.size() - 1);
  // Equal spacing to 1e-3 of a step (the files print y to 11 digits).
  for (std::size_t i = 0; i < table.rows.size(); ++i) {
    const double expected = y0 + static_cast<double>(i) * table.lateral_step;
    if (!(std::abs(table.rows[i].lateral - expected) <= 1e-3 * table.lateral_step)) {
      throw_input_error({path, 0, "y"},
                        fmt::format("expected y equally spaced by {} m, got {} m at data row {}",
                                    table.lateral_step, table.rows[i].lateral, i + 1));
    }
  }
  return table;
}

ContactTable single_point_contact_table(const SinglePointTable& table, double nominal_radius,
                                        double half_axle_offset, double roll_half_range) {
  const auto& rows = table.rows;
  if (rows.size() < 2 || !(table.lateral_step > 0.0)) {
    throw std::invalid_argument("single_point_contact_table: empty table");
  }
  if (!(nominal_radius > 0.0 && half_axle_offset > 0.0 && roll_half_range > 0.0)) {
    throw std::invalid_argument("single_point_contact_table: bad radius, offset or roll range");
  }
  const double y_min = rows.front().lateral, y_max = rows.back().lateral;
  // The kinematic roll at y needs the other wheel, which sits at -y.
  // (within a step: RSGEO files run from -17 to +17.01 mm)
  if (-y_max < y_min - 1.001 * table.lateral_step || -y_min > y_max + 1.001 * table.lateral_step) {
    throw std::invalid_argument(fmt::format(
        "single_point_contact_table: {} covers y = {} to {} m; the kinematic roll needs -y too",
        table.source, y_min, y_max));
  }
  ContactTableGrid grid;
  grid.lateral_min = y_min;
  grid.lateral_step = table.lateral_step;
  grid.lateral_max = y_min + static_cast<double>(rows.size() - 1) * table.lateral_step;
  grid.roll_min = -roll_half_range;
  grid.roll_max = roll_half_range;
  grid.roll_step = 2.0 * roll_half_range;
  const std::size_t nl = rows.size();
  std::array<std::vector<TabulatedContact>, 2> nodes;
  nodes[0].resize(2 * nl);
  TabulatedContact none;
  none.gap = ContactTable::kNoContactGap;
  nodes[1].assign(2 * nl, none);
  for (std::size_t i = 0; i < nl; ++i) {
    const SinglePointRow& r = rows[i];
    const SinglePointRow mirror = at_lateral(table, -r.lateral);
    // Fixed point of rho = (h(y, rho) - h(-y, -rho)) / 2l: the roll terms of h
    // are ~1e-3 of the radii, so three passes converge to round-off.
    double rho = 0.0;
    for (int pass = 0; pass < 3; ++pass) {
      rho = (touch_height(r, rho) - touch_height(mirror, -rho)) / (2.0 * half_axle_offset);
    }
    TabulatedContact t;
    t.contact_angle = r.contact_angle;
    t.rolling_radius = r.rolling_radius;
    t.contact_y = r.contact_offset * std::cos(rho) + r.rolling_radius * std::sin(rho);
    t.wheel_y = r.contact_offset;  // the datum is O's circle
    t.rail_y = 0.0;                // not in the file
    t.semi_axis_x_unit = r.semi_axis_x / std::cbrt(r.normal_force);
    t.semi_axis_y_unit = r.semi_axis_y / std::cbrt(r.normal_force);
    t.penetration_unit = r.penetration / std::pow(r.normal_force, 2.0 / 3.0);
    t.c11 = r.c11;
    t.c22 = r.c22;
    t.c23 = r.c23;
    const double gap_kinematic = nominal_radius - touch_height(r, rho);
    const double gap_per_roll =
        r.contact_offset - r.rolling_radius * std::tan(r.contact_angle);  // m/rad
    for (std::size_t j = 0; j < 2; ++j) {
      const double roll = j == 0 ? grid.roll_min : grid.roll_max;
      TabulatedContact node = t;
      node.gap = gap_kinematic + (roll - rho) * gap_per_roll;
      nodes[0][j * nl + i] = node;
    }
  }
  return ContactTable(grid, std::move(nodes));
}

}  // namespace railval::simulation::contact
