// Tests of the creep-force laws (creep.hpp): linear theory against its closed
// form with Kalker's published coefficients; SHE, Polach and FASTSIM against
// linear theory at small creepage and against mu N at large creepage; signs,
// Polach's 2005 extension and the no-load case.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <initializer_list>
#include <numbers>
#include <stdexcept>
#include <string>
#include <vector>

#include "allocation_counter.hpp"
#include "railval/simulation/contact/creep.hpp"
#include "railval/simulation/contact/kalker_coefficients.hpp"

namespace railval::simulation::contact {
namespace {

constexpr double kG = 82e9;   // Pa (Manchester benchmark steel)
constexpr double kNu = 0.28;  // -
constexpr double kN = 10e3;   // N
constexpr double kMu = 0.3;   // -

// A patch of N = 10 kN with semi-axes a (rolling direction) and b, in m.
CreepPatch make_patch(double a, double b, double normal_force = kN) {
  CreepPatch p;
  p.semi_axis_x = a;
  p.semi_axis_y = b;
  p.normal_force = normal_force;
  p.shear_modulus = kG;
  p.friction = kMu;
  p.kalker = kalker_coefficients(a / b, kNu);
  return p;
}

// Wheel-rail sized patches: a/b = 0.5, 1 and 2 (about 7e-5 m^2, as at 10 kN).
const CreepPatch kPatches[] = {make_patch(3.5e-3, 7e-3), make_patch(5e-3, 5e-3),
                               make_patch(7e-3, 3.5e-3)};

double relative(double value, double reference) {
  return std::abs(value - reference) / std::abs(reference);
}

// Pure longitudinal, pure lateral and pure spin of "creepage size" c: the
// spin phi = c / a makes the spin slip at the leading edge, phi a, equal c.
Creepages pure(int kind, double c, const CreepPatch& p) {
  Creepages s;
  if (kind == 0) s.xi_x = c;
  if (kind == 1) s.xi_y = c;
  if (kind == 2) s.spin = c / p.semi_axis_x;
  return s;
}
constexpr const char* kKindName[] = {"xi_x", "xi_y", "spin"};

TEST(CreepModelNames, ParseAndNameRoundTripAndUnknownIsRefused) {
  for (CreepModel m : {CreepModel::kKalkerLinear, CreepModel::kShenHedrickElkins,
                       CreepModel::kPolach, CreepModel::kFastsim}) {
    EXPECT_EQ(parse_creep_model(creep_model_name(m)), m);
  }
  EXPECT_THROW(parse_creep_model("contact"), std::invalid_argument);
}

// Tests that linear theory is Fx = -G a b C11 xi_x, Fy = -G a b C22 xi_y -
// G (ab)^1.5 C23 phi with Kalker's Table E.3 values at a/b = 1, nu = 0.25
// (4.12, 3.67, 1.47, typed from Kalker 1990, Table E.3, not from the coefficient code).
// Only rounding separates the two evaluations: 1e-14.
TEST(KalkerLinear, MatchesTheClosedFormWithPublishedCoefficients) {
  CreepPatch p = make_patch(6e-3, 6e-3);
  p.kalker = kalker_coefficients(1.0, 0.25);
  const Creepages s{.xi_x = 2e-3, .xi_y = -1e-3, .spin = 0.4};
  const CreepForces f = kalker_linear_forces(p, s);
  const double ab = 6e-3 * 6e-3;
  EXPECT_NEAR(f.fx, -kG * ab * 4.12 * 2e-3, 1e-14 * std::abs(f.fx));
  const double fy = -kG * ab * 3.67 * -1e-3 - kG * std::pow(ab, 1.5) * 1.47 * 0.4;
  EXPECT_NEAR(f.fy, fy, 1e-14 * std::abs(fy));
  EXPECT_FALSE(f.has_mz);  // no C33: Mz is not defined
}

// Tests that every law's force opposes the creepage (forces on the wheel) and
// is odd in it, for each pure creepage, small and large.
TEST(CreepLaws, ForcesOpposeTheCreepageAndAreOdd) {
  const CreepPatch& p = kPatches[1];
  for (CreepModel m : {CreepModel::kKalkerLinear, CreepModel::kShenHedrickElkins,
                       CreepModel::kPolach, CreepModel::kFastsim}) {
    for (int kind = 0; kind < 3; ++kind) {
      for (double c : {1e-4, 3e-3}) {
        const CreepForces plus = creep_forces(m, p, pure(kind, c, p));
        Creepages minus_s = pure(kind, -c, p);
        const CreepForces minus = creep_forces(m, p, minus_s);
        const double along = kind == 0 ? plus.fx : plus.fy;
        const double across = kind == 0 ? plus.fy : plus.fx;
        SCOPED_TRACE(std::string(creep_model_name(m)) + " " + kKindName[kind]);
        EXPECT_LT(along, 0.0);
        // Pure xi_x gives no Fy and vice versa; pure spin gives no net Fx by
        // symmetry of the patch (FASTSIM sums +-y strips: rounding only).
        EXPECT_LE(std::abs(across), 1e-12 * std::abs(along));
        EXPECT_DOUBLE_EQ(minus.fx, -plus.fx);
        EXPECT_DOUBLE_EQ(minus.fy, -plus.fy);
        EXPECT_FALSE(plus.has_mz);
      }
    }
  }
}

// Tests that the saturating laws reduce to linear theory at creepage 1e-6
// (the 1 %). What each deviates by, so 1 % is not tight:
//  - SHE: u/3 with u = |F|/(mu N) ~ 5e-3 here, i.e. 2e-3;
//  - Polach: (2/3) eps^2 ~ 1e-5 (creepage) and 2 eps_M^2 (spin);
//  - FASTSIM: 6e-7 for xi (lateral strips and a thin trailing slip zone),
//    1/(2 nx^2) = 3.1e-4 for spin (fastsim.cpp).
// Each is also held to a bound just above its own deviation, so a wrong
// coefficient (a few % at least) cannot hide in the 1 %.
TEST(CreepLaws, SmallCreepageEqualsLinearTheory) {
  for (const CreepPatch& p : kPatches) {
    for (int kind = 0; kind < 3; ++kind) {
      const Creepages s = pure(kind, 1e-6, p);
      const CreepForces linear = kalker_linear_forces(p, s);
      const double ref = kind == 0 ? linear.fx : linear.fy;
      struct Case {
        CreepModel model;
        double own_bound;
      };
      for (const Case& c : {Case{CreepModel::kShenHedrickElkins, 3e-3},
                            Case{CreepModel::kPolach, 1e-4}, Case{CreepModel::kFastsim, 5e-4}}) {
        const CreepForces f = creep_forces(c.model, p, s);
        const double value = kind == 0 ? f.fx : f.fy;
        SCOPED_TRACE(std::string(creep_model_name(c.model)) + " " + kKindName[kind] +
                     " a/b=" + std::to_string(p.semi_axis_x / p.semi_axis_y));
        EXPECT_LT(relative(value, ref), 0.01);
        EXPECT_LT(relative(value, ref), c.own_bound);
      }
    }
  }
}

// Tests that FASTSIM converges to linear theory with the grid, at creepage
// 1e-9 where the patch is in adhesion to 1e-6 of its length (at 1e-6 a thin
// trailing slip zone adds ~1e-6 and hides the grid error at fine grids). For
// xi the traction is linear in x, so only the lateral strips err: 4.2e-7 at
// ny = 40 measured, 1e-6 allowed. For spin the centre rule along x errs by
// 1/(2 nx^2) (measured to 3 digits), so the error must fall by ~4 per
// doubling (3.5 allowed) and stay within 0.6/nx^2.
TEST(Fastsim, ConvergesToLinearTheoryWithTheGrid) {
  for (const CreepPatch& p : kPatches) {
    for (int kind = 0; kind < 2; ++kind) {
      const Creepages s = pure(kind, 1e-9, p);
      const CreepForces linear = kalker_linear_forces(p, s);
      const CreepForces f = fastsim_forces(p, s, {.nx = 40, .ny = 40});
      EXPECT_LT(relative(kind == 0 ? f.fx : f.fy, kind == 0 ? linear.fx : linear.fy), 1e-6);
    }
    const Creepages s = pure(2, 1e-9, p);
    const double ref = kalker_linear_forces(p, s).fy;
    double previous = 1.0;
    for (int n : {10, 20, 40, 80}) {
      const double error = relative(fastsim_forces(p, s, {.nx = n, .ny = n}).fy, ref);
      SCOPED_TRACE(n);
      EXPECT_LT(error, 0.6 / (n * n));
      EXPECT_LT(error, previous / 3.5);
      previous = error;
    }
  }
}

// Tests that each saturating law gives |F| -> mu N at large creepage. At
// 0.1 the linear force is ~500 mu N, so:
//  - SHE is exactly mu N for u >= 3 (rounding only);
//  - Polach falls short by (4/(3 pi)) / eps^3, under 1e-7;
//  - FASTSIM slides everywhere but the first element and its centre rule
//    overestimates the bound's integral by 1/(2 nx^2) = 3e-4.
// 0.5 % (the issue's) is far above all three; a wrong mu N (a factor, a
// mistaken pressure normalisation) is not. With xi_x and xi_y together (no
// spin) the direction is each law's own, exactly (rounding only): Polach's
// force lies along the creepage, SHE keeps linear theory's direction
// (C11 xi_x, C22 xi_y), and so does FASTSIM, whose slip rule only scales the
// elastic traction increment (xi_x/L1, xi_y/L2), parallel to it.
TEST(CreepLaws, LargeCreepageSaturatesAtMuN) {
  const double limit = kMu * kN;
  for (const CreepPatch& p : kPatches) {
    for (CreepModel m :
         {CreepModel::kShenHedrickElkins, CreepModel::kPolach, CreepModel::kFastsim}) {
      for (const Creepages s : {Creepages{.xi_x = 0.1}, Creepages{.xi_y = 0.1},
                                Creepages{.xi_x = -0.06, .xi_y = 0.08}}) {
        const CreepForces f = creep_forces(m, p, s);
        SCOPED_TRACE(std::string(creep_model_name(m)) + " xi_x=" + std::to_string(s.xi_x));
        EXPECT_LT(relative(std::hypot(f.fx, f.fy), limit), 0.005);
        const double direction = m == CreepModel::kPolach
                                     ? std::atan2(s.xi_y, s.xi_x)
                                     : std::atan2(p.kalker.c22 * s.xi_y, p.kalker.c11 * s.xi_x);
        EXPECT_NEAR(std::atan2(-f.fy, -f.fx), direction, 1e-12);
      }
    }
  }
}

// Tests that creepages up to the largest doubles (1e308, where the tractions
// and Polach's eps overflow) still saturate at mu N along the same direction
// as at 0.1, never 0 or NaN (FASTSIM gave Fx = 0 from 1e150 on). SHE and
// Polach saturate exactly (rounding); FASTSIM's fully sliding patch carries
// mu N (1 + 1/(2 nx^2)) on its default grid as at 0.1, so the same 0.5 %.
TEST(CreepLaws, HugeCreepagesSaturateAtMuNNeverNonFinite) {
  const double limit = kMu * kN;
  for (const CreepPatch& p : kPatches) {
    for (CreepModel m :
         {CreepModel::kShenHedrickElkins, CreepModel::kPolach, CreepModel::kFastsim}) {
      for (const double c : {1e3, 1e150, 1e300, 1e308, -1.7e308}) {
        for (const Creepages s :
             {Creepages{.xi_x = c}, Creepages{.xi_y = c},
              Creepages{.xi_x = -0.6 * c, .xi_y = 0.8 * c}, Creepages{.xi_x = c, .spin = c}}) {
          SCOPED_TRACE(std::string(creep_model_name(m)) + " xi_x=" + std::to_string(s.xi_x) +
                       " xi_y=" + std::to_string(s.xi_y) + " spin=" + std::to_string(s.spin));
          const CreepForces f = creep_forces(m, p, s);
          ASSERT_TRUE(std::isfinite(f.fx) && std::isfinite(f.fy)) << f.fx << " " << f.fy;
          if (s.spin != 0.0) {
            // Spin and creepage together: bounded by mu N, not zero.
            EXPECT_LT(std::hypot(f.fx, f.fy), limit * 1.005);
            EXPECT_GT(std::hypot(f.fx, f.fy), 0.5 * limit);
            continue;
          }
          EXPECT_LT(relative(std::hypot(f.fx, f.fy), limit), 0.005);
          const double x = s.xi_x / std::abs(c), y = s.xi_y / std::abs(c);  // no overflow
          const double direction = m == CreepModel::kPolach
                                       ? std::atan2(y, x)
                                       : std::atan2(p.kalker.c22 * y, p.kalker.c11 * x);
          // Modulo 2 pi: -0 and +0 lateral forces put pi on either side.
          EXPECT_NEAR(std::remainder(std::atan2(-f.fy, -f.fx) - direction, 2 * std::numbers::pi),
                      0.0, 1e-12);
        }
      }
    }
  }
}

// Tests SHE against its formula at u = 1.5: mu N (1.5 - 0.75 + 0.125) =
// 0.875 mu N (rounding only), and that it is continuous at u = 3.
TEST(ShenHedrickElkins, FollowsTheCubicAndMeetsMuNAtThree) {
  const CreepPatch& p = kPatches[1];
  const double limit = kMu * kN;
  const double per_xi = kG * p.semi_axis_x * p.semi_axis_y * p.kalker.c11;  // N
  const CreepForces f = shen_hedrick_elkins_forces(p, {.xi_x = 1.5 * limit / per_xi});
  EXPECT_NEAR(f.fx, -0.875 * limit, 1e-12 * limit);
  const CreepForces below = shen_hedrick_elkins_forces(p, {.xi_x = 3 * limit / per_xi * 0.999999});
  EXPECT_NEAR(below.fx, -limit, 1e-9 * limit);
}

// Polach (1999) as printed (forces with the creepage's sign; K_M in its delta
// form, not the simplified K_M of polach.cpp): an independent transcription
// of the whole method, spin rule s_yC included.
struct PolachReference {
  double fx, fy;
};
PolachReference polach_1999_as_printed(const CreepPatch& p, const Creepages& s) {
  const double a = p.semi_axis_x, b = p.semi_axis_y, q = p.normal_force, f = p.friction;
  const double syc =
      std::abs(s.xi_y + s.spin * a) > std::abs(s.xi_y) ? s.xi_y + s.spin * a : s.xi_y;
  const double sc = std::sqrt(s.xi_x * s.xi_x + syc * syc);
  const double sn = std::sqrt(s.xi_x * s.xi_x + s.xi_y * s.xi_y);
  const double cjj = sn > 0 ? std::sqrt(std::pow(p.kalker.c11 * s.xi_x / sn, 2) +
                                        std::pow(p.kalker.c22 * s.xi_y / sn, 2))
                            : 0.0;
  const double c = 3.0 / 8.0 * kG / a * cjj;  // N/m^3
  const double eps = 2.0 / 3.0 * c * std::numbers::pi * a * a * b / (q * f) * sc;
  const double force = 2.0 * q * f / std::numbers::pi * (eps / (1 + eps * eps) + std::atan(eps));
  const double shape = 1.0 + 6.3 * (1.0 - std::exp(-a / b));
  const double eps_m = 8.0 / 3.0 * kG * b * std::sqrt(a * b) / (q * f) * p.kalker.c23 * sc / shape;
  const double delta = (eps_m * eps_m - 1.0) / (eps_m * eps_m + 1.0);
  const double k_m =
      std::abs(eps_m) * (std::pow(delta, 3) / 3.0 - delta * delta / 2.0 + 1.0 / 6.0) -
      std::sqrt(std::pow(1.0 - delta * delta, 3)) / 3.0;
  const double fys = -9.0 / 16.0 * a * q * f * k_m * shape * s.spin / sc;
  return {force * s.xi_x / sc, force * s.xi_y / sc + fys};
}

// Tests polach_forces against that transcription for pure spin with eps_M
// from 0.01 to 30 and for combined creepages on both sides of the s_yC rule
// (spin adding to xi_y, and opposing it so that s_yC = xi_y). The printed
// K_M loses digits to cancellation near delta = 1 (at eps_M = 30 a difference
// of O(1) terms times 30, ~1e-14 of 7e-7): 1e-9 relative covers that.
TEST(Polach, FollowsThePublishedFormulasWithSpin) {
  for (const CreepPatch& p : kPatches) {
    const double a = p.semi_axis_x;
    const double b = p.semi_axis_y;
    const double shape = 1.0 + 6.3 * (1.0 - std::exp(-a / b));
    std::vector<Creepages> cases;
    for (double eps_m : {0.01, 0.3, 1.0, 2.0, 7.0, 30.0}) {
      // Pure spin: s_C = |phi a|; phi for this eps_M.
      const double sc =
          eps_m * kMu * kN * shape / (8.0 / 3.0 * kG * b * std::sqrt(a * b) * p.kalker.c23);
      cases.push_back({.spin = sc / a});
    }
    for (double c : {1e-4, 2e-3}) {
      cases.push_back({.xi_x = c, .xi_y = c, .spin = 0.5 * c / a});        // s_yC = xi_y + phi a
      cases.push_back({.xi_x = c, .xi_y = c, .spin = -0.5 * c / a});       // s_yC = xi_y
      cases.push_back({.xi_x = -c, .xi_y = 0.2 * c, .spin = -3 * c / a});  // sign change
    }
    for (const Creepages& s : cases) {
      const PolachReference ref = polach_1999_as_printed(p, s);
      const CreepForces f = polach_forces(p, s);
      SCOPED_TRACE(std::to_string(s.xi_x) + " " + std::to_string(s.xi_y) + " " +
                   std::to_string(s.spin));
      EXPECT_NEAR(f.fx, -ref.fx, 1e-9 * std::abs(ref.fx) + 1e-300);
      EXPECT_NEAR(f.fy, -ref.fy, 1e-9 * std::abs(ref.fy));
    }
  }
}

// Tests that the 2005 parameters at their neutral values (k_a = k_s = 1,
// A = 1, B = 0) give the 1999 model bit for bit (mu = mu0 (0 e^0 + 1) exactly).
TEST(Polach, NeutralExtensionIsThe1999Model) {
  const PolachParameters neutral{.k_a = 1.0,
                                 .k_s = 1.0,
                                 .friction_ratio_a = 1.0,
                                 .friction_decay_b = 0.0,
                                 .rolling_speed = 30.0};
  EXPECT_EQ(neutral.validate(), "");
  for (const CreepPatch& p : kPatches) {
    for (const Creepages s : {Creepages{.xi_x = 1e-6}, Creepages{.xi_x = 2e-3, .xi_y = -1e-3},
                              Creepages{.xi_y = 1e-3, .spin = 0.5}, Creepages{.xi_y = 0.1}}) {
      const CreepForces f1999 = polach_forces(p, s);
      const CreepForces f2005 = polach_forces(p, s, neutral);
      EXPECT_EQ(f1999.fx, f2005.fx);
      EXPECT_EQ(f1999.fy, f2005.fy);
    }
  }
}

// Tests the 2005 reduction factors: at small creepage F -> linear theory
// times (k_a + k_s)/2 (arctan and eps/(1+eps^2) both ~ eps); the residue is
// O(eps^2) ~ 1e-5 at creepage 1e-6, so 1e-4 relative.
TEST(Polach, ReductionFactorsScaleTheInitialSlope) {
  const PolachParameters reduced{.k_a = 0.6, .k_s = 0.2};
  ASSERT_EQ(reduced.validate(), "");
  for (const CreepPatch& p : kPatches) {
    for (int kind = 0; kind < 2; ++kind) {
      const Creepages s = pure(kind, 1e-6, p);
      const CreepForces linear = kalker_linear_forces(p, s);
      const CreepForces f = polach_forces(p, s, reduced);
      EXPECT_LT(relative(kind == 0 ? f.fx : f.fy, 0.4 * (kind == 0 ? linear.fx : linear.fy)), 1e-4);
    }
  }
}

// Tests Polach 2005 falling friction: with A = 0.4, B = 0.6 s/m at V = 30 m/s
// and xi_x = 0.5 (w = 15 m/s) mu = mu0 (0.4 + 0.6 e^-9) = 1.0002 mu0 A, and
// F falls short of Q mu by (2/pi)(1/k_s - 1)/eps ~ 5e-4 with k_s = 0.3
// (eps ~ 3e3): within 0.5 % of mu0 A N. The force must also have a maximum above that
// (the adhesion optimum) at a smaller creepage.
TEST(Polach, FallingFrictionSaturatesAtMu0TimesA) {
  const PolachParameters wet{.k_a = 1.0,
                             .k_s = 0.3,
                             .friction_ratio_a = 0.4,
                             .friction_decay_b = 0.6,
                             .rolling_speed = 30.0};
  ASSERT_EQ(wet.validate(), "");
  for (const CreepPatch& p : kPatches) {
    const CreepForces f = polach_forces(p, {.xi_x = 0.5}, wet);
    EXPECT_LT(relative(-f.fx, kMu * 0.4 * kN), 0.005);
    double peak = 0.0;
    for (double xi = 1e-4; xi < 0.5; xi *= 1.1) {
      peak = std::max(peak, -polach_forces(p, {.xi_x = xi}, wet).fx);
    }
    EXPECT_GT(peak, 1.2 * -f.fx);
  }
}

TEST(Polach, ParametersOutsideTheirRangesAreExplained) {
  const auto names = [](const PolachParameters& p, const char* what) {
    return p.validate().find(what) != std::string::npos;
  };
  EXPECT_TRUE(names({.k_a = 0.0}, "k_a"));
  EXPECT_TRUE(names({.k_a = 0.5, .k_s = 0.6}, "k_s"));
  EXPECT_TRUE(names({.friction_ratio_a = 0.0}, "A ="));
  EXPECT_TRUE(names({.friction_decay_b = -1.0}, "B >="));
  EXPECT_TRUE(names({.rolling_speed = std::nan("")}, "V >="));
}

// Tests that no load (N = 0, or a negative N from a separating contact) and
// no creepage both give exactly zero force, never NaN (SHE and Polach divide
// by mu N and by |creepage| where not guarded).
TEST(CreepLaws, NoLoadAndNoCreepageGiveZero) {
  for (CreepModel m : {CreepModel::kKalkerLinear, CreepModel::kShenHedrickElkins,
                       CreepModel::kPolach, CreepModel::kFastsim}) {
    for (double n : {0.0, -5.0}) {
      const CreepForces f = creep_forces(m, make_patch(5e-3, 5e-3, n), {1e-3, 1e-3, 0.5});
      EXPECT_EQ(f.fx, 0.0) << creep_model_name(m);
      EXPECT_EQ(f.fy, 0.0) << creep_model_name(m);
    }
    const CreepForces f = creep_forces(m, kPatches[0], {});
    EXPECT_EQ(f.fx, 0.0) << creep_model_name(m);
    EXPECT_EQ(f.fy, 0.0) << creep_model_name(m);
  }
}

// Tests that no law allocates per call (the simulator calls them for every
// contact at every step), counted with the replaced operator new.
TEST(CreepLaws, CallsDoNotAllocate) {
  const PolachParameters wet{.k_a = 0.8,
                             .k_s = 0.3,
                             .friction_ratio_a = 0.4,
                             .friction_decay_b = 0.6,
                             .rolling_speed = 30.0};
  double sink = 0.0;
  const std::size_t before = railval::test::allocation_count();
  for (CreepModel m : {CreepModel::kKalkerLinear, CreepModel::kShenHedrickElkins,
                       CreepModel::kPolach, CreepModel::kFastsim}) {
    for (const CreepPatch& p : kPatches) {
      const CreepForces f = creep_forces(m, p, {2e-3, -1e-3, 0.5}, wet);
      sink += f.fx + f.fy;
    }
  }
  EXPECT_EQ(railval::test::allocation_count() - before, 0u);
  EXPECT_TRUE(std::isfinite(sink));
}

TEST(Fastsim, GridOutsideItsRangeIsRefused) {
  EXPECT_THROW(fastsim_forces(kPatches[0], {.xi_x = 1e-3}, {.nx = 0, .ny = 10}),
               std::invalid_argument);
  EXPECT_THROW(
      fastsim_forces(kPatches[0], {.xi_x = 1e-3}, {.nx = 10, .ny = kFastsimMaxElements + 1}),
      std::invalid_argument);
}

}  // namespace
}  // namespace railval::simulation::contact
