#include "railval/validation/fit_solver.hpp"

#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

namespace railval::validation {
namespace {

using Point = std::vector<double>;
using Model = std::function<std::vector<double>(const Point&)>;

// A batch function from a one-point model, recording every batch it is given.
struct Recorder {
  Model model;
  std::vector<std::vector<Point>> batches;
  BatchResiduals batch() {
    return [this](const std::vector<Point>& points) {
      batches.push_back(points);
      std::vector<std::vector<double>> out;
      for (const Point& p : points) out.push_back(model(p));
      return out;
    };
  }
  std::size_t points() const {
    std::size_t n = 0;
    for (const auto& b : batches) n += b.size();
    return n;
  }
};

FitParameter parameter(std::string name, double start, double scale = 1.0,
                       double lower = -std::numeric_limits<double>::infinity(),
                       double upper = std::numeric_limits<double>::infinity()) {
  FitParameter p;
  p.name = std::move(name);
  p.start = start;
  p.scale = scale;
  p.lower = lower;
  p.upper = upper;
  return p;
}

// Options that run a linear or zero-residual problem to the rounding floor:
// Ceres stops on these only when the step or cost change is at the level of
// double rounding, so the closed-form comparisons below are not limited by the
// stopping rule.
FitOptions tight() {
  FitOptions o;
  o.max_iterations = 100;
  o.function_tolerance = 1e-15;
  o.gradient_tolerance = 1e-14;
  o.parameter_tolerance = 1e-14;
  return o;
}

double relative(double a, double b) { return std::abs(a - b) / std::max(std::abs(b), 1e-300); }

// Tests the linear least-squares closed form: for r = (A x - y) / sigma the
// estimate is the normal-equations solution x^ = (A^T A)^-1 A^T y and the
// covariance s^2 sigma^2 (A^T A)^-1 with s^2 = |r(x^)|^2 / (m - n). The forward
// difference Jacobian of a linear model is exact but for rounding
// (eps |r| / h ~ 1e-12 relative), and the tight tolerances stop LM at the
// rounding floor, so 1e-6 relative is a wide margin. The scales (1, 10, 0.1)
// exercise the conversion between u = x / scale and parameter units.
TEST(FitSolver, LinearModelGivesTheNormalEquationsSolutionAndItsCovariance) {
  const int m = 30;
  const double sigma = 0.1;
  Eigen::MatrixXd a(m, 3);
  Eigen::VectorXd y(m);
  std::mt19937_64 rng(11);
  std::normal_distribution<double> noise(0.0, sigma);
  const Eigen::Vector3d truth(1.0, -20.0, 0.05);
  for (int i = 0; i < m; ++i) {
    const double t = i / double(m - 1);
    a.row(i) << 1.0, 0.1 * t, 20.0 * t * t;
    y[i] = a.row(i).dot(truth) + noise(rng);
  }
  Recorder rec;
  rec.model = [&](const Point& x) {
    const Eigen::VectorXd r = (a * Eigen::Map<const Eigen::Vector3d>(x.data()) - y) / sigma;
    return std::vector<double>(r.data(), r.data() + m);
  };
  const std::vector<FitParameter> ps{parameter("c0", 0.0, 1.0), parameter("c1", 0.0, 10.0),
                                     parameter("c2", 0.0, 0.1)};
  const FitSummary s = fit_parameters(ps, m, rec.batch(), tight());

  const Eigen::MatrixXd ata = a.transpose() * a;
  const Eigen::Vector3d xhat = ata.ldlt().solve(a.transpose() * y);
  const double s2 = (a * xhat - y).squaredNorm() / (sigma * sigma) / (m - 3);
  const Eigen::Matrix3d cov = s2 * sigma * sigma * ata.inverse();
  ASSERT_TRUE(s.usable) << s.full();
  ASSERT_TRUE(s.covariance_ok) << s.full();
  EXPECT_LT(relative(s.residual_variance, s2), 1e-6);
  for (int j = 0; j < 3; ++j) {
    EXPECT_LT(relative(s.parameters[j].estimate, xhat[j]), 1e-6) << j;
    EXPECT_LT(relative(s.parameters[j].standard_error, std::sqrt(cov(j, j))), 1e-6) << j;
    for (int k = 0; k < 3; ++k) {
      EXPECT_LT(std::abs(s.covariance(j, k) - cov(j, k)), 1e-6 * std::sqrt(cov(j, j) * cov(k, k)))
          << j << "," << k;
    }
  }
  EXPECT_TRUE(s.non_identifiable.empty()) << s.full();
  EXPECT_NEAR(s.correlation(0, 0), 1.0, 1e-12);
  EXPECT_EQ(s.evaluations, rec.points());
}

// Tests convergence of a noiseless nonlinear model, a damped oscillation
// y = A exp(-zeta t) cos(omega t) (truth A 2, zeta 0.3 1/s, omega 3 rad/s, t in
// [0, 2] s) from a start 30 % off in every parameter. The residuals vanish at
// the truth, which is then a fixed point of Gauss–Newton whatever the
// finite-difference error of the Jacobian, so the only limit is the stopping
// rule: 1e-6 relative is far above the tight tolerances' floor.
TEST(FitSolver, NoiselessDampedOscillationFromThirtyPercentOffRecoversTheTruth) {
  const double truth[3] = {2.0, 0.3, 3.0};
  const auto y = [](const Point& x, double t) {
    return x[0] * std::exp(-x[1] * t) * std::cos(x[2] * t);
  };
  Recorder rec;
  rec.model = [&](const Point& x) {
    std::vector<double> r;
    for (int i = 0; i <= 100; ++i) {
      const double t = 0.02 * i;
      r.push_back(y(x, t) - y({truth[0], truth[1], truth[2]}, t));
    }
    return r;
  };
  const std::vector<FitParameter> ps{parameter("amplitude", 1.3 * truth[0], 1.0, 0.0, 10.0),
                                     parameter("decay_1_s", 0.7 * truth[1], 0.1, 0.0, 5.0),
                                     parameter("omega_rad_s", 1.3 * truth[2], 1.0, 0.1, 20.0)};
  const FitSummary s = fit_parameters(ps, 101, rec.batch(), tight());
  ASSERT_TRUE(s.usable) << s.full();
  for (int j = 0; j < 3; ++j)
    EXPECT_LT(relative(s.parameters[j].estimate, truth[j]), 1e-6) << s.full();
  EXPECT_LT(s.final_cost, 1e-20);
  EXPECT_GT(s.initial_cost, 1.0);  // the start is far: the convergence is not trivial
}

// Tests the bounds: y = a t + b with truth a = 2, b = 1, noiseless. With a
// limited to [0, 1.5] the constrained least squares has a = 1.5 and b the
// mean of y - 1.5 t = 1 + 0.5 mean(t) (closed form of the one-parameter fit);
// with a limited to [2.5, 4] it has a = 2.5 and b = 1 - 0.5 mean(t). Ceres
// projects onto the box, so the bound is met to the at-bound tolerance (1e-6
// scale) and b to 1e-6 (linear: see the first test).
TEST(FitSolver, TruthOutsideTheBoundsEndsAtTheBoundWithTheFlagSet) {
  Recorder rec;
  double mean_t = 0.0;
  for (int i = 0; i < 20; ++i) mean_t += 0.1 * i / 20.0;
  rec.model = [](const Point& x) {
    std::vector<double> r;
    for (int i = 0; i < 20; ++i) r.push_back(x[0] * 0.1 * i + x[1] - (2.0 * 0.1 * i + 1.0));
    return r;
  };
  {
    const std::vector<FitParameter> ps{parameter("a", 0.5, 1.0, 0.0, 1.5), parameter("b", 0.0)};
    const FitSummary s = fit_parameters(ps, 20, rec.batch(), tight());
    EXPECT_NEAR(s.parameters[0].estimate, 1.5, 1e-6) << s.full();
    EXPECT_TRUE(s.parameters[0].at_upper);
    EXPECT_FALSE(s.parameters[0].at_lower);
    EXPECT_FALSE(s.parameters[1].at_upper || s.parameters[1].at_lower);
    EXPECT_NEAR(s.parameters[1].estimate, 1.0 + 0.5 * mean_t, 1e-6) << s.full();
    // The active set holds a at its bound once the gradient presses on it;
    // Ceres' projected steps alone stalled here (84 iterations, b still 0.06
    // off after 100): a linear two-parameter problem with one parameter held
    // needs a handful of iterations, 20 is a wide margin.
    EXPECT_LE(s.iterations, 20) << s.full();
    EXPECT_NE(s.full().find("AT UPPER BOUND"), std::string::npos);
  }
  {
    const std::vector<FitParameter> ps{parameter("a", 3.0, 1.0, 2.5, 4.0), parameter("b", 0.0)};
    const FitSummary s = fit_parameters(ps, 20, rec.batch(), tight());
    EXPECT_NEAR(s.parameters[0].estimate, 2.5, 1e-6) << s.full();
    EXPECT_TRUE(s.parameters[0].at_lower);
    EXPECT_FALSE(s.parameters[0].at_upper);
    EXPECT_NEAR(s.parameters[1].estimate, 1.0 - 0.5 * mean_t, 1e-6);
  }
}

// Tests identifiability: a model that depends only on a + b has Jacobian
// columns equal (to rounding), so the column-normalised Jacobian has one zero
// singular value with right singular vector (1, -1)/sqrt(2); the covariance is
// not computable. The sum itself is the one-parameter least squares
// sum t y / sum t^2 (1e-6: linear, see the first test).
TEST(FitSolver, ModelOfASumReportsTheDifferenceNonIdentifiable) {
  std::mt19937_64 rng(5);
  std::normal_distribution<double> noise(0.0, 0.1);
  std::vector<double> t, y;
  double sty = 0.0, stt = 0.0;
  for (int i = 1; i <= 25; ++i) {
    t.push_back(0.2 * i);
    y.push_back(3.0 * t.back() + noise(rng));
    sty += t.back() * y.back();
    stt += t.back() * t.back();
  }
  Recorder rec;
  rec.model = [&](const Point& x) {
    std::vector<double> r;
    for (std::size_t i = 0; i < t.size(); ++i) r.push_back(((x[0] + x[1]) * t[i] - y[i]) / 0.1);
    return r;
  };
  const std::vector<FitParameter> ps{parameter("a", 1.0), parameter("b", 0.5)};
  const FitSummary s = fit_parameters(ps, t.size(), rec.batch(), tight());
  ASSERT_TRUE(s.usable) << s.full();
  EXPECT_LT(relative(s.parameters[0].estimate + s.parameters[1].estimate, sty / stt), 1e-6);
  ASSERT_EQ(s.non_identifiable.size(), 1u) << s.full();
  const NonIdentifiable& v = s.non_identifiable[0];
  EXPECT_LT(v.singular_value_ratio, 1e-6);
  ASSERT_EQ(v.combination.size(), 2u);
  EXPECT_NEAR(std::abs(v.combination[0]), std::sqrt(0.5), 1e-6);
  EXPECT_NEAR(std::abs(v.combination[1]), std::sqrt(0.5), 1e-6);
  EXPECT_LT(v.combination[0] * v.combination[1], 0.0);  // a difference, not a sum
  EXPECT_NE(v.text.find("0.707 a"), std::string::npos) << v.text;
  EXPECT_NE(v.text.find("0.707 b"), std::string::npos) << v.text;
  EXPECT_FALSE(s.covariance_ok) << s.full();
  EXPECT_FALSE(s.covariance_message.empty());
  EXPECT_TRUE(std::isnan(s.parameters[0].standard_error));
  EXPECT_TRUE(std::isnan(s.covariance(0, 1)));
}

// Tests the multi-start on r(x) = [(x + 1.5)(x - 2), 0.3 (x + 1.5)], x in
// [-3, 3]: the global minimum is x = -1.5 (cost 0); a local one lies near 2
// (cost 0.5 * 0.09 * 3.5^2 = 0.55), separated by a maximum near 0.25. A single
// start at 2.5 stays in the local basin; 8 starts (7 Latin-hypercube points,
// 4 of them in [-3, 0]) find the global one to 1e-6 (zero residual, see the
// second test).
TEST(FitSolver, MultiStartLeavesTheWrongBasin) {
  Recorder rec;
  rec.model = [](const Point& x) {
    return std::vector<double>{(x[0] + 1.5) * (x[0] - 2.0), 0.3 * (x[0] + 1.5)};
  };
  const std::vector<FitParameter> ps{parameter("x", 2.5, 1.0, -3.0, 3.0)};
  FitOptions o = tight();
  const FitSummary single = fit_parameters(ps, 2, rec.batch(), o);
  EXPECT_GT(single.parameters[0].estimate, 1.5) << single.full();
  EXPECT_GT(single.final_cost, 0.5);
  EXPECT_EQ(single.starts.size(), 1u);

  o.starts = 8;
  o.refine = 3;
  o.seed = 3;
  const FitSummary multi = fit_parameters(ps, 2, rec.batch(), o);
  EXPECT_NEAR(multi.parameters[0].estimate, -1.5, 1e-6) << multi.full();
  EXPECT_LT(multi.final_cost, 1e-12);
  ASSERT_EQ(multi.starts.size(), 8u);
  EXPECT_EQ(multi.starts[0].start[0], 2.5);  // the given start comes first
  int refined = 0;
  for (const StartResult& r : multi.starts) refined += r.refined ? 1 : 0;
  EXPECT_EQ(refined, 3);
  // The chosen start is the lowest final cost of all starts.
  for (const StartResult& r : multi.starts) EXPECT_GE(r.final_cost, multi.final_cost);
}

// Tests the robust loss against gross outliers: y = a + b t (t in [0, 1], 50
// samples, sigma 0.01) with samples 40..44 raised by 0.5 (50 sigma), residuals
// divided by sigma. The plain estimate is the normal-equations solution, biased
// by (A^T A)^-1 A^T delta. Huber's loss (scale k = 1.345, 95 % efficiency at
// the normal; Huber 1964) caps each residual's pull at k, as if an outlier were
// only k sigma off: its error is bounded by |(A^T A)^-1 A^T (k sigma on the
// outliers)| plus 4 noise standard errors (of 1/0.95 the least-squares
// variance). The plain error must exceed that bound (else the test would not
// show anything).
TEST(FitSolver, HuberLossResistsGrossOutliers) {
  const int m = 50;
  const double sigma = 0.01, k = 1.345;
  Eigen::MatrixXd a(m, 2);
  Eigen::VectorXd y(m), capped = Eigen::VectorXd::Zero(m);
  std::mt19937_64 rng(21);
  std::normal_distribution<double> noise(0.0, sigma);
  for (int i = 0; i < m; ++i) {
    const double t = i / double(m - 1);
    a.row(i) << 1.0, t;
    y[i] = 1.0 + 2.0 * t + noise(rng);
    if (i >= 40 && i < 45) {
      y[i] += 0.5;
      capped[i] = k * sigma;
    }
  }
  Recorder rec;
  rec.model = [&](const Point& x) {
    std::vector<double> r;
    for (int i = 0; i < m; ++i) r.push_back((x[0] + x[1] * a(i, 1) - y[i]) / sigma);
    return r;
  };
  const std::vector<FitParameter> ps{parameter("a", 0.0), parameter("b", 0.0)};
  FitOptions o = tight();
  const FitSummary plain = fit_parameters(ps, m, rec.batch(), o);
  o.loss = FitOptions::Loss::kHuber;
  o.loss_scale = k;
  const FitSummary huber = fit_parameters(ps, m, rec.batch(), o);

  const Eigen::MatrixXd ata = a.transpose() * a;
  const Eigen::Vector2d ls = ata.ldlt().solve(a.transpose() * y);
  const Eigen::Vector2d cap_bias = ata.ldlt().solve(a.transpose() * capped);
  const Eigen::Vector2d truth(1.0, 2.0);
  for (int j = 0; j < 2; ++j) {
    EXPECT_LT(relative(plain.parameters[j].estimate, ls[j]), 1e-6);
    const double se = sigma * std::sqrt(ata.inverse()(j, j) / 0.95);
    const double bound = std::abs(cap_bias[j]) + 4.0 * se;
    EXPECT_LT(std::abs(huber.parameters[j].estimate - truth[j]), bound) << huber.full();
    EXPECT_GT(std::abs(plain.parameters[j].estimate - truth[j]), 3.0 * bound) << plain.full();
  }
  EXPECT_TRUE(huber.usable);
}

// Tests the batching contract. Forward differences: after the start batch (the
// one given start), every batch is a residual-only trial point (1) or a whole
// Jacobian (n = 3 points, never n + 1: the base point comes from the cache),
// and the Jacobian batches are as many as Ceres' Jacobian evaluations. Central:
// 2n. Every point evaluated is counted (evaluations = points passed) and lies
// in the bounds; the start sits on the upper bound of `a`, where the forward
// step goes backwards and the central one is one-sided. The first Jacobian's
// points differ from the start in one coordinate by relative_step * scale
// (to rounding of u = x / scale: 1e-12 relative).
TEST(FitSolver, JacobianPointsComeInOneBatchOfNForwardOr2NCentral) {
  const auto model = [](const Point& x) {
    std::vector<double> r;
    for (int i = 0; i < 15; ++i) {
      const double t = 0.1 * i;
      r.push_back(x[0] * std::exp(-x[1] * t) + x[2] * t - (1.2 * std::exp(-0.5 * t) + 0.3 * t));
    }
    return r;
  };
  const std::vector<FitParameter> ps{parameter("a", 1.5, 1.0, 0.0, 1.5),
                                     parameter("b", 1.0, 0.5, 0.0, 3.0),
                                     parameter("c", 0.0, 2.0, -1.0, 1.0)};
  for (auto diff : {FitOptions::Difference::kForward, FitOptions::Difference::kCentral}) {
    const bool central = diff == FitOptions::Difference::kCentral;
    const std::size_t jac = central ? 6 : 3;
    Recorder rec;
    rec.model = model;
    FitOptions o;
    o.difference = diff;
    std::vector<FitProgress> events;
    const FitSummary s =
        fit_parameters(ps, 15, rec.batch(), o, [&](const FitProgress& p) { events.push_back(p); });
    ASSERT_TRUE(s.usable) << s.full();
    ASSERT_GE(rec.batches.size(), 2u);
    EXPECT_EQ(rec.batches[0].size(), 1u);
    int jacobian_batches = 0;
    for (std::size_t b = 1; b < rec.batches.size(); ++b) {
      const std::size_t size = rec.batches[b].size();
      EXPECT_TRUE(size == 1 || size == jac) << "batch " << b << " of " << size << " at "
                                            << rec.batches[b][0][0] << " " << rec.batches[b][0][1];
      jacobian_batches += size == jac ? 1 : 0;
      for (const Point& p : rec.batches[b]) {
        for (std::size_t j = 0; j < 3; ++j) {
          EXPECT_GE(p[j], ps[j].lower);
          EXPECT_LE(p[j], ps[j].upper);
        }
      }
    }
    EXPECT_EQ(jacobian_batches, s.jacobian_evaluations);
    EXPECT_EQ(s.evaluations, rec.points());
    EXPECT_EQ(s.batches, rec.batches.size());

    // The first Jacobian, at the start (the batch after the start batch).
    ASSERT_EQ(rec.batches[1].size(), jac);
    for (std::size_t k = 0; k < jac; ++k) {
      const std::size_t j = central ? k / 2 : k;
      const Point& p = rec.batches[1][k];
      const double h = ps[j].relative_step * ps[j].scale;
      const double multiple = central && j == 0 ? (k % 2 == 0 ? 1.0 : 2.0) : 1.0;
      for (std::size_t i = 0; i < 3; ++i) {
        const double d = p[i] - ps[i].start;
        if (i != j) {
          EXPECT_EQ(d, 0.0);
        } else {
          EXPECT_NEAR(std::abs(d), multiple * h, 1e-12) << "point " << k;
        }
      }
      if (j == 0) {
        EXPECT_LT(p[0], ps[0].start);  // a is at its upper bound: steps go down
      }
    }

    ASSERT_FALSE(events.empty());
    EXPECT_EQ(events.front().stage, "starts");
    EXPECT_EQ(events.back().stage, "ceres");
    for (std::size_t e = 1; e < events.size(); ++e) {
      EXPECT_GE(events[e].evaluations, events[e - 1].evaluations);
    }
    EXPECT_LE(events.back().evaluations, s.evaluations);
  }
}

// Tests a non-smooth objective: y = a exp(-b t) (truth a 2, b 0.5 1/s, t in
// [0, 4] s) with every residual rounded to a stair q = 0.01, so the objective is
// piecewise constant. It is zero where all |y - y_true| < q/2: |da| <~ q/2
// (dy/da <= 1) and |db| <~ q/(2 * 1.47) (max |dy/db| = a t exp(-bt) at t = 2).
// With the Nelder–Mead stage and a finite-difference step of 0.05 (5 stairs of
// a), the fit ends within 3 stairs of the truth: |da| < 3 q, |db| < 3 q / 1.47.
// With a step 1e-6 (below the stair) and no Nelder–Mead, the differences see
// flat treads or a cliff, and the fit stays far away.
TEST(FitSolver, StaircaseObjectiveConvergesWithNelderMeadAndAWideStep) {
  const double q = 0.01;
  Recorder rec;
  rec.model = [&](const Point& x) {
    std::vector<double> r;
    for (int i = 0; i <= 40; ++i) {
      const double t = 0.1 * i;
      const double d = x[0] * std::exp(-x[1] * t) - 2.0 * std::exp(-0.5 * t);
      r.push_back(q * std::round(d / q));
    }
    return r;
  };
  std::vector<FitParameter> ps{parameter("a", 2.6, 1.0, 0.5, 5.0),
                               parameter("b", 0.35, 1.0, 0.05, 2.0)};
  for (FitParameter& p : ps) p.relative_step = 0.05;
  FitOptions o;
  o.derivative_free_iterations = 200;
  const FitSummary s = fit_parameters(ps, 41, rec.batch(), o);
  EXPECT_LT(std::abs(s.parameters[0].estimate - 2.0), 3.0 * q) << s.full();
  EXPECT_LT(std::abs(s.parameters[1].estimate - 0.5), 3.0 * q / 1.47) << s.full();
  EXPECT_GT(s.starts[0].derivative_free_iterations, 0);

  for (FitParameter& p : ps) p.relative_step = 1e-6;
  o.derivative_free_iterations = 0;
  const FitSummary bare = fit_parameters(ps, 41, rec.batch(), o);
  const double miss = std::max(std::abs(bare.parameters[0].estimate - 2.0) / (3.0 * q),
                               std::abs(bare.parameters[1].estimate - 0.5) / (3.0 * q / 1.47));
  EXPECT_GT(miss, 1.0) << bare.full();
}

std::string thrown(const std::function<void()>& f) {
  try {
    f();
  } catch (const std::exception& e) {
    return e.what();
  }
  return "no exception";
}

// Tests the refusals: options (validate() names the first bad field with the
// expected range), parameters (named), and a batch function that breaks its
// contract (wrong length, non-finite start, throwing inside Ceres).
TEST(FitSolver, RefusesBadOptionsParametersAndBatchResults) {
  FitOptions o;
  EXPECT_EQ(o.validate(), "");
  o.max_iterations = 0;
  EXPECT_EQ(o.validate(), "max_iterations: expected >= 1, got 0");
  o = {};
  o.refine = 3;
  EXPECT_EQ(o.validate(), "refine: expected within [1, starts = 1], got 3");
  o = {};
  o.loss_scale = 0.0;
  EXPECT_EQ(o.validate(), "loss_scale: expected a finite value > 0, got 0");
  o = {};
  o.function_tolerance = -1.0;
  EXPECT_EQ(o.validate(), "function_tolerance: expected a finite value >= 0, got -1");
  o = {};
  o.identifiability_threshold = 1.0;
  EXPECT_NE(o.validate().find("identifiability_threshold: expected within (0, 1)"),
            std::string::npos);
  o = {};
  o.derivative_free_iterations = -1;
  EXPECT_NE(o.validate().find("derivative_free_iterations"), std::string::npos);

  Recorder rec;
  rec.model = [](const Point& x) { return std::vector<double>{x[0] - 1.0, x[0] + 1.0}; };
  const auto fit = [&](std::vector<FitParameter> ps, FitOptions opt = {}) {
    fit_parameters(ps, 2, rec.batch(), opt);
  };
  FitOptions bad;
  bad.starts = 0;
  EXPECT_EQ(thrown([&] { fit({parameter("k", 0.0)}, bad); }),
            "fit options: starts: expected >= 1, got 0");
  EXPECT_EQ(thrown([&] { fit({parameter("k", 2.0, 1.0, 0.0, 1.0)}); }),
            "fit parameter 'k': start: expected a finite value within [0, 1], got 2");
  EXPECT_EQ(thrown([&] { fit({parameter("k", 0.5, 1.0, 1.0, 0.0)}); }),
            "fit parameter 'k': bounds: expected lower < upper, got [1, 0]");
  EXPECT_EQ(thrown([&] { fit({parameter("k", 0.0, -1.0)}); }),
            "fit parameter 'k': scale: expected a finite value > 0, got -1");
  FitParameter step = parameter("k", 0.0);
  step.relative_step = 0.0;
  EXPECT_EQ(thrown([&] { fit({step}); }),
            "fit parameter 'k': relative_step: expected a finite value > 0, got 0");
  EXPECT_EQ(thrown([&] {
              fit({parameter("k", 0.0), parameter("k", 1.0)});
            }),
            "fit parameter 'k': name: expected unique, got it twice");
  FitOptions multi;
  multi.starts = 4;
  EXPECT_NE(thrown([&] {
              fit({parameter("k", 0.0)}, multi);
            }).find("fit parameter 'k': bounds: expected finite bounds for a multi-start"),
            std::string::npos);
  EXPECT_THROW(fit({parameter("k", 0.0, -1.0)}), std::invalid_argument);

  // The batch function's failures.
  rec.model = [](const Point& x) { return std::vector<double>{x[0]}; };
  EXPECT_EQ(thrown([&] { fit({parameter("k", 0.0)}); }),
            "fit: batch point 0: expected 2 residuals, got 1");
  rec.model = [](const Point&) {
    return std::vector<double>{std::numeric_limits<double>::quiet_NaN(), 0.0};
  };
  EXPECT_NE(thrown([&] { fit({parameter("k", 0.0)}); }).find("expected finite values"),
            std::string::npos);
  // An exception inside Ceres (the third batch: a Jacobian or trial point)
  // comes out of fit_parameters as itself, not as a Ceres failure.
  int calls = 0;
  const BatchResiduals failing = [&](const std::vector<Point>& points) {
    if (++calls == 3) throw std::runtime_error("simulation 7 diverged");
    std::vector<std::vector<double>> out;
    for (const Point& p : points) out.push_back({std::exp(p[0]) - 2.0, p[0]});
    return out;
  };
  EXPECT_EQ(thrown([&] { fit_parameters({parameter("k", 3.0)}, 2, failing, {}); }),
            "simulation 7 diverged");
}

// Tests the coverage of the 2-sigma interval over 200 noise seeds of
// y = a + b t (20 samples, noise std 0.1) whose residuals are divided by a
// wrong std of 0.05. With the covariance scaled by s^2 the interval
// a^ +- 2 se(a^) is a Student t interval with 18 degrees of freedom, of
// coverage P(|T_18| <= 2) = 0.9392 (numerical integration of the t density);
// unscaled it would be the 1-sigma interval (0.68). Binomial tolerance: 3.5
// standard deviations of a proportion over 200, sqrt(0.939 * 0.061 / 200) =
// 0.017, so +-0.059. The mean of s^2 is (0.1 / 0.05)^2 = 4 with standard
// deviation 4 sqrt(2/18) / sqrt(200) = 0.094 over the seeds: 4 of those.
TEST(FitSolver, TwoSigmaIntervalCoversTheTruthAtTheStudentRate) {
  const int seeds = 200, m = 20;
  int covered_a = 0, covered_b = 0;
  double mean_s2 = 0.0;
  const std::vector<FitParameter> ps{parameter("a", 0.0), parameter("b", 0.0)};
  for (int seed = 0; seed < seeds; ++seed) {
    std::mt19937_64 rng(1000 + seed);
    std::normal_distribution<double> noise(0.0, 0.1);
    std::vector<double> y(m);
    for (int i = 0; i < m; ++i) y[i] = 1.0 + 2.0 * (i / double(m - 1)) + noise(rng);
    Recorder rec;
    rec.model = [&](const Point& x) {
      std::vector<double> r;
      for (int i = 0; i < m; ++i) r.push_back((x[0] + x[1] * (i / double(m - 1)) - y[i]) / 0.05);
      return r;
    };
    const FitSummary s = fit_parameters(ps, m, rec.batch(), tight());
    ASSERT_TRUE(s.covariance_ok);
    covered_a += std::abs(s.parameters[0].estimate - 1.0) <= 2.0 * s.parameters[0].standard_error;
    covered_b += std::abs(s.parameters[1].estimate - 2.0) <= 2.0 * s.parameters[1].standard_error;
    mean_s2 += s.residual_variance / seeds;
  }
  EXPECT_NEAR(covered_a / double(seeds), 0.9392, 0.059);
  EXPECT_NEAR(covered_b / double(seeds), 0.9392, 0.059);
  EXPECT_NEAR(mean_s2, 4.0, 4.0 * 0.094);
}

}  // namespace
}  // namespace railval::validation
