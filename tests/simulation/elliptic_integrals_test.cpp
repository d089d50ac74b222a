#include "railval/simulation/contact/elliptic_integrals.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <initializer_list>
#include <limits>
#include <numbers>
#include <stdexcept>

namespace railval::simulation::contact {
namespace {

constexpr double kPi = std::numbers::pi;
// The AGM converges to machine precision; a few ulp of rounding remain.
constexpr double kRel = 4e-16;

TEST(EllipticIntegrals, ClosedValuesAtZeroAndOne) {
  const auto at0 = complete_elliptic_integrals(0.0);
  EXPECT_DOUBLE_EQ(at0.k, kPi / 2);
  EXPECT_DOUBLE_EQ(at0.e, kPi / 2);
  EXPECT_EQ(at0.k_minus_e, 0.0);
  const auto at1 = complete_elliptic_integrals(1.0);
  EXPECT_TRUE(std::isinf(at1.k));
  EXPECT_EQ(at1.e, 1.0);
}

// Published values (Abramowitz & Stegun Table 17.1, parameter m = k^2 =
// 0.25, 0.5, 0.75; K(1/sqrt 2) = Gamma(1/4)^2 / (4 sqrt(pi))), 16 digits.
TEST(EllipticIntegrals, MatchPublishedValues) {
  struct Case {
    double m, k, e;
  };
  const Case cases[] = {{0.25, 1.685750354812596, 1.467462209339427},
                        {0.5, 1.854074677301372, 1.350643881047675},
                        {0.75, 2.156515647499643, 1.211056027568459}};
  for (const auto& c : cases) {
    const auto r = complete_elliptic_integrals(std::sqrt(c.m));
    // The reference values carry 16 significant digits: 1e-15 relative.
    EXPECT_NEAR(r.k, c.k, 1e-15 * c.k) << "m = " << c.m;
    EXPECT_NEAR(r.e, c.e, 1e-15 * c.e) << "m = " << c.m;
    EXPECT_NEAR(r.k_minus_e, c.k - c.e, 1e-14) << "m = " << c.m;
  }
  const double lemniscate = std::pow(std::tgamma(0.25), 2) / (4.0 * std::sqrt(kPi));
  EXPECT_NEAR(elliptic_k(std::sqrt(0.5)), lemniscate, 2e-15 * lemniscate);
}

// Legendre's relation E K' + E' K - K K' = pi/2 holds for every k and checks
// both integrals at once to machine precision, also close to k = 1.
TEST(EllipticIntegrals, SatisfyLegendreRelation) {
  for (double kc : {1e-12, 1e-6, 0.01, 0.2, 0.5, 0.8, 0.99, 1.0 - 1e-9}) {
    const auto r = complete_elliptic_integrals_complementary(kc);
    const auto rp = complete_elliptic_integrals_complementary(std::sqrt((1 - kc) * (1 + kc)));
    const double lhs = r.e * rp.k + rp.e * r.k - r.k * rp.k;
    // The terms are up to ~30 (K at k' = 1e-12) and cancel: allow ~50 ulp of them.
    EXPECT_NEAR(lhs, kPi / 2, 50 * std::numeric_limits<double>::epsilon() * r.k * rp.k)
        << "k' = " << kc;
  }
}

TEST(EllipticIntegrals, ModulusAndComplementaryFormsAgree) {
  for (double k : {0.1, 0.3, 0.7, 0.95}) {
    const auto a = complete_elliptic_integrals(k);
    const auto b = complete_elliptic_integrals_complementary(std::sqrt(1 - k * k));
    // Only the rounding of sqrt(1 - k^2) differs.
    EXPECT_NEAR(a.k, b.k, 8 * kRel * a.k);
    EXPECT_NEAR(a.e, b.e, 8 * kRel * a.e);
  }
}

// K - E ~ (pi/4) k^2 for small k must come out without cancellation.
TEST(EllipticIntegrals, DifferenceAccurateForSmallModulus) {
  const double k = 1e-6;
  const auto r = complete_elliptic_integrals(k);
  // Series: K - E = (pi/2)(k^2/2 + 3 k^4/16 + ...); next term is 1e-12 relative.
  EXPECT_NEAR(r.k_minus_e, kPi / 4 * k * k, 1e-11 * kPi / 4 * k * k);
}

TEST(EllipticIntegrals, RefuseModulusOutsideUnitInterval) {
  EXPECT_THROW(complete_elliptic_integrals(-0.1), std::invalid_argument);
  EXPECT_THROW(complete_elliptic_integrals(1.1), std::invalid_argument);
  EXPECT_THROW(complete_elliptic_integrals(std::nan("")), std::invalid_argument);
  EXPECT_THROW(complete_elliptic_integrals_complementary(-1e-3), std::invalid_argument);
}

}  // namespace
}  // namespace railval::simulation::contact
