#include "railval/calibration/convert.hpp"

#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <bit>
#include <cmath>
#include <fstream>
#include <functional>
#include <numbers>

#include "allocation_counter.hpp"
#include "railval/acquisition/channel_names.hpp"
#include "railval/acquisition/input_error.hpp"
#include "railval/acquisition/record_io.hpp"
#include "railval/calibration/fit.hpp"
#include "test_support.hpp"

namespace railval::calibration {
namespace {

namespace acq = railval::acquisition;
using testing::grid_steps;
using testing::kLin2016;
using testing::kVerticalLeaky;
using testing::TrueMatrix;

// Noise-free conversion: the fit of noise-free steps is exact to ~1e-13
// relative, the strains are ~100 ue and cond(S) ~ 1.2, so the forces are
// exact to ~1e-11 kN; the CSV and HDF5 round trips are bit-exact. 1e-9 kN
// is far below any physical effect and far above rounding.
constexpr double kExact = 1e-9;  // [kN]

struct TrueForces {
  double P, Q;  // [kN]
};
// Force history of bridge pair k at time t: vertical 40..80 kN, lateral -20..30 kN.
TrueForces forces(std::size_t k, double t) {
  const double w = 2.0 * std::numbers::pi;
  return {60.0 + 20.0 * std::sin(w * (1.3 + 0.1 * k) * t),
          5.0 + 25.0 * std::sin(w * (0.7 + 0.05 * k) * t + static_cast<double>(k))};
}

struct Bridge {
  int wheelset;
  char side;
  std::string group;
  TrueMatrix m;
  double drift_P = 0.0, drift_Q = 0.0;  // offset change since calibration [ue]
};

// Record at 200 Hz over `seconds`: time_s, speed_kmh, the strain pairs, CB1.acc_y.
// `unloaded_s`: forces are zero before this time (wheelset lifted).
acq::Record make_record(
    const std::vector<Bridge>& bridges, double seconds = 3.0, double unloaded_s = 0.0,
    const std::function<const TrueMatrix&(std::size_t, std::size_t)>& pick = {}) {
  acq::Record r;
  r.header.strain_unit = "ue";
  r.header.running_direction = -1;
  r.header.attributes["test_id"] = "T7";
  const auto rows = static_cast<std::size_t>(seconds * 200.0);
  std::vector<double> t(rows), v(rows), acc(rows);
  for (std::size_t i = 0; i < rows; ++i) {
    t[i] = static_cast<double>(i) / 200.0;
    v[i] = 80.0 + 0.01 * static_cast<double>(i);
    acc[i] = 0.1 * std::sin(0.37 * static_cast<double>(i));
  }
  r.header.channels.push_back({"time_s", "s"});
  r.columns.push_back(t);
  r.add_channel({"speed_kmh", "km/h"}, v);
  for (std::size_t k = 0; k < bridges.size(); ++k) {
    const Bridge& b = bridges[k];
    std::vector<double> eP(rows), eQ(rows);
    for (std::size_t i = 0; i < rows; ++i) {
      TrueForces f = forces(k, t[i]);
      if (t[i] < unloaded_s) f = {0.0, 0.0};
      const TrueMatrix& m = pick ? pick(k, i) : b.m;
      eP[i] = m.Kp * f.P + m.Epq * f.Q + m.eps_P0 + b.drift_P;  // eps = S F + eps0
      eQ[i] = m.Eqp * f.P + m.Kq * f.Q + m.eps_Q0 + b.drift_Q;
    }
    r.add_channel({acq::wheel_channel_name(b.wheelset, b.side, "eps_P", b.group), "ue"}, eP);
    r.add_channel({acq::wheel_channel_name(b.wheelset, b.side, "eps_Q", b.group), "ue"}, eQ);
  }
  r.add_channel({"CB1.acc_y", "m/s^2"}, acc);
  return r;
}

Calibration calibrate(const std::vector<Bridge>& bridges,
                      std::optional<double> angle = std::nullopt) {
  std::vector<LoadStep> steps;
  for (const Bridge& b : bridges) {
    const auto s = grid_steps(b.m, b.wheelset, b.side, 0.0, 1, b.group, angle);
    steps.insert(steps.end(), s.begin(), s.end());
  }
  Calibration cal;
  const auto summary = fit_calibration(steps, FitOptions{}, cal, "steps.csv");
  EXPECT_TRUE(summary.ok) << summary.message;
  return cal;
}

const std::vector<Bridge> kTwoWheels{{1, 'L', "", kLin2016}, {1, 'R', "", kVerticalLeaky}};

double max_error(const acq::Record& out, std::size_t k, const Bridge& b, bool lateral,
                 double unloaded_s = 0.0) {
  const auto& t = out.column("time_s");
  const auto& f =
      out.column(acq::wheel_channel_name(b.wheelset, b.side, lateral ? "Q_kN" : "P_kN", b.group));
  double e = 0.0;
  for (std::size_t i = 0; i < t.size(); ++i) {
    TrueForces truth = forces(k, t[i]);
    if (t[i] < unloaded_s) truth = {0.0, 0.0};
    e = std::max(e, std::abs(f[i] - (lateral ? truth.Q : truth.P)));
  }
  return e;
}

void check_inverts_not_transposed(const std::string& ext) {
  const auto dir = testing::test_dir();
  const auto in = dir / ("strain" + ext);
  const auto out = dir / ("forces" + ext);
  acq::write_record(in, make_record(kTwoWheels));
  const Calibration cal = calibrate(kTwoWheels);
  ConvertOptions options;
  options.block_rows = 128;  // several blocks, the last one partial
  const ConvertSummary summary = convert_record(in, cal, options, out);
  EXPECT_EQ(summary.rows, 600u);
  const acq::Record forces_out = acq::read_record(out);
  ASSERT_EQ(forces_out.rows(), 600u);
  for (std::size_t k = 0; k < kTwoWheels.size(); ++k) {
    EXPECT_LT(max_error(forces_out, k, kTwoWheels[k], false), kExact) << k;
    EXPECT_LT(max_error(forces_out, k, kTwoWheels[k], true), kExact) << k;
  }
  // The seed's transposed formula F = (S^T)^-1 (eps - eps0) on the same strains
  // misses the truth by far more than the tolerance: the test can tell them apart.
  const acq::Record strain = acq::read_record(in);
  for (std::size_t k = 0; k < kTwoWheels.size(); ++k) {
    const WheelCalibration& m = cal.matrices[k];
    const Eigen::Matrix2d transposed_inverse = m.S().transpose().inverse();
    const auto& eP = strain.column(acq::wheel_channel_name(1, m.side, "eps_P"));
    const auto& eQ = strain.column(acq::wheel_channel_name(1, m.side, "eps_Q"));
    const auto& t = strain.column("time_s");
    double worst = 0.0;
    for (std::size_t i = 0; i < t.size(); ++i) {
      const Eigen::Vector2d f = transposed_inverse * (Eigen::Vector2d(eP[i], eQ[i]) - m.eps0());
      const TrueForces truth = forces(k, t[i]);
      worst = std::max({worst, std::abs(f(0) - truth.P), std::abs(f(1) - truth.Q)});
    }
    EXPECT_GT(worst, 1e6 * kExact) << m.label();  // > 1 mN... in fact several kN
    EXPECT_GT(worst, 1.0) << m.label();
  }
}

// Tests that conversion inverts the fitted model exactly on noise-free data
// with strongly asymmetric cross-talk, and that the transposed formula would
// fail the same check (CSV record).
TEST(ConvertRecord, InvertsTheFittedModelNotItsTransposeCsv) {
  check_inverts_not_transposed(".csv");
}

// Same through HDF5 input and output.
TEST(ConvertRecord, InvertsTheFittedModelNotItsTransposeHdf5) {
  check_inverts_not_transposed(".h5");
}

// Tests the output header: time_s, other channels unchanged in order, then the
// forces; strain dropped unless kept; direction and attributes carried.
TEST(ConvertRecord, PassesOtherChannelsThroughAndDropsStrain) {
  const auto dir = testing::test_dir();
  const auto in = dir / "strain.csv";
  const acq::Record record = make_record(kTwoWheels, 1.0);
  acq::write_record(in, record);
  const Calibration cal = calibrate(kTwoWheels);
  ConvertOptions options;
  const auto summary = convert_record(in, cal, options, dir / "forces.csv");
  const acq::Record out = acq::read_record(dir / "forces.csv");
  EXPECT_EQ(out.header.names(),
            (std::vector<std::string>{"time_s", "speed_kmh", "CB1.acc_y", "W1.L.P_kN", "W1.L.Q_kN",
                                      "W1.R.P_kN", "W1.R.Q_kN"}));
  EXPECT_EQ(summary.force_channels.size(), 4u);
  for (const char* name : {"time_s", "speed_kmh", "CB1.acc_y"}) {
    EXPECT_EQ(out.column(name), record.column(name)) << name;  // bit for bit
  }
  EXPECT_EQ(out.header.running_direction, -1);
  EXPECT_EQ(out.header.attributes.at("test_id"), "T7");
  EXPECT_EQ(out.header.strain_unit, "");

  options.keep_strain = true;
  convert_record(in, cal, options, dir / "kept.csv");
  const acq::Record kept = acq::read_record(dir / "kept.csv");
  EXPECT_EQ(kept.header.names(),
            (std::vector<std::string>{"time_s", "speed_kmh", "W1.L.eps_P", "W1.L.eps_Q",
                                      "W1.R.eps_P", "W1.R.eps_Q", "CB1.acc_y", "W1.L.P_kN",
                                      "W1.L.Q_kN", "W1.R.P_kN", "W1.R.Q_kN"}));
  EXPECT_EQ(kept.column("W1.R.eps_Q"), record.column("W1.R.eps_Q"));
  EXPECT_EQ(kept.header.strain_unit, "ue");
}

// Tests that --zero-from replaces the calibration offsets by the mean strain
// of the unloaded stretch, so drifted offsets no longer bias the forces.
TEST(ConvertRecord, ZeroFromReplacesTheOffsetsWithTheUnloadedMean) {
  const auto dir = testing::test_dir();
  const auto in = dir / "strain.csv";
  std::vector<Bridge> drifted = kTwoWheels;
  drifted[0].drift_P = 8.0;
  drifted[0].drift_Q = -3.0;
  drifted[1].drift_Q = 5.5;
  acq::write_record(in, make_record(drifted, 3.0, 0.5));
  const Calibration cal = calibrate(kTwoWheels);

  ConvertOptions options;
  convert_record(in, cal, options, dir / "plain.csv");
  const acq::Record plain = acq::read_record(dir / "plain.csv");
  EXPECT_GT(max_error(plain, 0, drifted[0], false, 0.5), 1.0);  // 8 ue / 0.73 ue/kN ~ 11 kN

  options.zero_from_s = std::pair{0.0, 0.45};
  const auto summary = convert_record(in, cal, options, dir / "zeroed.csv");
  EXPECT_TRUE(summary.zeroed_from_record);
  ASSERT_EQ(summary.offsets.size(), 2u);
  EXPECT_EQ(summary.offsets[0].samples, 91u);  // 0 .. 0.45 s at 200 Hz, both ends included
  // The mean of a constant is exact to rounding of the sum of 91 values.
  EXPECT_NEAR(summary.offsets[0].eps_P0, kLin2016.eps_P0 + 8.0, 1e-12);
  EXPECT_NEAR(summary.offsets[1].eps_Q0, kVerticalLeaky.eps_Q0 + 5.5, 1e-12);
  const acq::Record zeroed = acq::read_record(dir / "zeroed.csv");
  for (std::size_t k = 0; k < drifted.size(); ++k) {
    EXPECT_LT(max_error(zeroed, k, drifted[k], false, 0.5), kExact);
    EXPECT_LT(max_error(zeroed, k, drifted[k], true, 0.5), kExact);
  }
}

// Expects convert_record to throw InputError naming every part, and to leave
// nothing beside the input in its directory.
void expect_refused(const std::filesystem::path& in, const Calibration& cal,
                    const ConvertOptions& options, const std::vector<std::string>& parts) {
  const auto out = in.parent_path() / "forces.csv";
  const std::size_t before = testing::files_in(in.parent_path());
  try {
    convert_record(in, cal, options, out);
    ADD_FAILURE() << "converted";
  } catch (const InputError& e) {
    const std::string msg = e.what();
    for (const auto& part : parts) EXPECT_NE(msg.find(part), std::string::npos) << msg;
  }
  EXPECT_FALSE(std::filesystem::exists(out));
  EXPECT_EQ(testing::files_in(in.parent_path()), before) << "temporary file left behind";
}

// Tests that a --zero-from interval without samples is refused.
TEST(ConvertRecord, RefusesZeroIntervalWithoutSamples) {
  const auto dir = testing::test_dir();
  acq::write_record(dir / "strain.csv", make_record(kTwoWheels, 1.0));
  ConvertOptions options;
  options.zero_from_s = std::pair{10.0, 11.0};
  expect_refused(dir / "strain.csv", calibrate(kTwoWheels), options,
                 {"strain.csv", "time_s", "expected samples", "[10, 11]"});
}

// Tests that a record with a header and no rows is refused, not converted
// into an empty force file that would pass for a result.
TEST(ConvertRecord, RefusesARecordWithoutRows) {
  const auto dir = testing::test_dir();
  acq::Record record = make_record(kTwoWheels, 1.0);
  for (auto& column : record.columns) column.clear();
  for (const char* name : {"strain.csv", "strain.h5"}) {
    SCOPED_TRACE(name);
    acq::write_record(dir / name, record);
    expect_refused(dir / name, calibrate(kTwoWheels), {},
                   {name, "time_s", "expected at least one row of samples", "no rows"});
    std::filesystem::remove(dir / name);
  }
}

// Tests that group channels W1.L.eps_P.g2 use the g2 matrix and give W1.L.P_kN.g2.
TEST(ConvertRecord, GroupChannelsUseTheirGroupMatrix) {
  const auto dir = testing::test_dir();
  const std::vector<Bridge> bridges{{1, 'L', "", kLin2016}, {1, 'L', "g2", kVerticalLeaky}};
  acq::write_record(dir / "strain.csv", make_record(bridges, 1.0));
  convert_record(dir / "strain.csv", calibrate(bridges), {}, dir / "forces.csv");
  const acq::Record out = acq::read_record(dir / "forces.csv");
  EXPECT_TRUE(out.header.has("W1.L.P_kN.g2"));
  for (std::size_t k = 0; k < bridges.size(); ++k) {
    EXPECT_LT(max_error(out, k, bridges[k], false), kExact) << k;
    EXPECT_LT(max_error(out, k, bridges[k], true), kExact) << k;
  }
}

// Tests that W<n>.angle_deg selects, per sample, the matrix of the nearest
// calibrated angle modulo 360 (0 for 350 and -10 deg, 180 for 170 and -170).
TEST(ConvertRecord, AngleChannelSelectsTheNearestCalibratedAngle) {
  const auto dir = testing::test_dir();
  std::vector<LoadStep> steps = grid_steps(kLin2016, 1, 'L', 0.0, 1, "", 0.0);
  const auto back = grid_steps(kVerticalLeaky, 1, 'L', 0.0, 1, "", 180.0);
  steps.insert(steps.end(), back.begin(), back.end());
  Calibration cal;
  ASSERT_TRUE(fit_calibration(steps, FitOptions{}, cal, "steps.csv").ok);

  const double angles[] = {10.0, 170.0, 350.0, -10.0, -170.0, 725.0, 95.0};
  const auto angle_of = [&](std::size_t i) { return angles[i % 7]; };
  const auto near_zero = [](double a) {
    const double d = std::fmod(std::abs(a), 360.0);
    return d < 90.0 || d > 270.0;
  };
  const std::vector<Bridge> bridges{{1, 'L', "", kLin2016}};
  acq::Record record =
      make_record(bridges, 1.0, 0.0, [&](std::size_t, std::size_t i) -> const TrueMatrix& {
        return near_zero(angle_of(i)) ? kLin2016 : kVerticalLeaky;
      });
  std::vector<double> angle(record.rows());
  for (std::size_t i = 0; i < angle.size(); ++i) angle[i] = angle_of(i);
  acq::write_record(dir / "no_angle.csv", record);
  record.add_channel({"W1.angle_deg", "deg"}, angle);
  acq::write_record(dir / "strain.csv", record);

  convert_record(dir / "strain.csv", cal, {}, dir / "forces.csv");
  const acq::Record out = acq::read_record(dir / "forces.csv");
  EXPECT_LT(max_error(out, 0, bridges[0], false), kExact);
  EXPECT_LT(max_error(out, 0, bridges[0], true), kExact);
  EXPECT_TRUE(out.header.has("W1.angle_deg"));  // passed through

  std::filesystem::remove(dir / "forces.csv");
  expect_refused(dir / "no_angle.csv", cal, {}, {"W1.angle_deg", "missing channel"});
}

// Tests that a record in another strain unit than the calibration is refused.
TEST(ConvertRecord, RefusesUnitMismatch) {
  const auto dir = testing::test_dir();
  acq::Record record = make_record(kTwoWheels, 0.5);
  record.header.strain_unit = "mV/V";
  for (auto& c : record.header.channels) {
    if (c.unit == "ue") c.unit = "mV/V";
  }
  for (const char* ext : {".csv", ".h5"}) {
    const auto in = dir / (std::string("strain") + ext);
    acq::write_record(in, record);
    expect_refused(in, calibrate(kTwoWheels), {},
                   {in.string(), "W1.L.eps_P", "unit mismatch", "'ue'", "'mV/V'"});
  }
}

// Tests that a strain channel without a calibration matrix is refused.
TEST(ConvertRecord, RefusesStrainChannelWithNoCalibration) {
  const auto dir = testing::test_dir();
  acq::write_record(dir / "strain.csv", make_record(kTwoWheels, 0.5));
  expect_refused(dir / "strain.csv", calibrate({kTwoWheels[0]}), {},
                 {"strain.csv", "W1.R.eps_P", "no calibration", "calibrated: W1.L"});
}

// Tests that eps_P without its eps_Q is refused naming the missing channel.
TEST(ConvertRecord, RefusesMissingEpsQ) {
  const auto dir = testing::test_dir();
  const acq::Record full = make_record(kTwoWheels, 0.5);
  acq::Record record;
  record.header = full.header;
  record.header.channels.clear();
  for (std::size_t c = 0; c < full.header.channels.size(); ++c) {
    if (full.header.channels[c].name == "W1.R.eps_Q") continue;
    record.header.channels.push_back(full.header.channels[c]);
    record.columns.push_back(full.columns[c]);
  }
  acq::write_record(dir / "strain.csv", record);
  expect_refused(dir / "strain.csv", calibrate(kTwoWheels), {},
                 {"strain.csv", "W1.R.eps_Q", "missing channel",
                  "row 5"});  // the header line, after four metadata lines
}

// Tests that a read error after blocks were already written leaves no output
// and no temporary file.
TEST(ConvertRecord, LeavesNothingWhenTheRecordFailsMidway) {
  const auto dir = testing::test_dir();
  {
    std::ofstream csv(dir / "strain.csv");
    csv << "time_s,W1.L.eps_P,W1.L.eps_Q\n";
    for (int i = 0; i < 3000; ++i) {
      csv << i * 0.005 << "," << (i == 2500 ? std::string("oops") : std::to_string(40 + i % 7))
          << ",10\n";
    }
  }
  ConvertOptions options;
  options.block_rows = 256;
  expect_refused(dir / "strain.csv", calibrate({kTwoWheels[0]}), options,
                 {"strain.csv", "W1.L.eps_P"});
}

// Tests that the conversion streams: the number of heap allocations does not
// grow with the number of blocks (a record 4x as long allocates the same).
TEST(ConvertRecord, AllocatesNothingPerBlock) {
  const auto dir = testing::test_dir();
  const Calibration cal = calibrate(kTwoWheels);
  for (const char* ext : {".csv", ".h5"}) {
    std::size_t counts[2] = {0, 0};
    for (int k = 0; k < 2; ++k) {
      const auto in = dir / (std::string("strain") + std::to_string(k) + ext);
      const auto out = dir / (std::string("forces") + std::to_string(k) + ext);
      acq::write_record(in, make_record(kTwoWheels, k == 0 ? 5.0 : 20.0));  // 1000 / 4000 rows
      ConvertOptions options;
      options.block_rows = 50;  // 20 / 80 blocks
      options.zero_from_s = std::pair{0.0, 1.0};
      const std::size_t before = railval::test::allocation_count();
      convert_record(in, cal, options, out);
      counts[k] = railval::test::allocation_count() - before;
    }
    EXPECT_GT(counts[0], 0u);  // the counter sees the conversion at all
    EXPECT_EQ(counts[0], counts[1]) << ext << ": allocations grow with the record length";
  }
}

}  // namespace
}  // namespace railval::calibration
