#include "railval/simulation/contact/elliptic_integrals.hpp"

#include <cmath>
#include <limits>
#include <numbers>
#include <stdexcept>
#include <string>

namespace railval::simulation::contact {
namespace {

// AGM form (Abramowitz & Stegun 17.6): a0 = 1, b0 = k', c0 = k;
// a(n+1) = (a + b)/2, b(n+1) = sqrt(a b), c(n+1) = (a - b)/2.
// K = pi / (2 a_inf) and E = K (1 - S), S = sum_n 2^(n-1) c_n^2, so K - E = K S
// without subtracting two nearly equal numbers. Convergence is quadratic:
// under ten steps reach machine precision for k' down to ~1e-300.
CompleteEllipticIntegrals agm(double kc, double k_squared) {
  if (kc == 0.0) {
    const double inf = std::numeric_limits<double>::infinity();
    return {inf, 1.0, inf};
  }
  double a = 1.0;
  double b = kc;
  double sum = 0.5 * k_squared;  // n = 0 term: 2^-1 c0^2
  double weight = 0.5;
  constexpr double kEps = std::numeric_limits<double>::epsilon();
  for (int n = 0; n < 64; ++n) {
    const double c = 0.5 * (a - b);
    const double a_next = 0.5 * (a + b);
    b = std::sqrt(a * b);
    a = a_next;
    weight *= 2.0;
    sum += weight * c * c;
    if (std::abs(c) <= kEps * a) break;
  }
  const double k_integral = std::numbers::pi / (2.0 * a);
  return {k_integral, k_integral * (1.0 - sum), k_integral * sum};
}

void check_unit_interval(double value, const char* name) {
  if (!(value >= 0.0 && value <= 1.0)) {
    throw std::invalid_argument(std::string("complete elliptic integrals: ") + name +
                                " must lie in [0, 1], got " + std::to_string(value));
  }
}

}  // namespace

CompleteEllipticIntegrals complete_elliptic_integrals(double modulus) {
  check_unit_interval(modulus, "modulus k");
  // k' = sqrt((1 - k)(1 + k)) avoids the cancellation in 1 - k^2 near k = 1.
  return agm(std::sqrt((1.0 - modulus) * (1.0 + modulus)), modulus * modulus);
}

CompleteEllipticIntegrals complete_elliptic_integrals_complementary(double complementary_modulus) {
  check_unit_interval(complementary_modulus, "complementary modulus k'");
  const double kc = complementary_modulus;
  return agm(kc, (1.0 - kc) * (1.0 + kc));
}

double elliptic_k(double modulus) { return complete_elliptic_integrals(modulus).k; }

double elliptic_e(double modulus) { return complete_elliptic_integrals(modulus).e; }

}  // namespace railval::simulation::contact
