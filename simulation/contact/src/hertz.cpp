#include "railval/simulation/contact/hertz.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>
#include <string>

#include "railval/simulation/contact/elliptic_integrals.hpp"

namespace railval::simulation::contact {
namespace {

constexpr double kPi = std::numbers::pi;
constexpr double kMinAxisRatio = 1e-12;  // below this the "ellipse" is a line contact

// Hertz (Johnson 1985, ch. 3, for the elliptical pressure p0 sqrt(1 - x^2/a^2
// - y^2/b^2), a >= b, e^2 = 1 - g^2, g = b/a): with A' the curvature along the
// major axis and B' the one along the minor axis,
//   A' = p0 b / (E* e^2 a^2) (K - E),  B' = p0 b / (E* e^2 a^2) (E / g^2 - K),
// so B'/A' = (E / (1 - e^2) - K) / (K - E). With S = (K - E)/K from the AGM
// series this is (k^2 - S) / (g^2 S), free of cancellation as g -> 1.
double curvature_ratio_of(const CompleteEllipticIntegrals& ell, double g) {
  const double k_squared = (1.0 - g) * (1.0 + g);
  const double s = ell.k_minus_e / ell.k;
  return (k_squared - s) / (g * g * s);
}

HertzFactors factors_for_axis_ratio(double g) {
  const CompleteEllipticIntegrals ell = complete_elliptic_integrals_complementary(g);
  // A' + B' = p0 E / (E* b) and N = (2/3) pi a b p0 give
  // a^3 = 3 N E / (2 pi E* g^2 (A + B)); with 1/E* = pi (k1 + k2) this is
  // a = m c with m^3 = 2 E / (pi g^2), and b = g a, n = m g.
  const double m = std::cbrt(2.0 * ell.e / (kPi * g * g));
  HertzFactors f;
  f.m = m;
  f.n = m * g;
  f.axis_ratio = g;
  f.eccentricity = std::sqrt((1.0 - g) * (1.0 + g));
  f.elliptic_k = ell.k;
  f.elliptic_e = ell.e;
  return f;
}

}  // namespace

double hertz_compliance(const ElasticMaterial& material) {
  const double e = material.youngs_modulus;
  const double nu = material.poisson_ratio;
  if (!(e > 0.0) || !std::isfinite(e) || !(nu > -1.0 && nu <= 0.5)) {
    throw std::invalid_argument("Hertz: need Young's modulus > 0 and -1 < nu <= 0.5, got E = " +
                                std::to_string(e) + " Pa, nu = " + std::to_string(nu));
  }
  return (1.0 - nu * nu) / (kPi * e);
}

HertzFactors hertz_factors_from_curvature_ratio(double ratio) {
  if (!(ratio >= 1.0) || !std::isfinite(ratio)) {
    throw std::invalid_argument("Hertz: curvature ratio must be finite and >= 1, got " +
                                std::to_string(ratio));
  }
  if (ratio == 1.0) return factors_for_axis_ratio(1.0);
  // ratio(g) falls monotonically from +inf (g -> 0) to 1 (g = 1): bisect in
  // log g, 1e-12 <= g <= 1, to a relative width of a few ulp (~60 steps).
  double lo = kMinAxisRatio;  // ratio(lo) >= ratio
  double hi = 1.0;            // ratio(hi) < ratio
  if (curvature_ratio_of(complete_elliptic_integrals_complementary(lo), lo) < ratio) {
    throw std::invalid_argument("Hertz: curvature ratio " + std::to_string(ratio) +
                                " gives an ellipse slenderer than b/a = 1e-12 (line contact)");
  }
  for (int i = 0; i < 200 && hi - lo > 4e-16 * hi; ++i) {
    const double mid = std::sqrt(lo * hi);
    const double mid_ratio =
        curvature_ratio_of(complete_elliptic_integrals_complementary(mid), mid);
    if (mid_ratio >= ratio) {
      lo = mid;
    } else {
      hi = mid;
    }
  }
  return factors_for_axis_ratio(0.5 * (lo + hi));
}

HertzFactors hertz_factors(double theta) {
  if (!(theta > 0.0 && theta <= 0.5 * kPi)) {
    throw std::invalid_argument("Hertz: theta must lie in (0, pi/2] rad, got " +
                                std::to_string(theta));
  }
  // cos(theta) = (B' - A')/(B' + A')  =>  B'/A' = (1 + cos)/(1 - cos) = cot^2(theta/2).
  const double t = std::tan(0.5 * theta);
  return hertz_factors_from_curvature_ratio(std::max(1.0, 1.0 / (t * t)));
}

HertzContact::HertzContact(double body1_curvature_x, double body1_curvature_y,
                           double body2_curvature_x, double body2_curvature_y,
                           const ElasticMaterial& body1, const ElasticMaterial& body2)
    : curvature_x_(0.5 * (body1_curvature_x + body2_curvature_x)),
      curvature_y_(0.5 * (body1_curvature_y + body2_curvature_y)),
      compliance_sum_(hertz_compliance(body1) + hertz_compliance(body2)) {
  if (!(curvature_x_ > 0.0 && curvature_y_ > 0.0) || !std::isfinite(curvature_x_) ||
      !std::isfinite(curvature_y_)) {
    throw std::invalid_argument("Hertz: relative curvatures A = " + std::to_string(curvature_x_) +
                                " 1/m and B = " + std::to_string(curvature_y_) +
                                " 1/m must both be positive and finite for an elliptical contact");
  }
  factors_ = hertz_factors_from_curvature_ratio(std::max(curvature_x_, curvature_y_) /
                                                std::min(curvature_x_, curvature_y_));
  const double sum = curvature_x_ + curvature_y_;
  c_per_force_cbrt_ = std::cbrt(3.0 * kPi * compliance_sum_ / (4.0 * sum));
  // delta = p0 b K / E* (Johnson) with p0 = 3 N / (2 pi a b) and
  // 1/E* = pi (k1 + k2): delta = 3 N K (k1 + k2) / (2 a), a = m c ~ N^(1/3).
  penetration_coeff_ =
      3.0 * factors_.elliptic_k * compliance_sum_ / (2.0 * factors_.m * c_per_force_cbrt_);
}

HertzEllipse HertzContact::at_force(double normal_force) const {
  if (!(normal_force >= 0.0) || !std::isfinite(normal_force)) {
    throw std::invalid_argument("Hertz: normal force must be finite and >= 0, got " +
                                std::to_string(normal_force));
  }
  HertzEllipse out;
  out.normal_force = normal_force;
  if (normal_force == 0.0) return out;
  const double c = c_per_force_cbrt_ * std::cbrt(normal_force);
  const double major = factors_.m * c;
  const double minor = factors_.n * c;
  // The major axis lies along the smaller relative curvature.
  const bool major_along_x = curvature_x_ <= curvature_y_;
  out.semi_axis_x = major_along_x ? major : minor;
  out.semi_axis_y = major_along_x ? minor : major;
  out.penetration = penetration(normal_force);
  out.max_pressure = 3.0 * normal_force / (2.0 * kPi * major * minor);
  return out;
}

double HertzContact::penetration(double normal_force) const {
  if (!(normal_force >= 0.0) || !std::isfinite(normal_force)) {
    throw std::invalid_argument("Hertz: normal force must be finite and >= 0, got " +
                                std::to_string(normal_force));
  }
  const double cbrt_n = std::cbrt(normal_force);
  return penetration_coeff_ * cbrt_n * cbrt_n;
}

double HertzContact::normal_force(double penetration) const {
  if (std::isnan(penetration)) throw std::invalid_argument("Hertz: penetration is NaN");
  if (penetration <= 0.0) return 0.0;
  const double r = penetration / penetration_coeff_;
  return r * std::sqrt(r);
}

}  // namespace railval::simulation::contact
