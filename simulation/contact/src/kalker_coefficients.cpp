#include "railval/simulation/contact/kalker_coefficients.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>
#include <stdexcept>
#include <string>

namespace railval::simulation::contact {
namespace {

constexpr double kPi = std::numbers::pi;
constexpr int kRows = 10;  // g = 0.1, 0.2, ..., 1.0
constexpr double kMinTableG = 0.1;
// Slenderest ellipse accepted, the same bound as the Hertz solver's: beyond it
// the contact is a line contact and the coefficients overflow toward 1e300.
constexpr double kMinG = 1e-12;

// Kalker 1990, Table E.3 (as reproduced in CONTACT m_hertz.f90, linrol).
// kTable[side][row][coefficient][nu]: side 0 for a <= b (g = a/b), side 1 for
// a >= b (g = b/a); row r at g = 0.1 (r + 1); coefficient C11, C22, C23;
// nu = 0, 0.25, 0.5. The g = 1 rows of both sides are the same circle.
using Row = std::array<std::array<double, 3>, 3>;
constexpr std::array<std::array<Row, kRows>, 2> kTable = {{
    {{
        {{{2.51, 3.31, 4.85}, {2.51, 2.52, 2.53}, {0.334, 0.473, 0.731}}},
        {{{2.59, 3.37, 4.81}, {2.59, 2.63, 2.66}, {0.483, 0.603, 0.809}}},
        {{{2.68, 3.44, 4.80}, {2.68, 2.75, 2.81}, {0.607, 0.715, 0.889}}},
        {{{2.78, 3.53, 4.82}, {2.78, 2.88, 2.98}, {0.720, 0.823, 0.977}}},
        {{{2.88, 3.62, 4.83}, {2.88, 3.01, 3.14}, {0.827, 0.929, 1.07}}},
        {{{2.98, 3.72, 4.91}, {2.98, 3.14, 3.31}, {0.930, 1.03, 1.18}}},
        {{{3.09, 3.81, 4.97}, {3.09, 3.28, 3.48}, {1.03, 1.14, 1.29}}},
        {{{3.19, 3.91, 5.05}, {3.19, 3.41, 3.65}, {1.13, 1.25, 1.40}}},
        {{{3.29, 4.01, 5.12}, {3.29, 3.54, 3.82}, {1.23, 1.36, 1.51}}},
        {{{3.40, 4.12, 5.20}, {3.40, 3.67, 3.98}, {1.33, 1.47, 1.63}}},
    }},
    {{
        {{{10.7, 11.7, 12.9}, {10.7, 12.8, 16.0}, {12.2, 14.6, 18.0}}},
        {{{6.96, 7.78, 8.82}, {6.96, 8.14, 9.79}, {5.72, 6.63, 7.89}}},
        {{{5.57, 6.34, 7.34}, {5.57, 6.40, 7.51}, {3.79, 4.32, 5.01}}},
        {{{4.84, 5.57, 6.57}, {4.84, 5.48, 6.31}, {2.88, 3.24, 3.70}}},
        {{{4.37, 5.10, 6.11}, {4.37, 4.90, 5.56}, {2.35, 2.62, 2.96}}},
        {{{4.06, 4.78, 5.80}, {4.06, 4.50, 5.04}, {2.01, 2.23, 2.50}}},
        {{{3.82, 4.54, 5.58}, {3.82, 4.21, 4.67}, {1.76, 1.95, 2.18}}},
        {{{3.65, 4.36, 5.42}, {3.65, 3.99, 4.39}, {1.58, 1.75, 1.94}}},
        {{{3.51, 4.22, 5.30}, {3.51, 3.81, 4.16}, {1.44, 1.59, 1.77}}},
        {{{3.40, 4.12, 5.20}, {3.40, 3.67, 3.98}, {1.33, 1.47, 1.63}}},
    }},
}};

void check_arguments(double a_over_b, double nu) {
  if (!(a_over_b >= kMinG && a_over_b <= 1.0 / kMinG)) {
    throw std::invalid_argument("Kalker coefficients: a/b must lie in [1e-12, 1e12], got " +
                                std::to_string(a_over_b));
  }
  if (!(nu >= 0.0 && nu <= 0.5)) {
    throw std::invalid_argument(
        "Kalker coefficients: Poisson's ratio must lie in [0, 0.5] (Kalker's table), got " +
        std::to_string(nu));
  }
}

// Quadratic in 1/C through the nodes nu = 0, 0.25, 0.5 (Lagrange form).
// Returns the node value itself at a node so stored points come back exactly.
double interpolate_nu(const std::array<double, 3>& c, double nu) {
  if (nu == 0.0) return c[0];
  if (nu == 0.25) return c[1];
  if (nu == 0.5) return c[2];
  const double l0 = 8.0 * (nu - 0.25) * (nu - 0.5);
  const double l1 = -16.0 * nu * (nu - 0.5);
  const double l2 = 8.0 * nu * (nu - 0.25);
  return 1.0 / (l0 / c[0] + l1 / c[1] + l2 / c[2]);
}

// Table value for 0.1 <= g <= 1 on one side: linear between rows in g.
KalkerCoefficients from_table(int side, double g, double nu) {
  const double position = std::clamp(10.0 * g - 1.0, 0.0, kRows - 1.0);
  const int row = std::min(static_cast<int>(position), kRows - 2);
  const double w = position - row;
  std::array<double, 3> out{};
  for (int coef = 0; coef < 3; ++coef) {
    const double lower = interpolate_nu(kTable[side][row][coef], nu);
    const double upper = interpolate_nu(kTable[side][row + 1][coef], nu);
    // Exact at the rows: w is 0 or 1 there.
    out[coef] = w == 0.0 ? lower : (w == 1.0 ? upper : lower + w * (upper - lower));
  }
  return {out[0], out[1], out[2]};
}

// Kalker's asymptotes (Kalker 1990 App. E, as in CONTACT linrol), g -> 0.
KalkerCoefficients asymptote(int side, double g, double nu) {
  if (side == 0) {  // a << b: a narrow strip across the rolling direction
    return {kPi * kPi / (4.0 * (1.0 - nu)), kPi * kPi / 4.0,
            kPi * std::sqrt(g) / (3.0 * (1.0 - nu)) *
                (1.0 + nu * (std::log(16.0) - std::log(g) - 5.0))};
  }
  // a >> b: a long strip along the rolling direction; L = ln(16 / g^2),
  // formed from log(g) so that g^2 cannot underflow.
  const double l = std::log(16.0) - 2.0 * std::log(g);
  const double ln4 = std::log(4.0);
  const double d22 = (1.0 - nu) * l + 2.0 * nu;
  return {2.0 * kPi / ((l - 2.0 * nu) * g) * (1.0 + (3.0 - ln4) / (l - 2.0 * nu)),
          2.0 * kPi / g * (1.0 + (1.0 - nu) * (3.0 - ln4) / d22) / d22,
          2.0 * kPi / (3.0 * std::pow(g, 1.5) * ((1.0 - nu) * l - 2.0 + 4.0 * nu))};
}

}  // namespace

KalkerCoefficients kalker_asymptotes(double a_over_b, double poisson_ratio) {
  check_arguments(a_over_b, poisson_ratio);
  const int side = a_over_b <= 1.0 ? 0 : 1;
  return asymptote(side, side == 0 ? a_over_b : 1.0 / a_over_b, poisson_ratio);
}

KalkerCoefficients kalker_coefficients(double a_over_b, double poisson_ratio) {
  check_arguments(a_over_b, poisson_ratio);
  const int side = a_over_b <= 1.0 ? 0 : 1;
  const double g = side == 0 ? a_over_b : 1.0 / a_over_b;
  if (g >= kMinTableG) return from_table(side, g, poisson_ratio);
  // Below the table: the asymptote times a correction factor that equals
  // table/asymptote at g = 0.1 and fades linearly to 1 as g -> 0, so C is
  // continuous at 0.1 and its relative deviation from the limit is <= 6 % * g/0.1.
  const KalkerCoefficients edge_table = from_table(side, kMinTableG, poisson_ratio);
  const KalkerCoefficients edge_asym = asymptote(side, kMinTableG, poisson_ratio);
  const KalkerCoefficients asym = asymptote(side, g, poisson_ratio);
  const double fade = g / kMinTableG;
  const auto blend = [fade](double limit, double table_edge, double limit_edge) {
    return limit * (1.0 + fade * (table_edge / limit_edge - 1.0));
  };
  return {blend(asym.c11, edge_table.c11, edge_asym.c11),
          blend(asym.c22, edge_table.c22, edge_asym.c22),
          blend(asym.c23, edge_table.c23, edge_asym.c23)};
}

}  // namespace railval::simulation::contact
