#pragma once
// Block-level strain -> force conversion, the one implementation behind
// convert_record (files) and convert_strain_record (a Record in memory).
//
// A StrainConverter is made once per strain record from its header: it sorts
// the channels into bridge pairs and pass-through channels, matches every
// pair with its calibration matrices (checked inverse) and fixes the output
// header (convert.hpp, "Output"). convert() then turns one acquisition::Block
// of the strain record into one Block of the force record, per sample
//   F = S^-1 (eps - eps0)   [kN] from [strain unit],
// with the nearest calibrated angle for angle-dependent matrices. It keeps no
// state between blocks, so a record may be converted in blocks of any size
// with the same bits.
//
// Offsets eps0 are the calibration's, or per bridge pair measured ones (the
// mean strain over an unloaded stretch, ZeroOffsetAccumulator below).

#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "railval/acquisition/record.hpp"
#include "railval/calibration/calibration.hpp"
#include "railval/calibration/convert.hpp"

namespace railval::calibration {

struct StrainConverterOptions {
  bool keep_strain = false;  // also copy the strain channels to the output
  // Where the header came from, for messages: the file name (or a name for a
  // record in memory) and the 1-based line of the channel-name header (0: none).
  std::string source = "strain record";
  std::int64_t header_row = 0;
};

class StrainConverter {
 public:
  // Uses the calibration's offsets. Throws InputError (naming source,
  // header_row and channel) for: no strain channels, a record strain unit
  // other than the calibration's, eps_P without eps_Q or the reverse, a strain
  // channel with no calibration matrix, a calibration matrix that is not
  // invertible within cal.options.max_condition, a missing W<n>.angle_deg for
  // angle-dependent matrices, an output force channel already in the record.
  StrainConverter(const acquisition::RecordHeader& strain_header, const Calibration& cal,
                  const StrainConverterOptions& options = {});
  // Same, then set_offsets(offsets).
  StrainConverter(const acquisition::RecordHeader& strain_header, const Calibration& cal,
                  std::span<const BridgeOffsets> offsets,
                  const StrainConverterOptions& options = {});

  // Replaces the offsets of every bridge pair (all angles of a pair alike) by
  // the entry with its channel_P and channel_Q. Throws std::invalid_argument
  // naming the pair when an entry is missing or names no pair of the record.
  void set_offsets(std::span<const BridgeOffsets> offsets);

  const acquisition::RecordHeader& input_header() const { return in_header_; }
  const acquisition::RecordHeader& output_header() const { return out_header_; }
  // Per bridge pair, in output order (wheelset, side, group): the strain
  // channel names, the offsets in use and (for measured ones) their samples.
  const std::vector<BridgeOffsets>& offsets() const { return offsets_; }
  const std::vector<std::string>& force_channels() const { return force_channels_; }
  const std::vector<std::string>& passed_through() const { return passed_through_; }
  const std::string& strain_unit() const { return in_header_.strain_unit; }
  const std::string& source() const { return source_; }  // options.source
  std::size_t pairs() const { return pairs_.size(); }
  // Input columns of bridge pair k's eps_P and eps_Q.
  std::size_t column_P(std::size_t k) const { return pairs_[k].in_P; }
  std::size_t column_Q(std::size_t k) const { return pairs_[k].in_Q; }

  // Converts in.rows() rows. `in` has the input header's channels; `out` is
  // reshaped to the output channels only when its shape does not fit (so a
  // reused `out` never reallocates) and gets in.rows() rows.
  void convert(const acquisition::Block& in, acquisition::Block& out) const;

 private:
  // S^-1 and eps0 of one matrix, as plain numbers for the inner loop.
  struct Inverse {
    double angle_deg = 0.0;  // normalised [0, 360); unused for angle-independent pairs
    double i00 = 0.0, i01 = 0.0, i10 = 0.0, i11 = 0.0;  // [kN / strain unit]
    double eps_P0 = 0.0, eps_Q0 = 0.0;                  // [strain unit]
  };
  struct Pair {
    std::size_t in_P = 0, in_Q = 0;       // input columns
    std::optional<std::size_t> in_angle;  // W<n>.angle_deg column, angle-dependent only
    std::vector<Inverse> inverses;        // one, or one per calibrated angle
    std::size_t out_P = 0, out_Q = 0;     // output columns
  };
  static const Inverse& nearest(const std::vector<Inverse>& inverses, double angle_deg);

  std::string source_;
  acquisition::RecordHeader in_header_, out_header_;
  std::vector<std::size_t> pass_;  // input columns copied to output columns 1.., in order
  std::vector<Pair> pairs_;
  std::vector<BridgeOffsets> offsets_;
  std::vector<std::string> force_channels_, passed_through_;
};

// Throws InputError ({"command line", "--zero-from"}: "expected T0 <= T1, got
// T0:T1") unless t0_s <= t1_s (NaN fails).
void check_zero_interval(double t0_s, double t1_s);

// Mean strain of each bridge pair of a converter over the rows with time_s in
// [t0_s, t1_s] (an unloaded stretch: wheelset lifted, P = Q = 0), fed block by
// block. The sums run sample by sample in record order with Neumaier's
// compensation, so the means do not depend on how the record is cut into
// blocks and carry no rounding growth over long stretches.
class ZeroOffsetAccumulator {
 public:
  // check_zero_interval(t0_s, t1_s) first.
  ZeroOffsetAccumulator(const StrainConverter& converter, double t0_s, double t1_s);

  // Adds the block's rows in [t0, t1] (time_s strictly increasing, as the
  // readers check). Returns false once the block reached past t1: no later
  // block can add anything, so reading may stop.
  bool add(const acquisition::Block& block);

  std::uint64_t samples() const { return count_; }
  // The means as BridgeOffsets (samples set), in the converter's pair order.
  // Throws InputError naming the converter's source and time_s when no row
  // fell into the interval ("expected samples in the --zero-from interval").
  std::vector<BridgeOffsets> offsets() const;

 private:
  struct Sum {
    double sum = 0.0, compensation = 0.0;
    void add(double x);
    double value() const { return sum + compensation; }
  };
  const StrainConverter* converter_;
  double t0_s_, t1_s_;
  std::vector<Sum> sum_P_, sum_Q_;
  std::uint64_t count_ = 0;
  double t_first_s_, t_last_s_;  // span of the blocks seen (for the message)
};

// A force record converted in memory and what was done.
struct ConvertedRecord {
  acquisition::Record record;
  ConvertSummary summary;
};

// Whole-record conversion in memory, the same arithmetic as convert_record
// (the same bits for the same record). Uses options.zero_from_s,
// keep_strain and block_rows (the rows converted at a time, so the working
// buffers stay small); strain_unit and progress do not apply (the record's
// header carries its unit). `name` stands for the file in messages. Throws
// InputError as StrainConverter and ZeroOffsetAccumulator do, and for a
// record without rows, with ragged columns, with a non-finite sample or a
// time_s that does not strictly increase (what the readers check in files).
ConvertedRecord convert_strain_record(const acquisition::Record& strain, const Calibration& cal,
                                      const ConvertOptions& options = {},
                                      std::string_view name = "strain record");

}  // namespace railval::calibration
