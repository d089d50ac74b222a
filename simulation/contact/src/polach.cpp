// Polach's creep forces (creep.hpp).
//
// Sources: O. Polach, "A fast wheel-rail forces calculation computer code",
// Vehicle System Dynamics 33 Suppl. (1999) 728-739 (the method with spin);
// O. Polach, "Creep forces in simulations of traction vehicles running on
// adhesion limit", Wear 258 (2005) 992-1000 (k_A, k_S, falling friction).
// Polach writes forces with the sign of the creepage; railval's are on the
// wheel and oppose it, so every component below is negated.
//
// Without spin (Wear 2005, eqs. 2-3 and the extension; 1999: k_A = k_S = 1, A = 1):
//   F   = (2 Q mu / pi) (k_A eps / (1 + (k_A eps)^2) + arctan(k_S eps))
//   eps = (2/3) C pi a^2 b s / (Q mu),  C = 3 G c_jj / (8 a)  [N/m^3]
//       = (pi/4) G a b c_jj s / (Q mu)
//   c_jj = sqrt((C11 s_x / s)^2 + (C22 s_y / s)^2),  s = |(s_x, s_y)|
//   mu  = mu0 ((1 - A) exp(-B w) + A),  w = V s  (slip velocity, m/s)
// For eps -> 0, F -> G a b c_jj s (k_A + k_S)/2: Kalker's linear theory when
// k_A = k_S = 1; for eps -> inf, F -> Q mu.
//
// Spin (1999): the creepage magnitude is taken with the lateral part
//   s_yC = s_y + psi a  if |s_y + psi a| > |s_y|,  else s_y;
//   s_C  = sqrt(s_x^2 + s_yC^2),
// the translational force is F (eps with s_C) along (s_x, s_y)/s_C, and the
// lateral force from spin is
//   F_yS = -(9/16) a Q mu K_M [1 + 6.3 (1 - exp(-a/b))] psi / s_C
//   K_M  = |eps_M| (delta^3/3 - delta^2/2 + 1/6) - (1/3) sqrt((1 - delta^2)^3)
//   delta = (eps_M^2 - 1) / (eps_M^2 + 1)
//   eps_M = (8/3) G b sqrt(ab) c23 s_C / (Q mu [1 + 6.3 (1 - exp(-a/b))]).
// With 1 - delta = 2/(1 + eps_M^2) and 1 + delta = 2 eps_M^2/(1 + eps_M^2),
// K_M is exactly -(2/3) |eps_M| / (1 + eps_M^2)^2 (the test checks it against
// the form above); this form has no cancellation near delta = +-1. Its small
// eps_M limit gives F_yS -> G (ab)^1.5 C23 psi, Kalker's linear spin term,
// which is why eps_M carries s_C (not s_yC): then the limit holds for any s_x.
// At large pure spin F_yS falls back to zero: the slip tractions circle the
// patch centre and cancel, as in Kalker's exact theory.
//
// The 2005 factors k_A, k_S act on the translational part only; the spin term
// is the 1999 one, with the slip-dependent mu. The slip velocity uses s_C
// (= s without spin). Polach defines no spin moment: has_mz = false.
//
// Huge creepages saturate: x/(1 + x^2) and x/(1 + x^2)^2 are evaluated in 1/x
// beyond x = 1e100 (where x^2 would overflow first), so they go to 0 rather
// than inf/inf; with B = 0 the friction does not fall (no 0 x inf).
#include <fmt/format.h>

#include <cmath>
#include <numbers>

#include "railval/simulation/contact/creep.hpp"

namespace railval::simulation::contact {
namespace {

constexpr double kHuge = 1e100;  // x^2, x^4 still finite below

// x / (1 + x^2) for x >= 0; beyond kHuge 1/x (0, not NaN, at inf).
double over_one_plus_square(double x) { return x <= kHuge ? x / (1.0 + x * x) : 1.0 / x; }

// force s / sc, in that order (the usual rounding) unless force s overflows.
double along(double force, double s, double sc) {
  const double product = force * s;
  return std::isfinite(product) ? product / sc : force * (s / sc);
}

}  // namespace

std::string PolachParameters::validate() const {
  if (!(k_a > 0.0 && k_a <= 1.0)) return fmt::format("expected 0 < k_a <= 1, got {}", k_a);
  if (!(k_s > 0.0 && k_s <= k_a))
    return fmt::format("expected 0 < k_s <= k_a = {}, got {}", k_a, k_s);
  if (!(friction_ratio_a > 0.0 && std::isfinite(friction_ratio_a)))
    return fmt::format("expected A = mu_inf/mu0 > 0, got {}", friction_ratio_a);
  if (!(friction_decay_b >= 0.0 && std::isfinite(friction_decay_b)))
    return fmt::format("expected B >= 0 s/m, got {}", friction_decay_b);
  if (!(rolling_speed >= 0.0 && std::isfinite(rolling_speed)))
    return fmt::format("expected V >= 0 m/s, got {}", rolling_speed);
  return {};
}

CreepForces polach_forces(const CreepPatch& patch, const Creepages& creepages,
                          const PolachParameters& parameters) {
  CreepForces f;
  const double q = patch.normal_force;  // Q, N
  if (!(q > 0.0)) return f;             // no load, no contact
  const double a = patch.semi_axis_x;
  const double b = patch.semi_axis_y;
  const double g = patch.shear_modulus;
  const double sx = creepages.xi_x;
  const double sy = creepages.xi_y;
  const double psi = creepages.spin;  // 1/m

  const double sy_spin = sy + psi * a;
  const double syc = std::abs(sy_spin) > std::abs(sy) ? sy_spin : sy;
  const double sc = std::hypot(sx, syc);
  if (sc == 0.0) return f;  // no creepage, no force

  const double w = parameters.rolling_speed * sc;  // slip velocity, m/s
  const double a_ratio = parameters.friction_ratio_a;
  const double decay =
      parameters.friction_decay_b > 0.0 ? std::exp(-parameters.friction_decay_b * w) : 1.0;
  const double mu = patch.friction * ((1.0 - a_ratio) * decay + a_ratio);
  const double limit = q * mu;  // Q mu, N
  if (!(limit > 0.0)) return f;

  // Translational part along (s_x, s_y).
  const double s = std::hypot(sx, sy);
  if (s > 0.0) {
    const double cjj = std::hypot(patch.kalker.c11 * sx / s, patch.kalker.c22 * sy / s);
    const double eps = std::numbers::pi / 4.0 * g * a * b * cjj * sc / limit;
    const double ka_eps = parameters.k_a * eps;
    const double force = 2.0 * limit / std::numbers::pi *
                         (over_one_plus_square(ka_eps) + std::atan(parameters.k_s * eps));
    f.fx = -along(force, sx, sc);
    f.fy = -along(force, sy, sc);
  }

  // Lateral force from spin.
  if (psi != 0.0) {
    const double shape = 1.0 + 6.3 * (1.0 - std::exp(-a / b));
    const double eps_m =
        8.0 / 3.0 * g * b * std::sqrt(a * b) * patch.kalker.c23 * sc / (limit * shape);
    const double e = std::abs(eps_m);
    const double one_plus = 1.0 + e * e;
    // e / (1 + e^2)^2; beyond kHuge 1/e^3 (0 at inf).
    const double k_m =
        e <= kHuge ? -2.0 / 3.0 * e / (one_plus * one_plus) : -2.0 / 3.0 / (e * e * e);
    // Polach's F_yS = -(9/16) a Q mu K_M shape psi / s_C, negated (on the wheel).
    f.fy += 9.0 / 16.0 * a * limit * k_m * shape * psi / sc;
  }
  return f;
}

}  // namespace railval::simulation::contact
