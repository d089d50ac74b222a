// Tests of the strain field test of a force record (strain_from_forces.hpp):
// forces -> strain with a known calibration -> fit -> conversion -> forces,
// in memory, against the truth.

#include "railval/datasets/strain_from_forces.hpp"

#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <limits>
#include <numbers>
#include <string>
#include <vector>

#include "railval/acquisition/channel_names.hpp"
#include "railval/acquisition/input_error.hpp"
#include "railval/acquisition/record_io.hpp"
#include "railval/calibration/fit.hpp"
#include "railval/calibration/load_steps.hpp"
#include "railval/calibration/strain_converter.hpp"
#include "railval/datasets/synthetic_test.hpp"

namespace railval::datasets {
namespace {

namespace fs = std::filesystem;
namespace acq = railval::acquisition;
namespace cal = railval::calibration;

fs::path scratch(const std::string& name) {
  const char* env = std::getenv("RAILVAL_TEST_TMP");
  const fs::path base = env ? fs::path(env) : fs::temp_directory_path() / "railval_test";
  const fs::path dir = base / ("strain_from_forces_" + name);
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

// A force record of one vehicle as the simulator writes it (docs/formats.md,
// "Simulated record"): time_s, distance_m, speed_kmh, per wheel P_kN and
// Q_kN, carbody accelerations and a wheelset displacement, at rate_hz.
// P = P0 (1 + 0.3 sin), Q = 0.25 P0 sin + a quasi-static part, per wheel
// with its own frequency and phase, so the wheels are distinguishable.
acq::Record force_record(int wheelsets, double static_wheel_load_kN, double seconds,
                         double rate_hz) {
  acq::Record r;
  r.header.attributes["source"] = "railval simulate";
  const auto rows = static_cast<std::size_t>(seconds * rate_hz);
  std::vector<double> t(rows), s(rows), v(rows, 120.0), ay(rows), az(rows), y(rows);
  for (std::size_t i = 0; i < rows; ++i) {
    t[i] = static_cast<double>(i) / rate_hz;
    s[i] = 120.0 / 3.6 * t[i];
    ay[i] = 0.3 * std::sin(2.0 * std::numbers::pi * 1.1 * t[i]);
    az[i] = 0.2 * std::cos(2.0 * std::numbers::pi * 2.3 * t[i]);
    y[i] = 3.0 * std::sin(2.0 * std::numbers::pi * 0.9 * t[i]);
  }
  r.header.channels.push_back({"time_s", "s"});
  r.columns.push_back(t);
  r.add_channel({"distance_m", "m"}, s);
  r.add_channel({"speed_kmh", "km/h"}, v);
  for (int n = 1; n <= wheelsets; ++n) {
    for (const char side : {'L', 'R'}) {
      const double k = 2 * n + (side == 'R');
      std::vector<double> P(rows), Q(rows);
      for (std::size_t i = 0; i < rows; ++i) {
        const double w = 2.0 * std::numbers::pi * t[i];
        P[i] = static_wheel_load_kN * (1.0 + 0.3 * std::sin((1.0 + 0.13 * k) * w + k));
        Q[i] = static_wheel_load_kN *
               (0.25 * std::sin((0.6 + 0.07 * k) * w - k) + (side == 'L' ? 0.08 : -0.03));
      }
      r.add_channel({acq::wheel_channel_name(n, side, "P_kN"), "kN"}, P);
      r.add_channel({acq::wheel_channel_name(n, side, "Q_kN"), "kN"}, Q);
    }
  }
  r.add_channel({"CB1.acc_y", "m/s^2"}, ay);
  r.add_channel({"CB1.acc_z", "m/s^2"}, az);
  r.add_channel({"W1.y_mm", "mm"}, y);
  return r;
}

// A six-axle locomotive's wheels (HXD3 class: 23 t axle load, wheel ~112.8 kN)
// instrumented on every wheelset: a vehicle other than the sample's wagon.
WheelsetTruthOptions locomotive() {
  WheelsetTruthOptions o;
  o.seed = 77;
  o.wheelsets = 6;
  o.static_wheel_load_kN = 112.8;
  return o;
}

cal::Calibration fit(const std::vector<cal::LoadStep>& steps) {
  cal::Calibration c;
  const cal::FitSummary summary = cal::fit_calibration(steps, cal::FitOptions{}, c, "in memory");
  EXPECT_TRUE(summary.ok) << summary.message;
  return c;
}

// Tests that the truth of n wheelsets reuses make_truth: for four wheelsets
// the wheels are make_truth's, bit for bit; wheelsets 5..6 come from another
// seed, stay within make_truth's spread around the published matrix (Kp
// 0.7338 ue/kN +-8 %, Eqp 0.1743 +-15 %), and differ from W1..W2.
TEST(StrainFromForces, WheelsetTruthReusesMakeTruth) {
  SyntheticOptions so;
  so.seed = 77;
  const SyntheticTruth reference = make_truth(so);
  const SyntheticTruth t = make_wheelset_truth(locomotive());
  ASSERT_EQ(t.wheels.size(), 12u);
  for (std::size_t w = 0; w < 8; ++w) {
    EXPECT_EQ(t.wheels[w].kp, reference.wheels[w].kp) << w;
    EXPECT_EQ(t.wheels[w].eqp, reference.wheels[w].eqp) << w;
    EXPECT_EQ(t.wheels[w].eps_q0, reference.wheels[w].eps_q0) << w;
  }
  for (std::size_t w = 8; w < 12; ++w) {
    EXPECT_EQ(t.wheels[w].wheelset, static_cast<int>(w / 2 + 1));
    EXPECT_EQ(t.wheels[w].side, w % 2 == 0 ? 'L' : 'R');
    EXPECT_NEAR(t.wheels[w].kp, 0.7338, 0.08 * 0.7338) << w;
    EXPECT_NEAR(t.wheels[w].eqp, 0.1743, 0.15 * 0.1743) << w;
    EXPECT_NE(t.wheels[w].kp, t.wheels[w - 8].kp) << w;
  }
  EXPECT_DOUBLE_EQ(t.full_scale_p_kN, 1.5 * 112.8);
  EXPECT_DOUBLE_EQ(t.full_scale_q_kN, 0.6 * 1.5 * 112.8);
  WheelsetTruthOptions bad;
  bad.wheelsets = 0;
  bad.static_wheel_load_kN = -1;
  EXPECT_NE(bad.validate().find("wheelsets: expected in [1, 64], got 0"), std::string::npos);
  EXPECT_NE(bad.validate().find("static_wheel_load_kN"), std::string::npos);
  EXPECT_THROW(make_wheelset_truth(bad), std::invalid_argument);
}

// Tests that the in-memory calibration steps are write_calibration_steps'
// rows, bit for bit (the file prints shortest round-trip numbers), with the
// reading noise, with DAQ rounding, and in mV/V.
TEST(StrainFromForces, CalibrationStepsAreTheRowsOfWriteCalibrationSteps) {
  const fs::path dir = scratch("steps");
  for (const int variant : {0, 1, 2}) {
    SCOPED_TRACE(variant);
    SyntheticOptions o;
    o.daq_resolution = variant == 1;
    if (variant == 2) o.strain_unit = "mV/V";
    const SyntheticTruth t = make_truth(o);
    write_calibration_steps(dir / "steps.csv", t, o);
    const auto file = cal::read_load_steps(dir / "steps.csv");
    const auto memory = calibration_steps(t, o);
    ASSERT_EQ(memory.size(), file.size());
    ASSERT_EQ(memory.size(), 8u * 74u);  // 8 wheels x 74 steps (datasets/sample/README.md)
    for (std::size_t i = 0; i < file.size(); ++i) {
      EXPECT_EQ(memory[i].wheelset, file[i].wheelset) << i;
      EXPECT_EQ(memory[i].side, file[i].side) << i;
      EXPECT_EQ(memory[i].P_kN, file[i].P_kN) << i;
      EXPECT_EQ(memory[i].Q_kN, file[i].Q_kN) << i;
      EXPECT_EQ(memory[i].eps_P, file[i].eps_P) << i;
      EXPECT_EQ(memory[i].eps_Q, file[i].eps_Q) << i;
      EXPECT_EQ(memory[i].line, file[i].line) << i;
      EXPECT_FALSE(memory[i].angle_deg.has_value());
      EXPECT_TRUE(memory[i].group.empty());
    }
  }
}

// Tests the noise model against the independent code path of the generator:
// strain_from_forces of write_field_record's truth forces gives its field
// record's strain channels bit for bit (same expression, same noise streams),
// the other channels unchanged.
TEST(StrainFromForces, ReproducesTheGeneratorsFieldRecordFromItsTruthForces) {
  const fs::path dir = scratch("generator");
  SyntheticOptions o;
  o.duration_s = 6;
  o.rate_hz = 200;
  o.offset_drift = 2.0;  // field offsets differ from the calibration's: they must be used
  const SyntheticTruth t = make_truth(o);
  write_field_record(dir / "field.csv", t, o, dir / "truth.csv");
  const acq::Record field = acq::read_record(dir / "field.csv");
  const acq::Record truth = acq::read_record(dir / "truth.csv");
  StrainFromForcesOptions so;
  so.seed = o.seed;
  so.strain_noise = o.strain_noise;
  const acq::Record strain = strain_from_forces(truth, t, so);
  EXPECT_EQ(strain.header.strain_unit, "ue");
  std::size_t strain_channels = 0;
  for (const auto& ch : strain.header.channels) {
    ASSERT_TRUE(field.header.has(ch.name)) << ch.name;
    EXPECT_EQ(strain.column(ch.name), field.column(ch.name)) << ch.name;  // exact
    strain_channels += acq::is_strain_channel(ch.name) ? 1 : 0;
  }
  EXPECT_EQ(strain_channels, 16u);
}

// Tests that fed in blocks of 7 rows the converter gives the whole-record
// result bit for bit (the noise streams run on across blocks), and the output
// header: forces replaced in place by strain in the truth's unit, every other
// channel, attribute and the running direction unchanged.
TEST(StrainFromForces, BlockwiseEqualsWholeAndReplacesTheForcesInPlace) {
  const acq::Record forces = force_record(2, 60.0, 1.0, 100.0);
  WheelsetTruthOptions to;
  to.wheelsets = 2;
  to.strain_unit = "mV/V";
  const SyntheticTruth t = make_wheelset_truth(to);
  const acq::Record whole = strain_from_forces(forces, t);
  EXPECT_EQ(
      whole.header.names(),
      (std::vector<std::string>{"time_s", "distance_m", "speed_kmh", "W1.L.eps_P", "W1.L.eps_Q",
                                "W1.R.eps_P", "W1.R.eps_Q", "W2.L.eps_P", "W2.L.eps_Q",
                                "W2.R.eps_P", "W2.R.eps_Q", "CB1.acc_y", "CB1.acc_z", "W1.y_mm"}));
  EXPECT_EQ(whole.header.strain_unit, "mV/V");
  EXPECT_EQ(whole.header.channels[3].unit, "mV/V");
  EXPECT_EQ(whole.header.attributes.at("source"), "railval simulate");
  for (const char* name : {"time_s", "distance_m", "CB1.acc_z", "W1.y_mm"}) {
    EXPECT_EQ(whole.column(name), forces.column(name)) << name;
  }

  StrainFromForces maker(forces.header, t);
  acq::Block in(forces.columns.size(), 7), out;
  std::vector<std::vector<double>> blockwise(forces.columns.size());
  for (std::size_t first = 0; first < forces.rows(); first += 7) {
    const std::size_t n = std::min<std::size_t>(7, forces.rows() - first);
    for (std::size_t c = 0; c < forces.columns.size(); ++c) {
      for (std::size_t i = 0; i < n; ++i) in.at(i, c) = forces.columns[c][first + i];
    }
    in.set_rows(n);
    maker.convert(in, out);
    for (std::size_t c = 0; c < forces.columns.size(); ++c) {
      const auto x = out.column(c);
      blockwise[c].insert(blockwise[c].end(), x.begin(), x.end());
    }
  }
  EXPECT_EQ(blockwise, whole.columns);
}

// Tests the round trip forces -> strain (no noise) -> fit of the in-memory
// load steps -> StrainConverter -> forces for a six-axle locomotive. Error
// budget: the fit of exact readings recovers S and eps0 to ~n u kappa_design
// relative (n = 74 steps, u = 1.1e-16, kappa_design ~ 10: ~1e-13); the
// inversion and the products add a few u; the force error is at most cond(S)
// (~1.3, in the fit statistics) times that relative error of the largest
// force plus the offset term |eps0| / Kp (~170 + 60 kN): ~4e-11 kN. The
// loads of the steps are displayed to 0.01 kN but the readings are made from
// the displayed loads, so that rounding does not enter. 1e-8 kN keeps a
// margin of ~250 over the budget and is 1e-6 of the load display.
TEST(StrainFromForces, RoundTripWithoutNoiseGivesTheForcesBack) {
  const SyntheticTruth t = make_wheelset_truth(locomotive());
  SyntheticOptions so;
  so.seed = 77;
  so.calibration_noise = 0.0;
  const cal::Calibration c = fit(calibration_steps(t, so));
  ASSERT_EQ(c.matrices.size(), 12u);
  double worst_condition = 0.0;
  for (const auto& m : c.matrices) worst_condition = std::max(worst_condition, m.fit.condition);
  EXPECT_LT(worst_condition, 1.5);  // the budget's cond(S)

  const acq::Record forces = force_record(6, 112.8, 4.0, 250.0);
  StrainFromForcesOptions no_noise;
  no_noise.strain_noise = 0.0;
  const acq::Record strain = strain_from_forces(forces, t, no_noise, "locomotive run");
  const cal::ConvertedRecord back = cal::convert_strain_record(strain, c, {}, "locomotive run");
  double worst = 0.0;
  for (const auto& name : back.summary.force_channels) {
    const auto& f = back.record.column(name);
    const auto& truth = forces.column(name);
    for (std::size_t i = 0; i < f.size(); ++i) worst = std::max(worst, std::abs(f[i] - truth[i]));
  }
  EXPECT_EQ(back.summary.force_channels.size(), 24u);
  EXPECT_LT(worst, 1e-8);
  EXPECT_EQ(back.record.column("CB1.acc_y"), forces.column("CB1.acc_y"));
}

// Tests the noise model through the conversion: with white bridge noise of
// RMS sigma, F - F_true = S^-1 n, so per wheel the RMS error of P is
// sigma sqrt((S^-1)_00^2 + (S^-1)_01^2) and of Q sigma sqrt((S^-1)_10^2 +
// (S^-1)_11^2) (closed form, true S; the calibration is noise-free so the
// fitted S is the true one to ~1e-13). Over N = 20000 samples an RMS
// estimate scatters by 1/sqrt(2N) = 0.5 % relative, so 2 % is 4 standard
// errors; the mean error (bias) scatters by sigma_F / sqrt(N), so 4 sigma_F /
// sqrt(N) bounds it.
TEST(StrainFromForces, ForceErrorIsTheBridgeNoisePropagatedThroughTheInverse) {
  const SyntheticTruth t = make_wheelset_truth(locomotive());
  SyntheticOptions so;
  so.seed = 77;
  so.calibration_noise = 0.0;
  const cal::Calibration c = fit(calibration_steps(t, so));
  const acq::Record forces = force_record(6, 112.8, 40.0, 500.0);
  StrainFromForcesOptions noisy;
  noisy.seed = 5;
  noisy.strain_noise = 0.5;  // ue RMS, the generator's default
  const cal::ConvertedRecord back =
      cal::convert_strain_record(strain_from_forces(forces, t, noisy), c);
  const double n = static_cast<double>(forces.rows());
  ASSERT_EQ(forces.rows(), 20000u);
  for (const WheelTruth& w : t.wheels) {
    Eigen::Matrix2d S;
    S << w.kp, w.epq, w.eqp, w.kq;
    const Eigen::Matrix2d inv = S.inverse();
    const double expected[2] = {noisy.strain_noise * inv.row(0).norm(),
                                noisy.strain_noise * inv.row(1).norm()};
    for (int j = 0; j < 2; ++j) {
      const std::string name =
          acq::wheel_channel_name(w.wheelset, w.side, j == 0 ? "P_kN" : "Q_kN");
      const auto& f = back.record.column(name);
      const auto& truth = forces.column(name);
      double sum = 0.0, sum2 = 0.0;
      for (std::size_t i = 0; i < f.size(); ++i) {
        sum += f[i] - truth[i];
        sum2 += (f[i] - truth[i]) * (f[i] - truth[i]);
      }
      EXPECT_NEAR(std::sqrt(sum2 / n) / expected[j], 1.0, 0.02) << name;
      EXPECT_LT(std::abs(sum / n), 4.0 * expected[j] / std::sqrt(n)) << name;
    }
  }
}

// Expects an InputError whose message holds every part.
template <class F>
void expect_input_error(F&& f, const std::vector<std::string>& parts) {
  try {
    f();
    ADD_FAILURE() << "accepted";
  } catch (const InputError& e) {
    for (const auto& part : parts) {
      EXPECT_NE(std::string(e.what()).find(part), std::string::npos) << e.what();
    }
  }
}

// Tests the refusals: no wheel forces, a wheelset missing from the truth,
// P without Q, a NaN sample (naming channel and sample), strain already there.
TEST(StrainFromForces, RefusesRecordsItCannotTurnIntoStrain) {
  const SyntheticTruth four = make_wheelset_truth({});
  acq::Record no_forces = force_record(0, 60.0, 0.1, 100.0);
  expect_input_error([&] { strain_from_forces(no_forces, four, {}, "run A"); },
                     {"run A", "expected wheel force channels", "got none"});
  const acq::Record six = force_record(6, 60.0, 0.1, 100.0);
  expect_input_error([&] { strain_from_forces(six, four, {}, "run B"); },
                     {"run B", "W5.L.P_kN", "expected a calibration truth for W5.L", "W1.L, W1.R"});
  acq::Record lonely = force_record(1, 60.0, 0.1, 100.0);
  lonely.header.channels[*lonely.header.find("W1.R.Q_kN")].name = "W1.R.lateral";
  expect_input_error([&] { strain_from_forces(lonely, four); },
                     {"W1.R.Q_kN", "missing channel", "beside W1.R.P_kN"});
  acq::Record nan = force_record(1, 60.0, 0.1, 100.0);
  nan.column("W1.L.Q_kN")[4] = std::numeric_limits<double>::quiet_NaN();
  expect_input_error([&] { strain_from_forces(nan, four, {}, "run C"); },
                     {"run C", "W1.L.Q_kN", "finite", "sample 4"});
  acq::Record both = force_record(1, 60.0, 0.1, 100.0);
  both.add_channel({"W1.L.eps_P", "ue"}, std::vector<double>(both.rows(), 0.0));
  expect_input_error([&] { strain_from_forces(both, four); },
                     {"W1.L.eps_P", "expected no strain channel"});
  StrainFromForcesOptions bad;
  bad.strain_noise = -1.0;
  EXPECT_NE(bad.validate().find("strain_noise"), std::string::npos);
  EXPECT_THROW(strain_from_forces(six, make_wheelset_truth(locomotive()), bad),
               std::invalid_argument);
}

}  // namespace
}  // namespace railval::datasets
