// Kalker's FASTSIM (creep.hpp): J.J. Kalker, "A fast algorithm for the
// simplified theory of rolling contact", Vehicle System Dynamics 11 (1982) 1-13.
//
// Simplified theory: the surface displacement is u = L p, one flexibility per
// creepage (Kalker 1982), chosen so that the adhesion-only solution
// reproduces Kalker's linear theory exactly:
//   L1 = 8a/(3 C11 G),  L2 = 8a/(3 C22 G),  L3 = pi a sqrt(a/b)/(4 C23 G).
// In adhesion the traction on the wheel grows from zero at the leading edge
// x = a(y) = a sqrt(1 - y^2/b^2) against the rigid slip:
//   dp_x/dx = xi_x/L1 - phi y/L3,  dp_y/dx = xi_y/L2 + phi x/L3,
// and is capped by the parabolic traction bound of the simplified theory,
//   |p| <= mu p_z,  p_z = 2N/(pi a b) (1 - x^2/a^2 - y^2/b^2),
// keeping its direction (FASTSIM's slip rule).
//
// Discretisation (no heap: running sums only):
//  - Lateral strips cosine-spaced: y_j = b sin(theta_j), theta_j the midpoints
//    of ny equal steps of (-pi/2, pi/2), weight dy_j = b cos(theta_j) dtheta.
//    Strip forces in adhesion go as a(y)^2 (creepage) and a(y)^3 (spin), i.e.
//    cos^3 and cos^4 in theta with the weight: the midpoint rule in theta is
//    exact for the spin term and within 4e-7 (ny = 40) for the creepage term,
//    where equal strips give 3e-4 and 4.5e-5.
//  - Along x, nx equal elements per strip, the traction at element centres;
//    each step integrates the rigid slip exactly between centres (the spin
//    term is linear in x). The centre rule is exact for the linear creepage
//    traction and 1/(2 nx^2) high for the quadratic spin traction; it is also
//    1/(2 nx^2) high on the bound's integral, so a fully sliding patch
//    carries mu N (1 + 1/(2 nx^2)).
// Measured against linear theory at creepage 1e-9 (adhesion only), a/b =
// 0.5, 1, 2, nx = ny = n: Fx, Fy from xi -1.1e-4, -6.7e-6, -4.2e-7, -2.6e-8
// at n = 10, 20, 40, 80 (the lateral rule, ~n^-4); Fy from spin +5.0e-3,
// +1.25e-3, +3.1e-4, +7.8e-5 (1/(2 n^2)); |F| at creepage 0.1 is mu N times
// the same 1 + 1/(2 n^2). At creepage 1e-6 a thin slip zone at the trailing
// edge adds -(0.5..1.4)e-6 at n = 40 (creep_laws_test.cpp).
//
// Mz: FASTSIM's tractions do have a moment, but its linear limit is not
// Kalker's (one flexibility L3 cannot match C23 and C33 together, and Mz from
// xi_y comes out with L2, not C23), there is no C33 table here to check it
// against, and Kalker 1990: FASTSIM defines no saturated Mz. So has_mz = false.
//
// Huge creepages: once the rigid slip over one element exceeds the traction
// bound by 1e20 the whole patch slides along the slip direction, and larger
// creepages change nothing but overflow the tractions (1e308 gave Fx = 0 or
// NaN). They are scaled down by a common factor to that level, which keeps
// every slip direction, so the forces saturate at mu N (1 + 1/(2 nx^2)).
#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>
#include <string>

#include "railval/simulation/contact/creep.hpp"

namespace railval::simulation::contact {

std::string FastsimGrid::validate() const {
  if (nx < 1 || nx > kFastsimMaxElements)
    return fmt::format("expected 1 <= nx <= {}, got {}", kFastsimMaxElements, nx);
  if (ny < 1 || ny > kFastsimMaxElements)
    return fmt::format("expected 1 <= ny <= {}, got {}", kFastsimMaxElements, ny);
  return {};
}

CreepForces fastsim_forces(const CreepPatch& patch, const Creepages& creepages,
                           const FastsimGrid& grid) {
  if (const std::string bad = grid.validate(); !bad.empty()) {
    throw std::invalid_argument("FASTSIM grid: " + bad);
  }
  CreepForces f;
  if (!(patch.normal_force > 0.0)) return f;  // no load, no contact
  const double a = patch.semi_axis_x;
  const double b = patch.semi_axis_y;
  const double g = patch.shear_modulus;
  const double l1 = 8.0 * a / (3.0 * patch.kalker.c11 * g);  // m/Pa
  const double l2 = 8.0 * a / (3.0 * patch.kalker.c22 * g);
  const double l3 = std::numbers::pi * a * std::sqrt(a / b) / (4.0 * patch.kalker.c23 * g);
  // mu p_z = bound0 (a(y)^2 - x^2) / a^2, Pa.
  const double bound0 = patch.friction * 2.0 * patch.normal_force / (std::numbers::pi * a * b);
  const double dtheta = std::numbers::pi / grid.ny;

  // The steepest slope of the rigid slip (spin: times |x| <= a, |y| <= b) in
  // units of the creepages' largest (finite whatever the creepages), and a
  // slope at which one element of the longest strip (2a/nx) slides by 4e20
  // times the largest bound.
  Creepages c = creepages;
  const double largest = std::max({std::abs(c.xi_x), std::abs(c.xi_y), std::abs(c.spin) * a});
  if (largest > 0.0) {
    const double unit_slope =
        std::max({std::abs(c.xi_x / largest) / l1, std::abs(c.xi_y / largest) / l2,
                  std::abs(c.spin / largest) * std::max(a, b) / l3});
    const double sliding_slope = 1e20 * bound0 * 2.0 * grid.nx / a;
    if (largest > sliding_slope / unit_slope) {
      const double scale = sliding_slope / unit_slope / largest;
      c = {c.xi_x * scale, c.xi_y * scale, c.spin * scale};
    }
  }

  double fx = 0.0;
  double fy = 0.0;
  for (int j = 0; j < grid.ny; ++j) {
    const double theta = -std::numbers::pi / 2.0 + (j + 0.5) * dtheta;
    const double y = b * std::sin(theta);
    const double width = b * std::cos(theta) * dtheta;  // dy_j, m
    const double half = a * std::cos(theta);            // a(y_j), m
    const double dx = 2.0 * half / grid.nx;
    const double slope_x = c.xi_x / l1 - c.spin * y / l3;  // dp_x/dx, Pa/m
    const double slope_y0 = c.xi_y / l2;
    double px = 0.0;  // traction on the wheel, Pa
    double py = 0.0;
    double x_prev = half;  // leading edge
    double sum_x = 0.0;
    double sum_y = 0.0;
    for (int i = 0; i < grid.nx; ++i) {
      const double x = half - (i + 0.5) * dx;
      const double step = x_prev - x;
      const double x_mid = 0.5 * (x_prev + x);
      px -= slope_x * step;
      py -= (slope_y0 + c.spin * x_mid / l3) * step;
      const double bound = bound0 * (half * half - x * x) / (a * a);
      const double magnitude2 = px * px + py * py;
      if (magnitude2 > bound * bound) {
        const double scale = bound / std::sqrt(magnitude2);
        px *= scale;
        py *= scale;
      }
      sum_x += px;
      sum_y += py;
      x_prev = x;
    }
    fx += sum_x * dx * width;
    fy += sum_y * dx * width;
  }
  f.fx = fx;
  f.fy = fy;
  return f;
}

}  // namespace railval::simulation::contact
