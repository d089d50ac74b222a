#include "railval/calibration/strain_converter.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <stdexcept>
#include <tuple>

#include "railval/acquisition/channel_names.hpp"
#include "railval/acquisition/input_error.hpp"

namespace railval::calibration {
namespace {

namespace acq = railval::acquisition;

double circular_distance_deg(double a, double b) {
  double d = std::fmod(std::abs(a - b), 360.0);
  return d > 180.0 ? 360.0 - d : d;
}

std::string calibrated_list(const Calibration& cal) {
  std::string list;
  std::string last;
  for (const auto& m : cal.matrices) {
    std::string id = m.id() + (m.group.empty() ? "" : "." + m.group);
    if (id == last) continue;
    list += (list.empty() ? "" : ", ") + id;
    last = id;
  }
  return list;
}

}  // namespace

const StrainConverter::Inverse& StrainConverter::nearest(const std::vector<Inverse>& inverses,
                                                         double angle_deg) {
  std::size_t best = 0;
  double best_d = circular_distance_deg(angle_deg, inverses[0].angle_deg);
  for (std::size_t k = 1; k < inverses.size(); ++k) {
    const double d = circular_distance_deg(angle_deg, inverses[k].angle_deg);
    if (d < best_d) {
      best_d = d;
      best = k;
    }
  }
  return inverses[best];
}

StrainConverter::StrainConverter(const acq::RecordHeader& header, const Calibration& cal,
                                 const StrainConverterOptions& options)
    : source_(options.source), in_header_(header) {
  const std::string& file = options.source;
  const std::int64_t header_row = options.header_row;

  // --- Sort the record's channels into bridge pairs and pass-through.
  struct Found {
    std::optional<std::size_t> in_P, in_Q;
  };
  std::map<std::tuple<int, char, std::string>, Found> found;  // sorted: wheelset, side, group
  for (std::size_t c = 1; c < header.channels.size(); ++c) {
    const std::string& name = header.channels[c].name;
    if (!acq::is_strain_channel(name)) {
      pass_.push_back(c);
      continue;
    }
    if (options.keep_strain) pass_.push_back(c);
    const auto wc = acq::parse_wheel_channel(name);
    Found& f = found[{wc->wheelset, wc->side, wc->group}];
    (wc->quantity == "eps_P" ? f.in_P : f.in_Q) = c;
  }
  if (found.empty()) {
    throw_input_error({file, header_row, {}},
                      "expected strain channels W<n>.<L|R>.eps_P and .eps_Q, got none");
  }
  const Found& first_pair = found.begin()->second;
  const std::string& first_strain =
      header.channels[first_pair.in_P ? *first_pair.in_P : *first_pair.in_Q].name;
  if (header.strain_unit != cal.strain_unit) {
    throw_input_error({file, header_row, first_strain},
                      fmt::format("unit mismatch: expected strain unit '{}' (the calibration's), "
                                  "got '{}'",
                                  cal.strain_unit, header.strain_unit));
  }

  // --- The output header: time_s, the passed-through channels, then the forces.
  out_header_.channels.push_back(header.channels[0]);
  for (const std::size_t c : pass_) {
    out_header_.channels.push_back(header.channels[c]);
    passed_through_.push_back(header.channels[c].name);
  }
  out_header_.running_direction = header.running_direction;
  out_header_.attributes = header.attributes;
  out_header_.strain_unit = options.keep_strain ? header.strain_unit : std::string();

  // --- Match every pair with its matrices.
  for (const auto& [key, f] : found) {
    const auto& [wheelset, side, group] = key;
    const std::string name_P = acq::wheel_channel_name(wheelset, side, "eps_P", group);
    const std::string name_Q = acq::wheel_channel_name(wheelset, side, "eps_Q", group);
    if (!f.in_P || !f.in_Q) {
      throw_input_error({file, header_row, f.in_P ? name_Q : name_P},
                        fmt::format("missing channel: expected {} beside {}",
                                    f.in_P ? name_Q : name_P, f.in_P ? name_P : name_Q));
    }
    Pair p;
    p.in_P = *f.in_P;
    p.in_Q = *f.in_Q;
    for (const auto& m : cal.matrices) {
      if (m.wheelset != wheelset || m.side != side || m.group != group) continue;
      Eigen::Matrix2d inv;
      double condition = 0.0;
      // Already checked when the calibration was fitted or read; a hand-built
      // Calibration gets the same check here.
      const std::string why = checked_inverse(m, cal.options.max_condition, inv, condition);
      if (!why.empty()) {
        throw_input_error({file, header_row, name_P},
                          "calibration matrix " + m.label() + " is not usable: " + why);
      }
      Inverse x;
      x.angle_deg = m.angle_deg.value_or(0.0);
      x.i00 = inv(0, 0);
      x.i01 = inv(0, 1);
      x.i10 = inv(1, 0);
      x.i11 = inv(1, 1);
      x.eps_P0 = m.eps_P0;
      x.eps_Q0 = m.eps_Q0;
      p.inverses.push_back(x);
      if (m.angle_deg && !p.in_angle) {
        const std::string angle = fmt::format("W{}.angle_deg", wheelset);
        p.in_angle = header.find(angle);
        if (!p.in_angle) {
          throw_input_error({file, header_row, angle},
                            fmt::format("missing channel: expected {} to select the "
                                        "angle-dependent matrices of {}",
                                        angle, m.label()));
        }
      }
    }
    if (p.inverses.empty()) {
      throw_input_error(
          {file, header_row, name_P},
          fmt::format("strain channel with no calibration: expected a matrix for {}{} in the "
                      "calibration, got none (calibrated: {})",
                      acq::wheel_id(wheelset, side), group.empty() ? "" : " group " + group,
                      calibrated_list(cal)));
    }
    for (const char* q : {"P_kN", "Q_kN"}) {
      const std::string force = acq::wheel_channel_name(wheelset, side, q, group);
      if (header.has(force)) {
        throw_input_error({file, header_row, force},
                          "expected no force channel in a strain record (it would be "
                          "overwritten), got " +
                              force);
      }
      (q[0] == 'P' ? p.out_P : p.out_Q) = out_header_.channels.size();
      out_header_.channels.push_back({force, "kN"});
      force_channels_.push_back(force);
    }
    BridgeOffsets o;
    o.channel_P = name_P;
    o.channel_Q = name_Q;
    o.eps_P0 = p.inverses.front().eps_P0;
    o.eps_Q0 = p.inverses.front().eps_Q0;
    offsets_.push_back(o);
    pairs_.push_back(std::move(p));
  }
}

StrainConverter::StrainConverter(const acq::RecordHeader& header, const Calibration& cal,
                                 std::span<const BridgeOffsets> offsets,
                                 const StrainConverterOptions& options)
    : StrainConverter(header, cal, options) {
  set_offsets(offsets);
}

void StrainConverter::set_offsets(std::span<const BridgeOffsets> offsets) {
  for (const BridgeOffsets& o : offsets) {
    const bool known = std::any_of(offsets_.begin(), offsets_.end(), [&](const BridgeOffsets& p) {
      return p.channel_P == o.channel_P && p.channel_Q == o.channel_Q;
    });
    if (!known) {
      throw std::invalid_argument(fmt::format(
          "StrainConverter::set_offsets: expected offsets of the record's bridge pairs, got {} / "
          "{}, which is no pair of the record",
          o.channel_P, o.channel_Q));
    }
  }
  for (std::size_t k = 0; k < pairs_.size(); ++k) {
    const auto it = std::find_if(offsets.begin(), offsets.end(), [&](const BridgeOffsets& o) {
      return o.channel_P == offsets_[k].channel_P && o.channel_Q == offsets_[k].channel_Q;
    });
    if (it == offsets.end()) {
      throw std::invalid_argument(
          fmt::format("StrainConverter::set_offsets: expected offsets for {} / {}, got none",
                      offsets_[k].channel_P, offsets_[k].channel_Q));
    }
  }
  for (std::size_t k = 0; k < pairs_.size(); ++k) {
    const auto it = std::find_if(offsets.begin(), offsets.end(), [&](const BridgeOffsets& o) {
      return o.channel_P == offsets_[k].channel_P && o.channel_Q == offsets_[k].channel_Q;
    });
    for (Inverse& x : pairs_[k].inverses) {
      x.eps_P0 = it->eps_P0;
      x.eps_Q0 = it->eps_Q0;
    }
    offsets_[k] = *it;
  }
}

void StrainConverter::convert(const acq::Block& in, acq::Block& out) const {
  if (in.channels() != in_header_.channels.size()) {
    throw std::invalid_argument(fmt::format(
        "StrainConverter::convert: expected a block of {} channels (the strain record's), got {}",
        in_header_.channels.size(), in.channels()));
  }
  const std::size_t n = in.rows();
  const std::size_t channels = out_header_.channels.size();
  if (out.channels() != channels || out.capacity() < n) {
    out.reset(channels, std::max(n, in.capacity()));
  }
  const auto t = in.column(0);
  std::copy(t.begin(), t.end(), out.column_storage(0));
  for (std::size_t j = 0; j < pass_.size(); ++j) {
    const auto src = in.column(pass_[j]);
    std::copy(src.begin(), src.end(), out.column_storage(j + 1));
  }
  for (const Pair& p : pairs_) {
    const double* eP = in.column(p.in_P).data();
    const double* eQ = in.column(p.in_Q).data();
    double* P = out.column_storage(p.out_P);
    double* Q = out.column_storage(p.out_Q);
    if (!p.in_angle) {
      const Inverse& x = p.inverses.front();
      for (std::size_t i = 0; i < n; ++i) {
        const double dP = eP[i] - x.eps_P0;
        const double dQ = eQ[i] - x.eps_Q0;
        P[i] = x.i00 * dP + x.i01 * dQ;  // F = S^-1 (eps - eps0), not its transpose
        Q[i] = x.i10 * dP + x.i11 * dQ;
      }
    } else {
      const double* angle = in.column(*p.in_angle).data();
      for (std::size_t i = 0; i < n; ++i) {
        const Inverse& x = nearest(p.inverses, angle[i]);
        const double dP = eP[i] - x.eps_P0;
        const double dQ = eQ[i] - x.eps_Q0;
        P[i] = x.i00 * dP + x.i01 * dQ;
        Q[i] = x.i10 * dP + x.i11 * dQ;
      }
    }
  }
  out.set_rows(n);
}

// --- Zero offsets ------------------------------------------------------------

void check_zero_interval(double t0_s, double t1_s) {
  if (!(t0_s <= t1_s)) {
    throw_input_error({"command line", 0, "--zero-from"},
                      fmt::format("expected T0 <= T1, got {}:{}", t0_s, t1_s));
  }
}

void ZeroOffsetAccumulator::Sum::add(double x) {
  // Neumaier's variant of Kahan summation: the rounding error of each
  // addition is kept in `compensation`, whichever operand is larger.
  const double t = sum + x;
  compensation += std::abs(sum) >= std::abs(x) ? (sum - t) + x : (x - t) + sum;
  sum = t;
}

ZeroOffsetAccumulator::ZeroOffsetAccumulator(const StrainConverter& converter, double t0_s,
                                             double t1_s)
    : converter_(&converter),
      t0_s_(t0_s),
      t1_s_(t1_s),
      sum_P_(converter.pairs()),
      sum_Q_(converter.pairs()),
      t_first_s_(std::numeric_limits<double>::quiet_NaN()),
      t_last_s_(std::numeric_limits<double>::quiet_NaN()) {
  check_zero_interval(t0_s, t1_s);
}

bool ZeroOffsetAccumulator::add(const acq::Block& block) {
  if (block.rows() == 0) return true;
  const auto t = block.column(0);
  if (std::isnan(t_first_s_)) t_first_s_ = t.front();
  t_last_s_ = t.back();
  // time_s is strictly increasing: the rows in [t0, t1] are one run.
  const auto lo = static_cast<std::size_t>(std::lower_bound(t.begin(), t.end(), t0_s_) - t.begin());
  const auto hi = static_cast<std::size_t>(std::upper_bound(t.begin(), t.end(), t1_s_) - t.begin());
  if (hi > lo) {
    for (std::size_t k = 0; k < sum_P_.size(); ++k) {
      const auto eP = block.column(converter_->column_P(k));
      const auto eQ = block.column(converter_->column_Q(k));
      for (std::size_t i = lo; i < hi; ++i) {
        sum_P_[k].add(eP[i]);
        sum_Q_[k].add(eQ[i]);
      }
    }
    count_ += hi - lo;
  }
  return hi == t.size();
}

std::vector<BridgeOffsets> ZeroOffsetAccumulator::offsets() const {
  if (count_ == 0) {
    throw_input_error({converter_->source(), 0, acq::kTimeChannel},
                      fmt::format("expected samples in the --zero-from interval [{}, {}] s, got "
                                  "none (record spans {} .. {} s)",
                                  t0_s_, t1_s_, t_first_s_, t_last_s_));
  }
  std::vector<BridgeOffsets> out = converter_->offsets();
  for (std::size_t k = 0; k < out.size(); ++k) {
    out[k].eps_P0 = sum_P_[k].value() / static_cast<double>(count_);
    out[k].eps_Q0 = sum_Q_[k].value() / static_cast<double>(count_);
    out[k].samples = count_;
  }
  return out;
}

// --- A record in memory --------------------------------------------------------

namespace {

// What the readers check in a file, for a Record made in memory.
void check_record(const acq::Record& r, const std::string& name) {
  const auto& channels = r.header.channels;
  if (channels.empty() || channels[0].name != acq::kTimeChannel) {
    throw_input_error({name, 0, channels.empty() ? std::string_view() : channels[0].name},
                      fmt::format("expected {} as the first channel, got {}", acq::kTimeChannel,
                                  channels.empty() ? "no channels" : channels[0].name));
  }
  if (r.columns.size() != channels.size()) {
    throw_input_error({name, 0, {}}, fmt::format("expected {} columns (one per channel), got {}",
                                                 channels.size(), r.columns.size()));
  }
  const std::size_t rows = r.rows();
  for (std::size_t c = 0; c < channels.size(); ++c) {
    const auto& x = r.columns[c];
    if (x.size() != rows) {
      throw_input_error(
          {name, 0, channels[c].name},
          fmt::format("expected {} samples (as {}), got {}", rows, acq::kTimeChannel, x.size()));
    }
    for (std::size_t i = 0; i < rows; ++i) {
      if (!std::isfinite(x[i])) {
        throw_input_error({name, 0, channels[c].name},
                          fmt::format("expected a finite number at sample {} (t = {} s), got {}", i,
                                      r.columns[0][i], x[i]));
      }
    }
  }
  const auto& t = r.columns[0];
  for (std::size_t i = 1; i < rows; ++i) {
    if (!(t[i] > t[i - 1])) {
      throw_input_error({name, 0, acq::kTimeChannel},
                        fmt::format("expected strictly increasing time at sample {}, got {} s "
                                    "after {} s",
                                    i, t[i], t[i - 1]));
    }
  }
}

// Copies rows [first, first + n) of the record into block (reshaped only
// when its shape does not fit).
void load_rows(const acq::Record& r, std::size_t first, std::size_t n, std::size_t capacity,
               acq::Block& block) {
  if (block.channels() != r.columns.size() || block.capacity() < n) {
    block.reset(r.columns.size(), capacity);
  }
  for (std::size_t c = 0; c < r.columns.size(); ++c) {
    const auto src = r.columns[c].begin() + static_cast<std::ptrdiff_t>(first);
    std::copy(src, src + static_cast<std::ptrdiff_t>(n), block.column_storage(c));
  }
  block.set_rows(n);
}

}  // namespace

ConvertedRecord convert_strain_record(const acq::Record& strain, const Calibration& cal,
                                      const ConvertOptions& options, std::string_view name) {
  if (options.block_rows == 0)
    throw std::invalid_argument("convert_strain_record: block_rows must be > 0");
  const std::string source(name);
  if (options.zero_from_s)
    check_zero_interval(options.zero_from_s->first, options.zero_from_s->second);
  check_record(strain, source);

  StrainConverterOptions converter_options;
  converter_options.keep_strain = options.keep_strain;
  converter_options.source = source;
  StrainConverter converter(strain.header, cal, converter_options);

  ConvertedRecord out;
  ConvertSummary& summary = out.summary;
  summary.strain_unit = strain.header.strain_unit;
  summary.passed_through = converter.passed_through();
  summary.force_channels = converter.force_channels();

  const std::size_t rows = strain.rows();
  const std::size_t cap = std::min(options.block_rows, std::max<std::size_t>(rows, 1));
  acq::Block in_block, out_block;

  if (options.zero_from_s) {
    ZeroOffsetAccumulator zero(converter, options.zero_from_s->first, options.zero_from_s->second);
    bool more = true;
    for (std::size_t first = 0; more && first < rows; first += cap) {
      load_rows(strain, first, std::min(cap, rows - first), cap, in_block);
      more = zero.add(in_block);
    }
    if (rows > 0) {  // an empty record is refused below, naming the real problem
      converter.set_offsets(zero.offsets());
      summary.zeroed_from_record = true;
    }
  }
  summary.offsets = converter.offsets();
  if (rows == 0) {
    throw_input_error({source, 0, acq::kTimeChannel},
                      "expected at least one row of samples to convert, got a header and no rows");
  }

  out.record.header = converter.output_header();
  out.record.columns.resize(out.record.header.channels.size());
  for (auto& column : out.record.columns) column.reserve(rows);
  for (std::size_t first = 0; first < rows; first += cap) {
    load_rows(strain, first, std::min(cap, rows - first), cap, in_block);
    converter.convert(in_block, out_block);
    for (std::size_t c = 0; c < out.record.columns.size(); ++c) {
      const auto x = out_block.column(c);
      out.record.columns[c].insert(out.record.columns[c].end(), x.begin(), x.end());
    }
  }
  summary.rows = rows;
  summary.t_begin_s = strain.columns[0].front();
  summary.t_end_s = strain.columns[0].back();
  return out;
}

}  // namespace railval::calibration
