// Tests of the block-level converter (StrainConverter), the zero-offset
// accumulator and the in-memory conversion of a whole Record.

#include "railval/calibration/strain_converter.hpp"

#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>
#include <limits>
#include <numbers>
#include <string>
#include <vector>

#include "allocation_counter.hpp"
#include "railval/acquisition/channel_names.hpp"
#include "railval/acquisition/input_error.hpp"
#include "railval/acquisition/record_io.hpp"
#include "railval/calibration/convert.hpp"
#include "railval/calibration/fit.hpp"
#include "railval/calibration/load_steps.hpp"
#include "test_support.hpp"

namespace railval::calibration {
namespace {

namespace acq = railval::acquisition;
using testing::grid_steps;
using testing::kLin2016;
using testing::kVerticalLeaky;
using testing::TrueMatrix;

const std::filesystem::path kSample = std::filesystem::path(RAILVAL_SOURCE_DIR) / "datasets/sample";

// The forces are exact to ~1e-11 kN for a noise-free fit with cond(S) ~ 1.2
// and strains of ~100 ue (convert_test.cpp, kExact); 1e-9 kN is far above
// that rounding and far below any physical effect.
constexpr double kExact = 1e-9;  // [kN]

// Strain record at 200 Hz: time_s, speed_kmh, W1.L and W1.R bridges made
// from P = 60 + 20 sin, Q = 5 + 25 sin [kN] with the matrices m[k] plus a
// per-bridge offset drift [ue]; forces are zero before unloaded_s.
struct Drift {
  double P = 0.0, Q = 0.0;  // [ue]
};
acq::Record make_record(const std::vector<TrueMatrix>& m, double seconds,
                        const std::vector<Drift>& drift = {}, double unloaded_s = 0.0) {
  acq::Record r;
  r.header.strain_unit = "ue";
  r.header.attributes["test_id"] = "T9";
  const auto rows = static_cast<std::size_t>(seconds * 200.0);
  std::vector<double> t(rows), v(rows);
  for (std::size_t i = 0; i < rows; ++i) {
    t[i] = static_cast<double>(i) / 200.0;
    v[i] = 80.0;
  }
  r.header.channels.push_back({"time_s", "s"});
  r.columns.push_back(t);
  r.add_channel({"speed_kmh", "km/h"}, v);
  for (std::size_t k = 0; k < m.size(); ++k) {
    std::vector<double> eP(rows), eQ(rows);
    const Drift d = k < drift.size() ? drift[k] : Drift{};
    for (std::size_t i = 0; i < rows; ++i) {
      const bool loaded = t[i] >= unloaded_s;
      const double w = 2.0 * std::numbers::pi * t[i];
      const double P = loaded ? 60.0 + 20.0 * std::sin(1.3 * w + static_cast<double>(k)) : 0.0;
      const double Q = loaded ? 5.0 + 25.0 * std::sin(0.7 * w) : 0.0;
      eP[i] = m[k].Kp * P + m[k].Epq * Q + m[k].eps_P0 + d.P;
      eQ[i] = m[k].Eqp * P + m[k].Kq * Q + m[k].eps_Q0 + d.Q;
    }
    const char side = k == 0 ? 'L' : 'R';
    r.add_channel({acq::wheel_channel_name(1, side, "eps_P"), "ue"}, eP);
    r.add_channel({acq::wheel_channel_name(1, side, "eps_Q"), "ue"}, eQ);
  }
  return r;
}

Calibration calibrate(const std::vector<TrueMatrix>& m) {
  std::vector<LoadStep> steps;
  for (std::size_t k = 0; k < m.size(); ++k) {
    const auto s = grid_steps(m[k], 1, k == 0 ? 'L' : 'R');
    steps.insert(steps.end(), s.begin(), s.end());
  }
  Calibration cal;
  const FitSummary summary = fit_calibration(steps, FitOptions{}, cal, "steps.csv");
  EXPECT_TRUE(summary.ok) << summary.message;
  return cal;
}

// Rows [first, first + n) of a record as a Block.
acq::Block& block_of(const acq::Record& r, std::size_t first, std::size_t n, acq::Block& b) {
  if (b.channels() != r.columns.size() || b.capacity() < n) b.reset(r.columns.size(), n);
  for (std::size_t c = 0; c < r.columns.size(); ++c) {
    for (std::size_t i = 0; i < n; ++i) b.at(i, c) = r.columns[c][first + i];
  }
  b.set_rows(n);
  return b;
}

// Fits the bundled sample's calibration from its load-step file.
Calibration sample_calibration() {
  Calibration cal;
  const FitSummary summary = fit_calibration(read_load_steps(kSample / "calibration_steps.csv"),
                                             FitOptions{}, cal, "calibration_steps.csv");
  EXPECT_TRUE(summary.ok) << summary.message;
  return cal;
}

// Tests that the in-memory path (Record read whole -> convert_strain_record)
// gives the same force columns, bit for bit, as convert_record's file output
// for the bundled sample, with the calibration offsets and re-zeroed on the
// 2 s zero stretch. The block sizes differ on purpose (the file path reads
// 8192 rows at a time, the memory path 1000): neither the per-sample
// arithmetic nor the compensated zero sums depend on the blocking. The CSV
// writer prints shortest round-trip numbers, so reading the output back
// loses no bit.
TEST(StrainConverter, InMemoryEqualsTheFileConversionBitForBitOnTheSample) {
  const auto dir = testing::test_dir();
  const Calibration cal = sample_calibration();
  const acq::Record strain = acq::read_record(kSample / "field_record.csv");
  ASSERT_GT(strain.rows(), 20000u);
  for (const bool zero : {false, true}) {
    SCOPED_TRACE(zero ? "zeroed" : "calibration offsets");
    ConvertOptions options;
    options.progress = false;
    if (zero) options.zero_from_s = std::pair{0.0, 1.9};
    const auto out = dir / (zero ? "zeroed.csv" : "plain.csv");
    const ConvertSummary file_summary =
        convert_record(kSample / "field_record.csv", cal, options, out);
    const acq::Record from_file = acq::read_record(out);

    options.block_rows = 1000;
    const ConvertedRecord in_memory = convert_strain_record(strain, cal, options, "field_record");
    ASSERT_EQ(in_memory.record.header.names(), from_file.header.names());
    for (std::size_t c = 0; c < from_file.columns.size(); ++c) {
      EXPECT_EQ(in_memory.record.columns[c], from_file.columns[c])  // exact double equality
          << from_file.header.channels[c].name;
    }
    EXPECT_EQ(in_memory.record.header.channels[*in_memory.record.header.find("W1.L.P_kN")].unit,
              "kN");
    EXPECT_EQ(in_memory.summary.rows, file_summary.rows);
    EXPECT_EQ(in_memory.summary.zeroed_from_record, zero);
    ASSERT_EQ(in_memory.summary.offsets.size(), 8u);
    for (std::size_t k = 0; k < 8; ++k) {
      EXPECT_EQ(in_memory.summary.offsets[k].eps_P0, file_summary.offsets[k].eps_P0);
      EXPECT_EQ(in_memory.summary.offsets[k].eps_Q0, file_summary.offsets[k].eps_Q0);
      EXPECT_EQ(in_memory.summary.offsets[k].samples, zero ? 476u : 0u);  // 0..1.9 s at 250 Hz
    }
  }
}

// Tests that the converter applies F = S^-1 (eps - eps0) per sample: on a
// record whose bridges drifted by d since calibration, calibration offsets
// give forces off by exactly S^-1 d (closed form), and the offsets measured
// over the unloaded stretch, handed to the constructor, recover the true
// forces (within kExact, zero at the unloaded samples).
TEST(StrainConverter, MeasuredOffsetsRemoveTheDriftAndCalibrationOffsetsKeepSInverseD) {
  const std::vector<TrueMatrix> m{kLin2016, kVerticalLeaky};
  const std::vector<Drift> drift{{8.0, -3.0}, {0.0, 5.5}};
  const acq::Record strain = make_record(m, 2.0, drift, 0.5);
  const acq::Record clean = make_record(m, 2.0, {}, 0.5);
  const Calibration cal = calibrate(m);

  const StrainConverter plain(strain.header, cal);
  acq::Block in, out;
  block_of(strain, 0, strain.rows(), in);
  ZeroOffsetAccumulator zero(plain, 0.0, 0.45);
  EXPECT_FALSE(zero.add(in));      // the block reaches past 0.45 s: reading may stop
  EXPECT_EQ(zero.samples(), 91u);  // 0 .. 0.45 s at 200 Hz, both ends included
  const StrainConverter zeroed(strain.header, cal, zero.offsets());
  EXPECT_EQ(zeroed.offsets()[1].samples, 91u);

  acq::Block clean_in, truth_out, plain_out, zeroed_out;
  block_of(clean, 0, clean.rows(), clean_in);
  plain.convert(clean_in, truth_out);  // the calibration's offsets are right for the clean record
  plain.convert(in, plain_out);
  zeroed.convert(in, zeroed_out);
  ASSERT_EQ(plain.output_header().names(),
            (std::vector<std::string>{"time_s", "speed_kmh", "W1.L.P_kN", "W1.L.Q_kN", "W1.R.P_kN",
                                      "W1.R.Q_kN"}));
  for (std::size_t k = 0; k < 2; ++k) {
    const Eigen::Vector2d bias =
        cal.matrices[k].S().inverse() * Eigen::Vector2d(drift[k].P, drift[k].Q);
    for (std::size_t i = 0; i < strain.rows(); ++i) {
      for (std::size_t j = 0; j < 2; ++j) {
        const std::size_t c = 2 + 2 * k + j;
        EXPECT_NEAR(plain_out.at(i, c) - truth_out.at(i, c), bias(j), kExact) << k << " " << i;
        EXPECT_NEAR(zeroed_out.at(i, c), truth_out.at(i, c), kExact) << k << " " << i;
      }
    }
  }
  // The bias is large enough for the test to tell the two apart.
  EXPECT_GT(std::abs(plain_out.at(0, 2) - zeroed_out.at(0, 2)), 5.0);  // 8 ue / 0.73 ue/kN
}

// Tests that the zero means do not depend on the blocking (bit for bit) and
// are the exact mean of a known sequence: offset c plus an alternating +-a
// over an even number of samples has mean c; with compensated sums the
// rounding is ~1 ulp of c, so 1e-13 ue.
TEST(StrainConverter, ZeroMeansAreExactAndIndependentOfTheBlocking) {
  acq::Record r = make_record({kLin2016}, 1.0);
  auto& eP = r.column("W1.L.eps_P");
  auto& eQ = r.column("W1.L.eps_Q");
  for (std::size_t i = 0; i < eP.size(); ++i) {
    eP[i] = 12.3 + (i % 2 == 0 ? 0.7 : -0.7);
    eQ[i] = -4.1 + (i % 2 == 0 ? -1e-3 : 1e-3);
  }
  const StrainConverter converter(r.header, calibrate({kLin2016}));
  std::vector<BridgeOffsets> results;
  for (const std::size_t rows : {std::size_t{1}, std::size_t{3}, std::size_t{64}, r.rows()}) {
    ZeroOffsetAccumulator zero(converter, 0.0, 0.995);  // all 200 samples
    acq::Block b;
    for (std::size_t first = 0; first < r.rows(); first += rows) {
      zero.add(block_of(r, first, std::min(rows, r.rows() - first), b));
    }
    results.push_back(zero.offsets().front());
  }
  EXPECT_EQ(results[0].samples, 200u);
  EXPECT_NEAR(results[0].eps_P0, 12.3, 1e-13);
  EXPECT_NEAR(results[0].eps_Q0, -4.1, 1e-13);
  for (const auto& o : results) {
    EXPECT_EQ(o.eps_P0, results[0].eps_P0);
    EXPECT_EQ(o.eps_Q0, results[0].eps_Q0);
  }
}

// Tests that converting block after block into one reused output block
// allocates nothing after the first block (the accumulator neither).
TEST(StrainConverter, ConvertsBlocksWithoutAllocating) {
  const acq::Record r = make_record({kLin2016, kVerticalLeaky}, 5.0);
  const StrainConverter converter(r.header, calibrate({kLin2016, kVerticalLeaky}));
  ZeroOffsetAccumulator zero(converter, 0.0, 10.0);
  acq::Block in(r.columns.size(), 50), out;
  block_of(r, 0, 50, in);
  converter.convert(in, out);  // shapes `out`
  const std::size_t before = railval::test::allocation_count();
  for (std::size_t first = 0; first + 50 <= r.rows(); first += 50) {
    block_of(r, first, 50, in);
    converter.convert(in, out);
    zero.add(in);
  }
  EXPECT_EQ(railval::test::allocation_count() - before, 0u);
  EXPECT_EQ(zero.samples(), r.rows());  // the loop did run over the record
}

// Tests that the memory path refuses what the readers refuse in a file, and
// names the record, the channel and the sample.
TEST(StrainConverter, InMemoryRefusesNonFiniteSamplesAndTimeGoingBack) {
  const std::vector<TrueMatrix> m{kLin2016};
  const Calibration cal = calibrate(m);
  auto expect_refused = [&](const acq::Record& r, const std::vector<std::string>& parts) {
    try {
      convert_strain_record(r, cal, {}, "run 3");
      ADD_FAILURE() << "converted";
    } catch (const InputError& e) {
      for (const auto& part : parts)
        EXPECT_NE(std::string(e.what()).find(part), std::string::npos) << e.what();
    }
  };
  acq::Record nan = make_record(m, 0.5);
  nan.column("W1.L.eps_Q")[17] = std::numeric_limits<double>::quiet_NaN();
  expect_refused(nan, {"run 3", "W1.L.eps_Q", "sample 17", "finite", "nan"});
  acq::Record back = make_record(m, 0.5);
  back.column("time_s")[30] = back.column("time_s")[29];
  expect_refused(back, {"run 3", "time_s", "strictly increasing", "sample 30"});
  acq::Record empty = make_record(m, 0.5);
  for (auto& c : empty.columns) c.clear();
  expect_refused(empty, {"run 3", "no rows"});
  ConvertOptions late;
  late.zero_from_s = std::pair{10.0, 11.0};
  try {
    convert_strain_record(make_record(m, 0.5), cal, late, "run 3");
    ADD_FAILURE() << "converted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("expected samples in the --zero-from interval [10, 11]"),
              std::string::npos)
        << e.what();
  }
}

// Tests that the converter's channel checks name the source given in its
// options (a record in memory has no file), and that offsets must cover
// exactly the record's bridge pairs.
TEST(StrainConverter, NamesItsSourceAndRefusesOffsetsOfOtherPairs) {
  acq::Record r = make_record({kLin2016, kVerticalLeaky}, 0.5);
  const Calibration one = calibrate({kLin2016});
  StrainConverterOptions options;
  options.source = "simulated run V3";
  try {
    StrainConverter converter(r.header, one, options);
    ADD_FAILURE() << "made a converter without a W1.R matrix";
  } catch (const InputError& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find("simulated run V3"), std::string::npos) << msg;
    EXPECT_NE(msg.find("W1.R.eps_P"), std::string::npos) << msg;
    EXPECT_NE(msg.find("calibrated: W1.L"), std::string::npos) << msg;
  }
  const StrainConverter converter(r.header, calibrate({kLin2016, kVerticalLeaky}), options);
  std::vector<BridgeOffsets> offsets = converter.offsets();
  offsets.pop_back();
  StrainConverter copy = converter;
  EXPECT_THROW(copy.set_offsets(offsets), std::invalid_argument);  // W1.R missing
  offsets = converter.offsets();
  offsets.push_back({"W2.L.eps_P", "W2.L.eps_Q", 1.0, 2.0, 10});
  EXPECT_THROW(copy.set_offsets(offsets), std::invalid_argument);  // no such pair
  acq::Block wrong(3, 10), out;
  wrong.set_rows(10);
  EXPECT_THROW(converter.convert(wrong, out), std::invalid_argument);  // 3 channels, not 6
}

}  // namespace
}  // namespace railval::calibration
