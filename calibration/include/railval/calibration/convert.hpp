#pragma once
// Strain record -> force record with a calibration, streamed in blocks.
//
// Input channels used (docs/formats.md):
//   W<n>.<L|R>.eps_P, W<n>.<L|R>.eps_Q            bridges of the wheel's default group
//   W<n>.<L|R>.eps_P.<g>, W<n>.<L|R>.eps_Q.<g>    bridges of bridge group <g>
//   W<n>.angle_deg                                 wheel angle [deg], selects per sample
//                                                  the nearest calibrated angle (mod 360)
//                                                  for angle-dependent matrices
// Output: time_s, every other channel unchanged and in order (strain channels
// only with keep_strain), then W<n>.<L|R>.P_kN and .Q_kN (with ".<g>" for a
// group) per bridge pair, sorted by wheelset, side, group.

#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "railval/calibration/calibration.hpp"

namespace railval::calibration {

struct ConvertOptions {
  // [T0, T1] in seconds of an unloaded stretch (wheelset lifted, P = Q = 0):
  // when set, the mean strain of each bridge over it replaces the
  // calibration's offsets (one extra pass over the record).
  std::optional<std::pair<double, double>> zero_from_s;
  // Strain unit of a CSV record (acquisition::ReadOptions::strain_unit).
  std::optional<std::string> strain_unit;
  bool keep_strain = false;       // also write the strain channels
  std::size_t block_rows = 8192;  // rows per streamed block
  bool progress = true;           // show progress (only when stderr is a terminal)
};

struct BridgeOffsets {
  std::string channel_P;  // e.g. "W1.L.eps_P.g2"
  std::string channel_Q;
  double eps_P0 = 0.0;  // offset used [strain unit]
  double eps_Q0 = 0.0;
  std::uint64_t samples = 0;  // samples averaged (zero_from_s), 0 = calibration offsets
};

struct ConvertSummary {
  std::uint64_t rows = 0;
  double t_begin_s = 0.0;
  double t_end_s = 0.0;
  std::vector<std::string> force_channels;  // output force channels, in order
  std::vector<std::string> passed_through;  // other channels copied
  std::vector<BridgeOffsets> offsets;       // per bridge pair
  bool zeroed_from_record = false;
  std::string strain_unit;

  std::string brief() const;
};

// Throws InputError (naming file and channel) for: a strain channel with no
// calibration, eps_P without eps_Q or the reverse, a missing W<n>.angle_deg
// for angle-dependent matrices, record strain unit != calibration strain
// unit, an output force channel already in the record, no strain channels
// at all, a zero_from_s interval with no samples, a record without rows; plus every read error of
// the record. The output is written to a temporary file and renamed at the
// end, so nothing is left on failure.
ConvertSummary convert_record(const std::filesystem::path& in, const Calibration& calibration,
                              const ConvertOptions& options, const std::filesystem::path& out);

}  // namespace railval::calibration
