#pragma once
// Residual blocks of a parameter identification (docs/validation.md
// "Residual blocks"): one measured ("test") single-vehicle force record and
// a simulated ("theory") record of the same vehicle and run, with the same
// channel names, turned into a residual vector of fixed length,
//
//   r_k = (theory_k - test_k) / sigma_k      [-],
//
// the vector a least-squares fit drives to zero (cost 1/2 sum r_k^2: sigma is
// the standard deviation of the measured quantity, a weight w is sigma = 1/w).
// Three kinds of block:
//   time_history  channel values on a fixed grid of distance [m] or time [s],
//   spectrum      band powers of a channel's Welch PSD, in dB,
//   index         a governing value of a safety index (assessment::assess_record).
//
//   RecordResiduals residuals(test, {TimeHistoryBlock{.channels = {"W1.L.Q_kN"}}},
//                             context, "TEST_FORCES.h5");
//   residuals.estimate_alignment(first_theory);  // once, when a block has max_shift > 0
//   std::vector<double> r(residuals.size());
//   residuals.evaluate(theory, r);               // per simulation, from any thread

#include <cstddef>
#include <limits>
#include <span>
#include <string>
#include <string_view>
#include <utility>
#include <variant>
#include <vector>

#include "railval/acquisition/record.hpp"
#include "railval/assessment/assess.hpp"
#include "railval/assessment/sections.hpp"
#include "railval/validation/spectrum.hpp"

namespace railval::validation {

inline constexpr double kUnbounded = std::numeric_limits<double>::infinity();

// kind "time_history": each channel a sub-block of residuals
// (theory(x_i + shift) - test(x_i)) / sigma on the grid x_i = start + i step,
// start = max(from, first test abscissa), while x_i <= min(to, last test
// abscissa). The grid is fixed by the test, so the count never changes.
struct TimeHistoryBlock {
  std::vector<std::string> channels{};  // e.g. "W1.L.Q_kN", "CB1.acc_y"; one grid for all
  // Abscissa channel: "distance_m" [m] (default; the track is where the
  // excitation is) or "time_s" [s] (the record's time base, channels[0]), or
  // any other channel of both records that increases strictly over the
  // stretch used. from, to, step and max_shift are in its unit.
  std::string abscissa = "distance_m";
  double from = -kUnbounded, to = kUnbounded;  // window [abscissa unit]; clipped to the test
  double step = 0.5;                           // grid step [abscissa unit], > 0
  // > 0: both signals are low-passed zero-phase (Butterworth order 4, forward
  // and backward: -6 dB at the corner) on their own time base before the
  // resampling, so that content the model is not meant to reproduce (wheel
  // and rail roughness, structural modes) does not dominate the cost [Hz].
  double lowpass_Hz = 0;
  bool remove_mean = false;  // subtract each signal's mean over the grid: fit the fluctuations
  double sigma = 1;          // measurement standard deviation [channel unit], > 0
  // > 0: estimate_alignment() fixes the shift of theory against test within
  // ±max_shift [abscissa unit]; 0: no shift.
  double max_shift = 0;

  // Empty when usable; else what is wrong ("step: expected > 0, got 0").
  std::string validate() const;
};

// kind "spectrum": one residual per band,
// (10 log10 P_theory - 10 log10 P_test) / sigma_dB, P the power of the
// channel's one-sided Welch PSD in [f_low, f_high) [channel unit^2], each
// record's PSD taken on its own sample rate over the same time window.
struct SpectrumBlock {
  std::string channel{};
  std::vector<std::pair<double, double>>
      bands_Hz{};                                  // [f_low, f_high), 0 < f_low < f_high <= Nyquist
  double from_s = -kUnbounded, to_s = kUnbounded;  // time window [s] on time_s; clipped to the test
  WelchOptions welch{};
  double sigma_dB = 1;  // [dB], > 0

  std::string validate() const;
};

// kind "index": one residual (theory - test) / sigma of the governing value
// of one safety index in one section, the maximum over the items (wheels,
// wheelsets, carbody locations) or of one item, as assess_record gives it
// (the value comparison.hpp calls "maximum").
struct IndexBlock {
  // One of kIndexNames: derailment_coefficient [-], wheel_load_reduction_rate
  // [-], axle_lateral_force [kN], sperling_lateral [-], sperling_vertical [-],
  // wheel_lift [s], derailment_impulse [s].
  std::string index{};
  std::string section = "all";  // a section label of the context, or "all" (every row)
  std::string item{};  // "W1.L", "W1", "CB1": that item only; empty: the largest over items
  std::string statistic = "maximum";  // the governing value; the only statistic assess gives
  double sigma = 1;                   // [index unit], > 0

  std::string validate() const;
};

// The index names assess_record writes (assess.hpp, IndexRow::index).
inline constexpr const char* kIndexNames[] = {"derailment_coefficient", "wheel_load_reduction_rate",
                                              "axle_lateral_force",     "sperling_lateral",
                                              "sperling_vertical",      "wheel_lift",
                                              "derailment_impulse"};

using ResidualBlock = std::variant<TimeHistoryBlock, SpectrumBlock, IndexBlock>;

// Where one (sub-)block lies in the residual vector: one entry per channel
// of a time-history block, one per spectrum block, one per index block.
struct ResidualBlockInfo {
  std::string
      name;  // "time_history W1.L.Q_kN", "spectrum CB1.acc_y", "index derailment_coefficient all"
  std::string kind;                   // "time_history", "spectrum" or "index"
  std::size_t offset = 0, count = 0;  // residuals [offset, offset + count)
  std::string unit;  // of theory and test before dividing by sigma (channel unit, "dB", index unit)
  std::size_t block = 0;  // index of the ResidualBlock it comes from
  double sigma = 1;       // [unit]
};

// What the index blocks assess with (filled from the identification setup).
struct ResidualContext {
  // Standard, profile, vehicle class. static_axle_load_kN = 0: each record's
  // own attribute static_axle_load_kN, the theory falling back on the test's.
  assessment::AssessOptions assess;
  std::vector<assessment::Section> sections;  // of the run's line; empty: only "all"
};

// One test record with its blocks, prepared once (the test side filtered,
// resampled and assessed once); evaluate() is then called per simulation,
// from several threads at once: it is const and shares no mutable state.
class RecordResiduals {
 public:
  // Throws railval::InputError (input_error.hpp) naming `source` (the test record's file)
  // and the channel or key for: a block that does not validate, a channel the
  // test lacks, a window with fewer than 2 grid points (or fewer samples than
  // one Welch segment), a band outside (0, Nyquist] or holding no PSD bin or
  // no test power, an index or section assess cannot give, non-finite test
  // values in the window (the whole channel when it is low-passed: a filter
  // spreads a NaN), a time base not uniform within
  // context.assess.time_step_tolerance where one is filtered or transformed.
  RecordResiduals(const acquisition::Record& test, std::vector<ResidualBlock> blocks,
                  ResidualContext context, std::string source);

  std::size_t size() const { return size_; }  // residual count, fixed at construction
  const std::vector<ResidualBlockInfo>& blocks() const { return info_; }
  // The grid of the time-history block `block` (index into the blocks given)
  // [abscissa unit]; empty for other kinds.
  std::vector<double> grid(std::size_t block) const;

  // Fixes each time-history block's shift of theory against test from a
  // first theory: estimate_shift() within ±max_shift on the block's grid, per
  // channel, the block's shift the correlation-weighted mean over its
  // channels. Blocks with max_shift = 0 and other kinds keep 0. Returns the
  // shifts, one per block given [abscissa unit]. Throws std::invalid_argument
  // naming block and channel where no channel gives a shift (a constant
  // signal, the peak at ±max_shift) or as evaluate() for the theory.
  std::vector<double> estimate_alignment(const acquisition::Record& theory,
                                         std::string_view theory_name = "theory");
  // One shift per block given [abscissa unit]; |shift| <= max_shift, 0 where
  // max_shift = 0 (std::invalid_argument otherwise).
  void set_alignment(std::vector<double> shifts);
  const std::vector<double>& alignment() const { return shift_; }

  // (theory - test) / sigma into out (size() values). Throws
  // std::invalid_argument naming `theory_name` (the simulation, for
  // messages), the block and the channel when the theory lacks a channel,
  // does not cover the grid (by how much), is not strictly increasing on the
  // abscissa there or has non-finite values, or an index it cannot give.
  void evaluate(const acquisition::Record& theory, std::span<double> out,
                std::string_view theory_name = "theory") const;
  std::vector<double> evaluate(const acquisition::Record& theory,
                               std::string_view theory_name = "theory") const;

  // One line per block: kind, name, count, sigma.
  std::string brief() const;

 private:
  struct TimeHistoryData {
    std::vector<double> grid;                 // x_i [abscissa unit]
    std::vector<std::vector<double>> values;  // per channel, test on the grid (mean removed)
  };
  struct SpectrumData {
    double start_s = 0, end_s = 0;  // the clipped window [s]
    std::vector<double> test_dB;    // 10 log10 P_test per band
  };
  struct IndexData {
    double test = 0;  // governing value of the test
    std::string unit;
  };
  using Data = std::variant<TimeHistoryData, SpectrumData, IndexData>;

  std::vector<ResidualBlock> spec_;
  std::vector<Data> data_;
  std::vector<std::size_t> offset_;  // per block given
  std::vector<ResidualBlockInfo> info_;
  std::vector<double> shift_;
  ResidualContext context_;
  std::string source_;
  double test_axle_load_kN_ = 0;
  std::size_t size_ = 0;
};

}  // namespace railval::validation
