#pragma once
// A strain "field test" of a force record (measured-like strain from known
// forces, the truth kept beside it), in memory: the force record of one
// vehicle (a simulated run: W<n>.<L|R>.P_kN, .Q_kN) becomes the strain record
// its instrumented wheelsets would give with a known calibration
// (SyntheticTruth, synthetic_test.hpp) plus bridge noise, and the static
// calibration load steps of that truth come as calibration::LoadStep rows, so
// fit -> convert -> assess runs without files.
//
// Model per wheel (docs/formats.md, "Model and sign convention"), per sample:
//   eps_P = Kp P + Epq Q + eps_P0 + n_P,   eps_Q = Eqp P + Kq Q + eps_Q0 + n_Q,
// P, Q in kN, strain in the truth's strain unit, eps_*0 the field offsets
// (WheelTruth::field_eps_*0), n_P, n_Q white Gaussian of RMS strain_noise,
// independent per bridge: the arithmetic and noise streams of
// write_field_record, so its truth forces give its field record bit for bit.

#include <array>
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "railval/acquisition/record.hpp"
#include "railval/calibration/load_steps.hpp"
#include "railval/datasets/seeded_random.hpp"
#include "railval/datasets/synthetic_test.hpp"

namespace railval::datasets {

struct WheelsetTruthOptions {
  std::uint64_t seed = 20261214;   // the truth of wheelsets W1..W4 is make_truth's for this seed
  int wheelsets = 4;               // instrumented wheelsets W1..Wn, n in [1, 64]
  std::string strain_unit = "ue";  // "ue" or "mV/V"
  // Static wheel load of the vehicle [kN]: scales the calibration load
  // programme (calibration_steps: up to 1.5x in P, 0.6x that in Q), as a
  // calibration rig is loaded to the wheel it calibrates. 31.6 kN: the empty
  // C70 wagon of make_truth.
  double static_wheel_load_kN = 31.6;
  double offset_drift =
      0.0;  // RMS field - calibration offset shift [strain unit], as SyntheticOptions

  // Empty when usable, else what is wrong ("wheelsets: expected in [1, 64], got 0").
  std::string validate() const;
};

// The calibration truth of n instrumented wheelsets: wheelsets 4k+1..4k+4
// take the wheels of make_truth (4 wheelsets) for seed k = 0 ? seed : a
// seed mixed with k, renumbered; so n <= 4 gives make_truth's own wheels.
// Only wheels, strain_per_ue, the static loads and the calibration full
// scales describe this vehicle; the line and dynamics fields stay
// make_truth's (4 wheelsets), so the truth is for strain_from_forces and
// calibration_steps, not for write_field_record. Throws std::invalid_argument
// with validate()'s message.
SyntheticTruth make_wheelset_truth(const WheelsetTruthOptions& options);

// The static calibration load steps of a truth: the programme, load rounding,
// reading noise (options.seed, options.calibration_noise) and DAQ rounding
// (options.daq_resolution) of write_calibration_steps, row for row and bit
// for bit, without the file; line = the row's line in that file (2..).
std::vector<calibration::LoadStep> calibration_steps(const SyntheticTruth& truth,
                                                     const SyntheticOptions& options);

struct StrainFromForcesOptions {
  std::uint64_t seed = 20261214;  // noise streams, as SyntheticOptions::seed
  double strain_noise = 0.5;  // bridge noise [strain unit RMS], as SyntheticOptions::strain_noise

  // Empty when usable, else what is wrong.
  std::string validate() const;
};


// Block-wise: made once from the force record's header, then fed its blocks
// in order (the noise streams run on across blocks, so the result does not
// depend on the block size).
class StrainFromForces {
 public:
  // Throws InputError naming `name` and the channel for: time_s not first,
  // no wheel force channels, P_kN without Q_kN or the reverse, a force
  // channel with a bridge group, a wheel missing from the truth, a strain
  // channel already in the record; std::invalid_argument for bad options.
  StrainFromForces(const acquisition::RecordHeader& forces, const SyntheticTruth& truth,
                   const StrainFromForcesOptions& options = {}, std::string name = "force record");

  // time_s and every other channel unchanged and in order, each wheel's
  // P_kN/Q_kN replaced in place by its eps_P/eps_Q; strain_unit set.
  const acquisition::RecordHeader& output_header() const { return out_header_; }

  // Converts the next in.rows() rows into `out` (reshaped only when its shape
  // does not fit). Throws InputError naming the channel and the sample (0-based
  // from the record start) for a non-finite sample.
  void convert(const acquisition::Block& in, acquisition::Block& out);

 private:
  struct Wheel {
    std::size_t column_P = 0, column_Q = 0;  // in the force record = out column of eps_P, eps_Q
    double kp = 0, epq = 0, eqp = 0, kq = 0, eps_p0 = 0, eps_q0 = 0;
    std::size_t noise = 0;  // index of the wheel's eps_P stream in noise_ (eps_Q: +1)
  };
  std::string name_;
  double strain_noise_ = 0.0;
  acquisition::RecordHeader in_header_, out_header_;
  std::vector<Wheel> wheels_;
  std::vector<SeededRandom> noise_;
  std::uint64_t rows_done_ = 0;
};

// Whole record in memory (as StrainFromForces over blocks of 8192 rows);
// also refuses ragged columns.
acquisition::Record strain_from_forces(const acquisition::Record& forces,
                                       const SyntheticTruth& truth,
                                       const StrainFromForcesOptions& options = {},
                                       std::string_view name = "force record");

}  // namespace railval::datasets
