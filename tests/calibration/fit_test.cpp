#include "railval/calibration/fit.hpp"

#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>

#include "test_support.hpp"

namespace railval::calibration {
namespace {

using testing::grid_steps;
using testing::kLin2016;
using testing::kVerticalLeaky;
using testing::TrueMatrix;

// Standard deviations of the least-squares coefficients [a_P, a_Q, c] of one
// bridge regressed on [P Q 1] with white noise sd `noise`: noise *
// sqrt(diag((A^T A)^-1)).
Eigen::Vector3d coefficient_sd(const std::vector<LoadStep>& steps, double noise) {
  Eigen::MatrixXd a(static_cast<Eigen::Index>(steps.size()), 3);
  for (std::size_t i = 0; i < steps.size(); ++i) {
    a.row(static_cast<Eigen::Index>(i)) << steps[i].P_kN, steps[i].Q_kN, 1.0;
  }
  const Eigen::Matrix3d cov = (a.transpose() * a).inverse();
  return noise * cov.diagonal().array().sqrt();
}

void expect_recovered(const WheelCalibration& m, const TrueMatrix& t, const Eigen::Vector3d& sd) {
  // 5 standard deviations: a correct fit fails this with probability < 1e-6
  // per coefficient, and the seed is fixed, so the test is deterministic.
  EXPECT_NEAR(m.Kp, t.Kp, 5 * sd(0)) << m.label();
  EXPECT_NEAR(m.Epq, t.Epq, 5 * sd(1)) << m.label();
  EXPECT_NEAR(m.eps_P0, t.eps_P0, 5 * sd(2)) << m.label();
  EXPECT_NEAR(m.Eqp, t.Eqp, 5 * sd(0)) << m.label();
  EXPECT_NEAR(m.Kq, t.Kq, 5 * sd(1)) << m.label();
  EXPECT_NEAR(m.eps_Q0, t.eps_Q0, 5 * sd(2)) << m.label();
}

// Tests that the fit recovers two strongly asymmetric matrices (Lin et al.
// 2016, Eqp ~ 5 Epq; and Eqp ~ 140 Epq) within the noise of the readings.
TEST(FitCalibration, RecoversAsymmetricMatricesWithinTheNoise) {
  const double noise = 0.5;  // [ue], typical bridge noise after averaging
  auto steps = grid_steps(kLin2016, 1, 'L', noise, 11);
  const auto right = grid_steps(kVerticalLeaky, 1, 'R', noise, 12);
  steps.insert(steps.end(), right.begin(), right.end());

  Calibration cal;
  const FitSummary summary = fit_calibration(steps, FitOptions{}, cal, "steps.csv");
  ASSERT_TRUE(summary.ok) << summary.message;
  ASSERT_EQ(cal.matrices.size(), 2u);
  const Eigen::Vector3d sd = coefficient_sd(grid_steps(kLin2016, 1, 'L'), noise);
  expect_recovered(cal.matrices[0], kLin2016, sd);
  expect_recovered(cal.matrices[1], kVerticalLeaky, sd);
  // The tolerance is meaningful: swapping Epq and Eqp (the seed's transpose)
  // would be off by more than 5 times the tolerance.
  EXPECT_LT(5 * std::max(sd(0), sd(1)), 0.2 * (kLin2016.Eqp - kLin2016.Epq));

  for (const auto& m : cal.matrices) {
    const int n = m.fit.steps;
    EXPECT_EQ(n, 49);
    // E[rms^2] = noise^2 (n-3)/n; the relative sd of the rms is about
    // 1/sqrt(2(n-3)) = 10 %, so +-50 % is a 5-sigma band.
    const double expected_rms = noise * std::sqrt((n - 3.0) / n);
    EXPECT_NEAR(m.fit.rms_eps_P, expected_rms, 0.5 * expected_rms);
    EXPECT_NEAR(m.fit.rms_eps_Q, expected_rms, 0.5 * expected_rms);
    EXPECT_DOUBLE_EQ(m.fit.P_full_scale_kN, 90.0);
    EXPECT_DOUBLE_EQ(m.fit.Q_full_scale_kN, 36.0);
    // Cross-talk ratios as defined, from the fitted coefficients.
    EXPECT_DOUBLE_EQ(m.fit.crosstalk_PQ, m.Epq * 36.0 / (m.Kp * 90.0));
    EXPECT_DOUBLE_EQ(m.fit.crosstalk_QP, m.Eqp * 90.0 / (m.Kq * 36.0));
    EXPECT_GE(m.fit.condition, 1.0);
    EXPECT_LT(m.fit.condition, 3.0);
    // Noise 0.5 ue on Kp*P_fs = 66 ue is < 1 %; the worst step error is a few sd.
    EXPECT_LT(m.fit.max_error_P_pct_fs, 3.0);
    EXPECT_LT(m.fit.max_error_Q_pct_fs, 3.0);
  }
  EXPECT_EQ(cal.strain_unit, "ue");
  EXPECT_EQ(cal.source_file, "steps.csv");
  EXPECT_EQ(cal.created_utc.size(), 20u);
  EXPECT_NE(summary.brief().find("W1.L"), std::string::npos);
  EXPECT_NE(summary.brief().find("cond"), std::string::npos);
  EXPECT_NE(summary.full().find("offsets"), std::string::npos);
}

// Tests that noise-free steps give the true matrix to rounding.
TEST(FitCalibration, NoiseFreeStepsGiveTheExactMatrix) {
  Calibration cal;
  const auto summary = fit_calibration(grid_steps(kLin2016, 2, 'R'), FitOptions{}, cal, "x");
  ASSERT_TRUE(summary.ok) << summary.message;
  const auto& m = cal.matrices.at(0);
  // QR on a design of condition ~5 loses a few digits at most: 1e-12 relative.
  EXPECT_NEAR(m.Kp, kLin2016.Kp, 1e-12);
  EXPECT_NEAR(m.Epq, kLin2016.Epq, 1e-12);
  EXPECT_NEAR(m.Eqp, kLin2016.Eqp, 1e-12);
  EXPECT_NEAR(m.Kq, kLin2016.Kq, 1e-12);
  EXPECT_NEAR(m.eps_P0, kLin2016.eps_P0, 1e-10);
  EXPECT_NEAR(m.eps_Q0, kLin2016.eps_Q0, 1e-10);
  EXPECT_LT(m.fit.rms_eps_P, 1e-10);
  EXPECT_LT(m.fit.max_error_P_pct_fs, 1e-9);
  EXPECT_LT(m.fit.max_error_Q_pct_fs, 1e-9);
}

FitSummary fit(const std::vector<LoadStep>& steps, FitOptions options = {}) {
  Calibration cal;
  cal.source_file = "untouched";
  FitSummary s = fit_calibration(steps, options, cal, "steps.csv");
  if (!s.ok) {
    EXPECT_EQ(cal.source_file, "untouched") << "out assigned on failure";
  }
  return s;
}

bool contains(const std::string& text, const std::string& part) {
  return text.find(part) != std::string::npos;
}

// Tests that fewer than min_steps load steps are refused, naming the wheel and count.
TEST(FitCalibration, RefusesTooFewSteps) {
  auto steps = grid_steps(kLin2016, 3, 'L');
  steps.resize(5);
  const auto s = fit(steps);
  EXPECT_FALSE(s.ok);
  EXPECT_TRUE(contains(s.message, "W3.L")) << s.message;
  EXPECT_TRUE(contains(s.message, "5 load steps")) << s.message;
  EXPECT_TRUE(contains(s.message, "min_steps = 6")) << s.message;
  EXPECT_TRUE(s.matrices.empty());
}

// Tests that a programme without lateral load is refused.
TEST(FitCalibration, RefusesNoLateralLoad) {
  auto steps = grid_steps(kLin2016, 2, 'R');
  for (auto& st : steps) {
    st.Q_kN = 0.0;
    st.eps_Q = kLin2016.Eqp * st.P_kN;
  }
  const auto s = fit(steps);
  EXPECT_FALSE(s.ok);
  EXPECT_TRUE(contains(s.message, "W2.R")) << s.message;
  EXPECT_TRUE(contains(s.message, "no lateral load")) << s.message;
}

// Tests that a constant vertical load is refused (Kp not separable from the offset).
TEST(FitCalibration, RefusesNoVerticalVariation) {
  auto steps = grid_steps(kLin2016, 1, 'L');
  for (auto& st : steps) st.P_kN = 60.0;
  const auto s = fit(steps);
  EXPECT_FALSE(s.ok);
  EXPECT_TRUE(contains(s.message, "no vertical variation")) << s.message;
  EXPECT_TRUE(contains(s.message, "max_design_condition")) << s.message;
}

// Tests that P and Q applied in a fixed ratio are refused.
TEST(FitCalibration, RefusesCollinearLoads) {
  auto steps = grid_steps(kLin2016, 1, 'L');
  for (auto& st : steps) st.Q_kN = 0.4 * st.P_kN;
  const auto s = fit(steps);
  EXPECT_FALSE(s.ok);
  EXPECT_TRUE(contains(s.message, "collinear")) << s.message;
}

// Tests that a singular S (cross-talk product 1: the bridges see the same
// load combination) is refused by the determinant check.
TEST(FitCalibration, RefusesSingularMatrix) {
  const TrueMatrix singular{1.0, 0.5, 2.0, 1.0, 0.0, 0.0};  // det = 1 - 0.5*2 = 0
  const auto s = fit(grid_steps(singular, 4, 'R'));
  EXPECT_FALSE(s.ok);
  EXPECT_TRUE(contains(s.message, "W4.R")) << s.message;
  EXPECT_TRUE(contains(s.message, "singular")) << s.message;
}

// Tests that ill-conditioned matrices (a nearly dead lateral bridge; nearly
// dependent rows) are refused with the condition number, and that the
// threshold is the max_condition setting.
TEST(FitCalibration, RefusesIllConditionedMatrix) {
  const TrueMatrix dead_q{0.7338, 0.0361, 0.1743, 1e-3, 0.0, 0.0};  // cond ~ 2e4
  auto s = fit(grid_steps(dead_q, 1, 'L'));
  EXPECT_FALSE(s.ok);
  EXPECT_TRUE(contains(s.message, "W1.L")) << s.message;
  EXPECT_TRUE(contains(s.message, "ill-conditioned")) << s.message;
  EXPECT_TRUE(contains(s.message, "max_condition 10")) << s.message;

  const TrueMatrix dependent{1.0, 1.0, 1.0, 1.05, 0.0, 0.0};  // scaled cond ~ 165
  s = fit(grid_steps(dependent, 1, 'R'));
  EXPECT_FALSE(s.ok);
  EXPECT_TRUE(contains(s.message, "ill-conditioned")) << s.message;
  FitOptions lenient;
  lenient.max_condition = 1e3;
  s = fit(grid_steps(dependent, 1, 'R'), lenient);
  EXPECT_TRUE(s.ok) << s.message;
  EXPECT_GT(s.matrices.at(0).fit.condition, 10.0);
}

// Tests that eps_P and eps_Q swapped for one wheel (each bridge then
// responds more to the other load: cross-talks 1/c of the true ones, here
// ~1400 % and ~3400 %) is refused saying so, though its condition number is
// fine, while the other wheel's matrix is still named as fitted.
TEST(FitCalibration, RefusesSwappedBridges) {
  auto steps = grid_steps(kLin2016, 1, 'L');
  for (LoadStep s : grid_steps(kLin2016, 1, 'R')) {
    std::swap(s.eps_P, s.eps_Q);
    steps.push_back(s);
  }
  const FitSummary s = fit(steps);
  EXPECT_FALSE(s.ok);
  EXPECT_TRUE(contains(s.message, "W1.R: cross-talk")) << s.message;
  EXPECT_TRUE(contains(s.message, "(bridges swapped?)")) << s.message;
  EXPECT_FALSE(contains(s.message, "W1.L")) << s.message;
}

// Tests that a fit whose figures cannot be finite (a step of 1e308 kN, had it
// passed the reader's range: the error overflows and Kp ~ 0) is refused,
// never written with max_error_P = inf.
TEST(FitCalibration, RefusesNonFiniteFitFigures) {
  auto steps = grid_steps(kLin2016, 1, 'L');
  steps.back().P_kN = 1e308;
  const FitSummary s = fit(steps);
  EXPECT_FALSE(s.ok);
  EXPECT_TRUE(contains(s.message, "W1.L")) << s.message;
  EXPECT_TRUE(contains(s.message, "not finite")) << s.message;
}

// Tests that each bridge group and wheel angle gets its own matrix.
TEST(FitCalibration, FitsOneMatrixPerGroupAndAngle) {
  auto steps = grid_steps(kLin2016, 1, 'L', 0.0, 1, "g1");
  for (const auto& more : {grid_steps(kVerticalLeaky, 1, 'L', 0.0, 1, "g2"),
                           grid_steps(kLin2016, 2, 'L', 0.0, 1, "", 0.0),
                           grid_steps(kVerticalLeaky, 2, 'L', 0.0, 1, "", 450.0)}) {
    steps.insert(steps.end(), more.begin(), more.end());
  }
  Calibration cal;
  const auto s = fit_calibration(steps, FitOptions{}, cal, "x");
  ASSERT_TRUE(s.ok) << s.message;
  ASSERT_EQ(cal.matrices.size(), 4u);
  EXPECT_EQ(cal.matrices[0].group, "g1");
  EXPECT_NEAR(cal.matrices[0].Eqp, kLin2016.Eqp, 1e-12);
  EXPECT_EQ(cal.matrices[1].group, "g2");
  EXPECT_NEAR(cal.matrices[1].Eqp, kVerticalLeaky.Eqp, 1e-12);
  EXPECT_EQ(cal.matrices[2].angle_deg, 0.0);
  EXPECT_EQ(cal.matrices[3].angle_deg, 90.0);  // 450 deg folded into [0, 360)
  EXPECT_NEAR(cal.matrices[3].Eqp, kVerticalLeaky.Eqp, 1e-12);
}

// Tests that steps of one wheel mixing angle and no angle are refused.
TEST(FitCalibration, RefusesMixedAngleAndNoAngleSteps) {
  auto steps = grid_steps(kLin2016, 1, 'L');
  const auto angled = grid_steps(kLin2016, 1, 'L', 0.0, 1, "", 90.0);
  steps.insert(steps.end(), angled.begin(), angled.end());
  const auto s = fit(steps);
  EXPECT_FALSE(s.ok);
  EXPECT_TRUE(contains(s.message, "with and without angle_deg")) << s.message;
}

// Tests that FitOptions::validate explains each bad setting and fit refuses them.
TEST(FitOptions, ValidateExplainsBadSettings) {
  EXPECT_EQ(FitOptions{}.validate(), "");
  FitOptions o;
  o.min_steps = 3;
  EXPECT_TRUE(contains(o.validate(), "min_steps")) << o.validate();
  o = {};
  o.max_condition = 0.5;
  EXPECT_TRUE(contains(o.validate(), "max_condition")) << o.validate();
  o = {};
  o.strain_unit = "mm";
  EXPECT_TRUE(contains(o.validate(), "strain_unit")) << o.validate();
  const auto s = fit(grid_steps(kLin2016, 1, 'L'), o);
  EXPECT_FALSE(s.ok);
  EXPECT_TRUE(contains(s.message, "strain_unit")) << s.message;
}

}  // namespace
}  // namespace railval::calibration
