// Tests of the seeded synthetic test generator (datasets/generator) and, on
// its output, the end-to-end fit + conversion accuracy (issue 2, item 8).

#include "railval/datasets/synthetic_test.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

#include "railval/acquisition/channel_names.hpp"
#include "railval/acquisition/record.hpp"
#include "railval/acquisition/record_io.hpp"
#include "railval/calibration/calibration.hpp"
#include "railval/calibration/convert.hpp"
#include "railval/calibration/fit.hpp"
#include "railval/calibration/load_steps.hpp"

namespace railval::datasets {
namespace {

namespace fs = std::filesystem;
namespace acq = railval::acquisition;
namespace cal = railval::calibration;

fs::path scratch(const std::string& name) {
  const char* env = std::getenv("RAILVAL_TEST_TMP");
  const fs::path base = env ? fs::path(env) : fs::temp_directory_path() / "railval_test";
  const fs::path dir = base / ("datasets_" + name);
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

std::string slurp(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

// Writes the five files of a synthetic test into dir (as the program does).
void generate(const fs::path& dir, const SyntheticOptions& options, const std::string& ext = ".csv") {
  const SyntheticTruth truth = make_truth(options);
  write_calibration_steps(dir / "calibration_steps.csv", truth, options);
  write_field_record(dir / ("field_record" + ext), truth, options, dir / ("truth_forces" + ext));
  write_truth_toml(dir / "truth.toml", truth, options);
  write_sections_csv(dir / "sections.csv", truth);
}

SyntheticOptions small_options() {
  SyntheticOptions o;
  o.duration_s = 8;
  o.rate_hz = 200;
  o.block_rows = 256;
  return o;
}

const char* kFiles[] = {"calibration_steps.csv", "field_record.csv", "truth_forces.csv",
                        "truth.toml", "sections.csv"};

TEST(SyntheticTest, SameSeedGivesIdenticalFilesWhateverTheBlockSize) {
  const fs::path a = scratch("seed_a"), b = scratch("seed_b");
  SyntheticOptions o = small_options();
  generate(a, o);
  o.block_rows = 97;  // block boundaries must not change any number
  generate(b, o);
  for (const char* f : kFiles) {
    const std::string text = slurp(a / f);
    EXPECT_FALSE(text.empty()) << f;
    EXPECT_EQ(text, slurp(b / f)) << f;
  }
}

TEST(SyntheticTest, AnotherSeedGivesDifferentData) {
  const fs::path a = scratch("seed_c"), b = scratch("seed_d");
  SyntheticOptions o = small_options();
  generate(a, o);
  o.seed += 1;
  generate(b, o);
  for (const char* f : {"calibration_steps.csv", "field_record.csv", "truth_forces.csv", "truth.toml"}) {
    EXPECT_NE(slurp(a / f), slurp(b / f)) << f;
  }
  // The line does not depend on the seed.
  EXPECT_EQ(slurp(a / "sections.csv"), slurp(b / "sections.csv"));
}

// DAQ resolution rounds strain to 0.01 ue, so no sample moves by more than
// half a step (plus one ulp of the rounding); the file gets shorter.
TEST(SyntheticTest, DaqResolutionRoundsToTheStatedStepOnly) {
  const fs::path a = scratch("daq_full"), b = scratch("daq_rounded");
  SyntheticOptions o = small_options();
  generate(a, o);
  o.daq_resolution = true;
  generate(b, o);
  const acq::Record full = acq::read_record(a / "field_record.csv");
  const acq::Record rounded = acq::read_record(b / "field_record.csv");
  ASSERT_EQ(full.rows(), rounded.rows());
  for (const auto& ch : full.header.channels) {
    if (!acq::is_strain_channel(ch.name)) continue;
    const auto& x = full.column(ch.name);
    const auto& y = rounded.column(ch.name);
    for (std::size_t i = 0; i < x.size(); ++i) {
      ASSERT_LE(std::abs(x[i] - y[i]), 0.005 + 1e-12) << ch.name << " row " << i;
    }
  }
  EXPECT_EQ(full.column("time_s"), rounded.column("time_s"));
  EXPECT_LT(fs::file_size(b / "field_record.csv"), 0.7 * fs::file_size(a / "field_record.csv"));
}

// datasets/sample/ is what its README's command makes (so the bundled copy
// never drifts from the generator): --duration-s 90 --rate-hz 250
// --daq-resolution, everything else at its default.
TEST(SyntheticTest, BundledSampleIsTheDocumentedCommandsOutput) {
#ifdef RAILVAL_SOURCE_DIR
  const fs::path sample = fs::path(RAILVAL_SOURCE_DIR) / "datasets" / "sample";
  const fs::path fresh = scratch("sample");
  SyntheticOptions o;
  o.duration_s = 90;
  o.rate_hz = 250;
  o.daq_resolution = true;
  generate(fresh, o);
  for (const char* f : kFiles) {
    ASSERT_TRUE(fs::exists(sample / f)) << f;
    EXPECT_TRUE(slurp(sample / f) == slurp(fresh / f))
        << f << " differs from the generator's output; regenerate datasets/sample "
        << "with the command in its README.md";
  }
#else
  GTEST_SKIP() << "RAILVAL_SOURCE_DIR not defined";
#endif
}

TEST(SyntheticTest, InvalidOptionsAreExplained) {
  SyntheticOptions o;
  o.rate_hz = 10;
  o.strain_unit = "V";
  const std::string why = o.validate();
  EXPECT_NE(why.find("rate_hz"), std::string::npos) << why;
  EXPECT_NE(why.find("strain_unit"), std::string::npos) << why;
  EXPECT_THROW(make_truth(o), std::invalid_argument);
  EXPECT_EQ(SyntheticOptions{}.validate(), "");
}

TEST(SyntheticTest, TruthMatchesTheDocumentedVehicleAndCrossTalk) {
  const SyntheticTruth t = make_truth(SyntheticOptions{});
  ASSERT_EQ(t.wheels.size(), 8u);
  EXPECT_DOUBLE_EQ(t.static_wheel_load_kN * 2, t.static_axle_load_kN);
  // Prud'homme limit 0.85 (10 + Pst/3) for Pst = 63.2 kN, as stated to 0.1 kN.
  EXPECT_NEAR(0.85 * (10 + t.static_axle_load_kN / 3), t.prudhomme_limit_kN, 0.05);
  for (const auto& w : t.wheels) {
    // Strongly asymmetric cross-talk: Eqp at least 3x Epq (published 4.8x).
    EXPECT_GT(w.eqp, 3 * w.epq) << acq::wheel_id(w.wheelset, w.side);
    EXPECT_EQ(w.high_rail, w.side == 'L');
  }
  // Straight - transition - curve - transition - straight, contiguous.
  ASSERT_EQ(t.sections.size(), 5u);
  EXPECT_EQ(t.sections[2].kind, "curve");
  EXPECT_DOUBLE_EQ(t.sections[2].radius_m, 600);
  EXPECT_DOUBLE_EQ(t.sections[1].end_m - t.sections[1].start_m, 110);
  for (std::size_t i = 1; i < t.sections.size(); ++i) {
    EXPECT_DOUBLE_EQ(t.sections[i].start_m, t.sections[i - 1].end_m);
  }
  // 80 km/h on R600 with 80 mm cant: v^2/R - g h/s0 = 0.823 - 0.523 m/s^2.
  EXPECT_NEAR(t.unbalanced_acc_mps2, 0.300, 0.002);
}

// Mean of channel y over the rows where keep(row) holds.
template <class Keep>
double mean_where(const acq::Record& r, const std::string& name, Keep keep) {
  const auto& y = r.column(name);
  double sum = 0;
  std::size_t n = 0;
  for (std::size_t i = 0; i < y.size(); ++i) {
    if (keep(i)) {
      sum += y[i];
      ++n;
    }
  }
  EXPECT_GT(n, 100u) << name;
  return n ? sum / static_cast<double>(n) : NAN;
}

class GeneratedForces : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    options_ = new SyntheticOptions;
    options_->duration_s = 40;
    options_->rate_hz = 500;
    truth_ = new SyntheticTruth(make_truth(*options_));
    // ctest runs each test of this suite in its own process, maybe in
    // parallel: one folder per process, removed again.
    dir_ = new fs::path(scratch("forces_" + std::to_string(::getpid())));
    write_field_record(*dir_ / "field_record.h5", *truth_, *options_, *dir_ / "truth_forces.h5");
    forces_ = new acq::Record(acq::read_record(*dir_ / "truth_forces.h5"));
  }
  static void TearDownTestSuite() {
    fs::remove_all(*dir_);
    delete dir_;
    delete forces_;
    delete truth_;
    delete options_;
  }
  // Rows where every wheelset (±5.52 m about distance_m) is inside [a, b).
  static auto inside(double a, double b) {
    return [a, b](std::size_t i) {
      const double s = forces_->column("distance_m")[i];
      return forces_->column("speed_kmh")[i] > 0 && s - 6 >= a && s + 6 < b;
    };
  }
  static SyntheticOptions* options_;
  static SyntheticTruth* truth_;
  static acq::Record* forces_;
  static fs::path* dir_;
};
fs::path* GeneratedForces::dir_ = nullptr;
SyntheticOptions* GeneratedForces::options_ = nullptr;
SyntheticTruth* GeneratedForces::truth_ = nullptr;
acq::Record* GeneratedForces::forces_ = nullptr;

// The dynamic force noise is band-limited to 3-30 Hz (RMS 2.5 kN for P, 1.2
// kN for Q): its mean over T seconds has a standard deviation of about
// RMS / sqrt(2 B T) with B = 27 Hz. The first straight is 0.15 x 822 m =
// 123 m, less the 12 m wheelbase margin: 111 m / 22.2 m/s = 5 s, so
// 2.5 / sqrt(270) = 0.15 kN for P (0.07 kN for Q); the once-per-revolution
// sine (1 kN, 8.4 Hz) adds < 1/(pi 8.4 5) = 0.01 kN, the 1.6 Hz lateral sine
// (0.8 kN) < 0.8/(pi 1.6 5) = 0.03 kN. 0.8 kN on P (0.6 kN on Q) is > 5 sigma
// and still 2.5 % of the 31.6 kN static wheel load.
TEST_F(GeneratedForces, StaticWheelLoadIsTheMeanOnTheStraight) {
  const auto& first = truth_->sections.front();
  for (const auto& w : truth_->wheels) {
    const std::string p = acq::wheel_channel_name(w.wheelset, w.side, "P_kN");
    const std::string q = acq::wheel_channel_name(w.wheelset, w.side, "Q_kN");
    EXPECT_NEAR(mean_where(*forces_, p, inside(first.start_m, first.end_m)),
                truth_->static_wheel_load_kN, 0.8) << p;
    EXPECT_NEAR(mean_where(*forces_, q, inside(first.start_m, first.end_m)), 0.0, 0.6) << q;
  }
}

TEST_F(GeneratedForces, WheelsetsAreLiftedDuringTheZeroStretch) {
  const auto& t = forces_->column("time_s");
  for (std::size_t i = 0; i < t.size() && t[i] < options_->zero_stretch_s; ++i) {
    ASSERT_EQ(forces_->column("speed_kmh")[i], 0.0);
    ASSERT_EQ(forces_->column("W1.L.P_kN")[i], 0.0);
    ASSERT_EQ(forces_->column("W4.R.Q_kN")[i], 0.0);
  }
  EXPECT_EQ(t.front(), 0.0);
  EXPECT_DOUBLE_EQ(t[1], 1.0 / options_->rate_hz);
}

// In the full curve (356 m less the 12 m margin, 15 s) the means carry the
// same noise argument as above with T = 15 s: sigma ~ 1.2 / sqrt(2 27 15) =
// 0.04 kN for Q, 0.09 kN for P; 0.5 kN bounds them (> 5 sigma) with room for
// the 1.6 Hz lateral sine (0.8 kN, residual mean < 0.8/(pi 1.6 15) = 0.01 kN).
TEST_F(GeneratedForces, HighRailWheelsCarryTheGuidingForceInTheCurve) {
  const auto& curve = truth_->sections[2];
  const auto keep = inside(curve.start_m, curve.end_m);
  const double lateral_axle = truth_->static_axle_load_kN * truth_->unbalanced_acc_mps2 / 9.80665;
  for (int n = 1; n <= 4; ++n) {
    const bool leading = n % 2 == 1;
    const double q_high = mean_where(*forces_, acq::wheel_channel_name(n, 'L', "Q_kN"), keep);
    const double q_low = mean_where(*forces_, acq::wheel_channel_name(n, 'R', "Q_kN"), keep);
    const double p_high = mean_where(*forces_, acq::wheel_channel_name(n, 'L', "P_kN"), keep);
    const double p_low = mean_where(*forces_, acq::wheel_channel_name(n, 'R', "P_kN"), keep);
    if (leading) {
      // Flange contact: high-rail Q positive (toward the track centre).
      EXPECT_GT(q_high, 5.0) << "W" << n;
      EXPECT_NEAR(q_high, truth_->lead_high_q_kN, 0.5) << "W" << n;
      EXPECT_NEAR(q_low, truth_->lead_low_q_kN, 0.5) << "W" << n;
    } else {
      EXPECT_NEAR(q_high, truth_->trail_high_q_kN, 0.5) << "W" << n;
      EXPECT_NEAR(q_low, truth_->trail_low_q_kN, 0.5) << "W" << n;
    }
    // Load transfer to the high rail from the cant deficiency.
    EXPECT_NEAR(p_high - p_low, 2 * truth_->load_transfer_kN, 0.5) << "W" << n;
    EXPECT_GT(p_high, p_low) << "W" << n;
  }
  // Each bogie's H = QL - QR (net lateral force on the track, toward the
  // high rail) balances its share of the unbalanced centrifugal force.
  for (int lead : {1, 3}) {
    double h = 0;
    for (int n : {lead, lead + 1}) {
      h += mean_where(*forces_, acq::wheel_channel_name(n, 'L', "Q_kN"), keep) -
           mean_where(*forces_, acq::wheel_channel_name(n, 'R', "Q_kN"), keep);
    }
    EXPECT_NEAR(h, 2 * lateral_axle, 0.5) << "bogie of W" << lead;
  }
}

// Vertical carbody acceleration is documented without gravity: its mean is
// the mean of a 0.5-10 Hz noise plus a 2.5 Hz sine, ~0; by the argument
// above sigma ~ 0.35 / sqrt(2 9.5 37) = 0.013 m/s^2 over the 37 s run, so
// 0.08 m/s^2 is > 5 sigma and far from the 9.81 m/s^2 of a record with g.
// In the curve, acc_y is -a (curve centre on the R side) with
// sigma ~ 0.25 / sqrt(2 9.5 15) = 0.015 m/s^2: 0.08 again > 5 sigma.
TEST_F(GeneratedForces, CarbodyAccelerationsHaveNoGravityAndTheCurveBias) {
  const auto running = [](std::size_t i) { return forces_->column("speed_kmh")[i] > 0; };
  for (const char* loc : {"CB1", "CB2"}) {
    EXPECT_NEAR(mean_where(*forces_, std::string(loc) + ".acc_z", running), 0.0, 0.08) << loc;
  }
  const auto& curve = truth_->sections[2];
  EXPECT_NEAR(mean_where(*forces_, "CB1.acc_y", inside(curve.start_m, curve.end_m)),
              -truth_->unbalanced_acc_mps2, 0.08);
}

// --- Fit and conversion on generated data (issue 2, item 8) -------------------

struct Wheel {
  const WheelTruth* truth;
  const cal::WheelCalibration* fitted;
};

std::vector<Wheel> match(const SyntheticTruth& t, const cal::Calibration& c) {
  std::vector<Wheel> out;
  for (const auto& w : t.wheels) {
    for (const auto& m : c.matrices) {
      if (m.wheelset == w.wheelset && m.side == w.side) out.push_back({&w, &m});
    }
  }
  EXPECT_EQ(out.size(), t.wheels.size());
  return out;
}

cal::Calibration fit(const fs::path& steps) {
  cal::Calibration c;
  const cal::FitSummary s =
      cal::fit_calibration(cal::read_load_steps(steps), cal::FitOptions{}, c, steps.string());
  EXPECT_TRUE(s.ok) << s.message;
  return c;
}

// The fitted coefficients are within 5 standard errors of the truth, the
// standard errors taken from the least-squares covariance sigma^2 (X^T X)^-1
// of this very load programme (X = [P Q 1], sigma = calibration_noise).
// 5 sigma: 48 coefficients, P(any |z| > 5) ~ 3e-5, so a seed change would
// not make the test flaky.
TEST(SyntheticFit, FittedMatricesAreWithinTheNoiseOfTheTrueOnes) {
  const fs::path dir = scratch("fit");
  const SyntheticOptions o;
  const SyntheticTruth t = make_truth(o);
  write_calibration_steps(dir / "calibration_steps.csv", t, o);
  const auto steps = cal::read_load_steps(dir / "calibration_steps.csv");
  const cal::Calibration c = fit(dir / "calibration_steps.csv");
  for (const auto& [w, m] : match(t, c)) {
    Eigen::MatrixXd x(0, 3);
    for (const auto& s : steps) {
      if (s.wheelset != w->wheelset || s.side != w->side) continue;
      x.conservativeResize(x.rows() + 1, 3);
      x.row(x.rows() - 1) << s.P_kN, s.Q_kN, 1.0;
    }
    const Eigen::Matrix3d cov = o.calibration_noise * o.calibration_noise *
                                (x.transpose() * x).inverse();
    const double se_k[2] = {std::sqrt(cov(0, 0)), std::sqrt(cov(1, 1))};
    const double se_0 = std::sqrt(cov(2, 2));
    const std::string id = m->id();
    EXPECT_NEAR(m->Kp, w->kp, 5 * se_k[0]) << id;
    EXPECT_NEAR(m->Epq, w->epq, 5 * se_k[1]) << id;
    EXPECT_NEAR(m->Eqp, w->eqp, 5 * se_k[0]) << id;
    EXPECT_NEAR(m->Kq, w->kq, 5 * se_k[1]) << id;
    EXPECT_NEAR(m->eps_P0, w->eps_p0, 5 * se_0) << id;
    EXPECT_NEAR(m->eps_Q0, w->eps_q0, 5 * se_0) << id;
    // And the standard errors are small against the coefficients (< 0.2 %
    // of Kp), so "within the noise" is a real check.
    EXPECT_LT(se_k[0], 2e-3 * w->kp) << id;
  }
}

// Converted force channels compared sample by sample with the truth.
struct ForceErrors {
  double max_p_pct_fs = 0, max_q_pct_fs = 0;  // worst sample, % of the full scale
  std::vector<double> rms_p, rms_q, mean_p, mean_q;  // per wheel [kN]
};

ForceErrors compare(const acq::Record& forces, const acq::Record& truth, const cal::Calibration& c,
                    const SyntheticTruth& t) {
  ForceErrors e;
  EXPECT_EQ(forces.rows(), truth.rows());
  for (const auto& [w, m] : match(t, c)) {
    const double fs_p = m->fit.P_full_scale_kN, fs_q = m->fit.Q_full_scale_kN;
    EXPECT_NEAR(fs_p, t.full_scale_p_kN, 0.01);  // loads rounded to 0.01 kN
    EXPECT_NEAR(fs_q, t.full_scale_q_kN, 0.01);
    for (const char* qty : {"P_kN", "Q_kN"}) {
      const std::string name = acq::wheel_channel_name(w->wheelset, w->side, qty);
      const auto& y = forces.column(name);
      const auto& ref = truth.column(name);
      double sum = 0, sum2 = 0, worst = 0;
      for (std::size_t i = 0; i < y.size(); ++i) {
        const double d = y[i] - ref[i];
        sum += d;
        sum2 += d * d;
        worst = std::max(worst, std::abs(d));
      }
      const double n = static_cast<double>(y.size());
      const bool is_p = qty[0] == 'P';
      (is_p ? e.mean_p : e.mean_q).push_back(sum / n);
      (is_p ? e.rms_p : e.rms_q).push_back(std::sqrt(sum2 / n));
      double& max_pct = is_p ? e.max_p_pct_fs : e.max_q_pct_fs;
      max_pct = std::max(max_pct, 100 * worst / (is_p ? fs_p : fs_q));
    }
  }
  return e;
}

// Standard deviation of the converted P and Q from white bridge noise sigma
// on both bridges: F = S^-1 eps, so cov(F) = sigma^2 S^-1 S^-T.
Eigen::Vector2d propagated_sigma(const WheelTruth& w, double sigma) {
  Eigen::Matrix2d s;
  s << w.kp, w.epq, w.eqp, w.kq;
  const Eigen::Matrix2d inv = s.inverse();
  const Eigen::Matrix2d cov = sigma * sigma * inv * inv.transpose();
  return {std::sqrt(cov(0, 0)), std::sqrt(cov(1, 1))};
}

// The criterion: every converted sample within 0.5 % of the
// calibration's full scale (P 47.4 kN -> 0.24 kN, Q 28.4 kN -> 0.14 kN).
// Bridge noise here is 0.02 ue RMS: through S^-1 that is sigma_P ~ 0.027 kN
// (0.06 % FS) and sigma_Q ~ 0.008 kN (0.03 % FS); the worst of 5000 samples
// x 8 wheels is ~4.6 sigma = 0.26 % / 0.13 % FS. The fit (calibration noise
// 0.1 ue over 74 steps) shifts the offsets by se ~ 0.02 ue, i.e. 0.03 kN =
// 0.06 % FS on P, and the sensitivities by ~0.1 %, i.e. < 0.05 % FS: at 3
// sigma 0.2 % FS. So 0.5 % holds for an inversion of the fitted model, while the
// seed's transposed formula errs by (Eqp - Epq) Q / Kp ~ 0.2 * 28 / 0.73 =
// 5 kN = 10 % FS on P and fails it by 20x.
TEST(SyntheticConvert, ConvertedForcesMatchTheTruthWithinHalfAPercentOfFullScale) {
  const fs::path dir = scratch("convert");
  SyntheticOptions o;
  o.duration_s = 10;
  o.rate_hz = 500;
  o.strain_noise = 0.02;
  generate(dir, o);
  const SyntheticTruth t = make_truth(o);
  const cal::Calibration c = fit(dir / "calibration_steps.csv");
  const auto summary =
      cal::convert_record(dir / "field_record.csv", c, cal::ConvertOptions{}, dir / "forces.csv");
  EXPECT_EQ(summary.rows, 5000u);
  const acq::Record forces = acq::read_record(dir / "forces.csv");
  const acq::Record truth = acq::read_record(dir / "truth_forces.csv");
  const ForceErrors e = compare(forces, truth, c, t);
  EXPECT_LT(e.max_p_pct_fs, 0.5);
  EXPECT_LT(e.max_q_pct_fs, 0.5);
  // Pass-through channels are copied unchanged.
  const acq::Record record = acq::read_record(dir / "field_record.csv");
  EXPECT_EQ(forces.column("brake_pipe_kPa"), record.column("brake_pipe_kPa"));
  EXPECT_EQ(forces.column("CB2.acc_z"), record.column("CB2.acc_z"));
}

// With the default 0.5 ue record noise single samples scatter by ~1.4 % FS on
// P, so the per-sample criterion is not the right test there; instead the
// error must be exactly the propagated noise: its RMS per wheel within 10 %
// of sigma_F (5000 samples: the RMS estimate scatters by 1/sqrt(2 * 5000) =
// 1 %, the fit adds < 1 %), and its mean (bias) below 0.3 % FS (the mean of
// 5000 samples scatters by sigma_F / 70 = 0.02 % FS; the fitted offsets by
// ~0.06 % FS, see above, so 0.3 % is 5 sigma).
TEST(SyntheticConvert, ConversionErrorIsThePropagatedBridgeNoise) {
  const fs::path dir = scratch("convert_noise");
  SyntheticOptions o;
  o.duration_s = 10;
  o.rate_hz = 500;
  generate(dir, o, ".h5");
  const SyntheticTruth t = make_truth(o);
  const cal::Calibration c = fit(dir / "calibration_steps.csv");
  cal::convert_record(dir / "field_record.h5", c, cal::ConvertOptions{}, dir / "forces.h5");
  const ForceErrors e =
      compare(acq::read_record(dir / "forces.h5"), acq::read_record(dir / "truth_forces.h5"), c, t);
  ASSERT_EQ(e.rms_p.size(), t.wheels.size());
  for (std::size_t w = 0; w < t.wheels.size(); ++w) {
    const Eigen::Vector2d sigma = propagated_sigma(t.wheels[w], o.strain_noise);
    EXPECT_NEAR(e.rms_p[w] / sigma[0], 1.0, 0.1) << w;
    EXPECT_NEAR(e.rms_q[w] / sigma[1], 1.0, 0.1) << w;
    EXPECT_LT(std::abs(e.mean_p[w]), 3e-3 * t.full_scale_p_kN) << w;
    EXPECT_LT(std::abs(e.mean_q[w]), 3e-3 * t.full_scale_q_kN) << w;
  }
}

// The same in mV/V (1 mV/V = 500 ue): the unit travels from the generator
// through the steps, the fit and the record to the conversion; the noise is
// scaled alike (0.02 ue, 0.1 ue), so the budget of the test above applies.
TEST(SyntheticConvert, MillivoltPerVoltRecordsConvertAlike) {
  const fs::path dir = scratch("convert_mvv");
  SyntheticOptions o;
  o.duration_s = 10;
  o.rate_hz = 500;
  o.strain_unit = "mV/V";
  o.strain_noise = 0.02 / 500;
  o.calibration_noise = 0.1 / 500;
  generate(dir, o);
  const SyntheticTruth t = make_truth(o);
  EXPECT_NEAR(t.wheels[0].kp, 0.7338 / 500, 0.08 * 0.7338 / 500);
  cal::Calibration c;
  cal::FitOptions fit_options;
  fit_options.strain_unit = "mV/V";
  const auto steps = dir / "calibration_steps.csv";
  const auto s = cal::fit_calibration(cal::read_load_steps(steps), fit_options, c, steps.string());
  ASSERT_TRUE(s.ok) << s.message;
  cal::convert_record(dir / "field_record.csv", c, cal::ConvertOptions{}, dir / "forces.csv");
  const ForceErrors e = compare(acq::read_record(dir / "forces.csv"),
                                acq::read_record(dir / "truth_forces.csv"), c, t);
  EXPECT_LT(e.max_p_pct_fs, 0.5);
  EXPECT_LT(e.max_q_pct_fs, 0.5);
}

// Offsets that drifted by 5 ue RMS since the calibration bias P by ~7 kN
// (15 % FS) unless the record is re-zeroed on its lifted stretch; re-zeroed
// from [0, 1.9] s (950 samples, offset error 0.02/sqrt(950) ue), the 0.5 % FS
// criterion holds again (same budget as above).
TEST(SyntheticConvert, ReZeroingOnTheZeroStretchRemovesOffsetDrift) {
  const fs::path dir = scratch("convert_zero");
  SyntheticOptions o;
  o.duration_s = 10;
  o.rate_hz = 500;
  o.strain_noise = 0.02;
  o.offset_drift = 5.0;
  generate(dir, o);
  const SyntheticTruth t = make_truth(o);
  const cal::Calibration c = fit(dir / "calibration_steps.csv");
  const acq::Record truth = acq::read_record(dir / "truth_forces.csv");

  cal::convert_record(dir / "field_record.csv", c, cal::ConvertOptions{}, dir / "drifted.csv");
  const ForceErrors drifted = compare(acq::read_record(dir / "drifted.csv"), truth, c, t);
  EXPECT_GT(drifted.max_p_pct_fs, 2.0);

  cal::ConvertOptions zero;
  zero.zero_from_s = std::pair{0.0, 1.9};
  const auto summary = cal::convert_record(dir / "field_record.csv", c, zero, dir / "zeroed.csv");
  EXPECT_TRUE(summary.zeroed_from_record);
  const ForceErrors zeroed = compare(acq::read_record(dir / "zeroed.csv"), truth, c, t);
  EXPECT_LT(zeroed.max_p_pct_fs, 0.5);
  EXPECT_LT(zeroed.max_q_pct_fs, 0.5);
}

}  // namespace
}  // namespace railval::datasets
