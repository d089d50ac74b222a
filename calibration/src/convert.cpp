#include "railval/calibration/convert.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <memory>
#include <stdexcept>
#include <tuple>

#include "railval/acquisition/atomic_output.hpp"
#include "railval/acquisition/channel_names.hpp"
#include "railval/acquisition/input_error.hpp"
#include "railval/acquisition/input_files.hpp"
#include "railval/acquisition/progress.hpp"
#include "railval/acquisition/record_io.hpp"

namespace railval::calibration {
namespace {

// S^-1 and eps0 of one matrix, as plain numbers for the inner loop.
struct Inverse {
  double angle_deg = 0.0;  // normalised [0, 360); unused for angle-independent pairs
  double i00 = 0.0, i01 = 0.0, i10 = 0.0, i11 = 0.0;  // [kN / strain unit]
  double eps_P0 = 0.0, eps_Q0 = 0.0;                  // [strain unit]
};

// One bridge pair of the record and the matrices that convert it.
struct BridgePair {
  int wheelset = 0;
  char side = 'L';
  std::string group;
  std::optional<std::size_t> in_P, in_Q;  // input columns
  std::optional<std::size_t> in_angle;    // W<n>.angle_deg column, angle-dependent only
  std::vector<Inverse> inverses;          // one, or one per calibrated angle (sorted)
  std::size_t out_P = 0, out_Q = 0;       // output columns
};

double circular_distance_deg(double a, double b) {
  double d = std::fmod(std::abs(a - b), 360.0);
  return d > 180.0 ? 360.0 - d : d;
}

const Inverse& nearest(const std::vector<Inverse>& inverses, double angle_deg) {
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

std::string ConvertSummary::brief() const {
  std::string s = fmt::format(
      "converted {} rows (t {} .. {} s): {} force channels, {} channels "
      "passed through",
      rows, t_begin_s, t_end_s, force_channels.size(), passed_through.size());
  if (zeroed_from_record) {
    s += "; offsets re-zeroed from the record:";
    for (const auto& o : offsets) {
      s += fmt::format("\n  {} {:.6g}, {} {:.6g} {} ({} samples)", o.channel_P, o.eps_P0,
                       o.channel_Q, o.eps_Q0, strain_unit, o.samples);
    }
  } else {
    s += "; offsets from the calibration";
  }
  return s + "\n";
}

ConvertSummary convert_record(const std::filesystem::path& in, const Calibration& cal,
                              const ConvertOptions& options, const std::filesystem::path& out) {
  namespace acq = railval::acquisition;
  if (options.block_rows == 0)
    throw std::invalid_argument("convert_record: block_rows must be > 0");
  const std::string file = in.string();
  acq::refuse_overwriting_inputs(out, {in});
  if (options.zero_from_s && !(options.zero_from_s->first <= options.zero_from_s->second)) {
    throw_input_error({"command line", 0, "--zero-from"},
                      fmt::format("expected T0 <= T1, got {}:{}", options.zero_from_s->first,
                                  options.zero_from_s->second));
  }
  acq::ReadOptions read_options;
  read_options.strain_unit = options.strain_unit;
  read_options.block_rows = options.block_rows;
  std::unique_ptr<acq::RecordReader> reader = acq::open_record(in, read_options);
  const acq::RecordHeader& header = reader->header();
  const std::int64_t header_row = reader->header_row();  // for messages about channels

  // --- Sort the record's channels into bridge pairs and pass-through.
  std::map<std::tuple<int, char, std::string>, BridgePair> pairs;
  std::vector<std::size_t> pass;  // input columns copied to the output, in order
  for (std::size_t c = 1; c < header.channels.size(); ++c) {
    const std::string& name = header.channels[c].name;
    if (!acq::is_strain_channel(name)) {
      pass.push_back(c);
      continue;
    }
    if (options.keep_strain) pass.push_back(c);
    const auto wc = acq::parse_wheel_channel(name);
    BridgePair& p = pairs[{wc->wheelset, wc->side, wc->group}];
    p.wheelset = wc->wheelset;
    p.side = wc->side;
    p.group = wc->group;
    (wc->quantity == "eps_P" ? p.in_P : p.in_Q) = c;
  }
  if (pairs.empty()) {
    throw_input_error({file, header_row, {}},
                      "expected strain channels W<n>.<L|R>.eps_P and .eps_Q, got none");
  }
  const BridgePair& first_pair = pairs.begin()->second;
  const std::string& first_strain =
      header.channels[first_pair.in_P ? *first_pair.in_P : *first_pair.in_Q].name;
  if (header.strain_unit != cal.strain_unit) {
    throw_input_error({file, header_row, first_strain},
                      fmt::format("unit mismatch: expected strain unit '{}' (the calibration's), "
                                  "got '{}'",
                                  cal.strain_unit, header.strain_unit));
  }

  // --- Match every pair with its matrices.
  acq::RecordHeader out_header;
  out_header.channels.push_back(header.channels[0]);
  for (const std::size_t c : pass) out_header.channels.push_back(header.channels[c]);
  out_header.running_direction = header.running_direction;
  out_header.attributes = header.attributes;
  out_header.strain_unit = options.keep_strain ? header.strain_unit : std::string();

  ConvertSummary summary;
  summary.strain_unit = header.strain_unit;
  for (const std::size_t c : pass) summary.passed_through.push_back(header.channels[c].name);
  std::vector<BridgePair*> order;
  for (auto& [key, p] : pairs) {
    const std::string name_P = acq::wheel_channel_name(p.wheelset, p.side, "eps_P", p.group);
    const std::string name_Q = acq::wheel_channel_name(p.wheelset, p.side, "eps_Q", p.group);
    if (!p.in_P || !p.in_Q) {
      throw_input_error({file, header_row, p.in_P ? name_Q : name_P},
                        fmt::format("missing channel: expected {} beside {}",
                                    p.in_P ? name_Q : name_P, p.in_P ? name_P : name_Q));
    }
    for (const auto& m : cal.matrices) {
      if (m.wheelset != p.wheelset || m.side != p.side || m.group != p.group) continue;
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
        const std::string angle = fmt::format("W{}.angle_deg", p.wheelset);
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
                      acq::wheel_id(p.wheelset, p.side), p.group.empty() ? "" : " group " + p.group,
                      calibrated_list(cal)));
    }
    for (const char* q : {"P_kN", "Q_kN"}) {
      const std::string force = acq::wheel_channel_name(p.wheelset, p.side, q, p.group);
      if (header.has(force)) {
        throw_input_error({file, header_row, force},
                          "expected no force channel in a strain record (it would be "
                          "overwritten), got " +
                              force);
      }
      (q[0] == 'P' ? p.out_P : p.out_Q) = out_header.channels.size();
      out_header.channels.push_back({force, "kN"});
      summary.force_channels.push_back(force);
    }
    BridgeOffsets o;
    o.channel_P = name_P;
    o.channel_Q = name_Q;
    o.eps_P0 = p.inverses.front().eps_P0;
    o.eps_Q0 = p.inverses.front().eps_Q0;
    summary.offsets.push_back(o);
    order.push_back(&p);
  }

  acq::Block block;  // allocated by the first read, reused after
  const bool show = options.progress && acq::Progress::stderr_is_terminal();

  // --- Pass 1 (optional): mean strain of each bridge over the unloaded stretch.
  if (options.zero_from_s) {
    const auto [t0, t1] = *options.zero_from_s;
    std::vector<double> sum_P(order.size(), 0.0), sum_Q(order.size(), 0.0);
    std::uint64_t count = 0;
    acq::Progress progress("zeroing", show);
    auto zero_reader = acq::open_record(in, read_options);
    double t_first = std::numeric_limits<double>::quiet_NaN(), t_last = t_first;
    bool past = false;
    while (!past && zero_reader->read(block) > 0) {
      const auto t = block.column(0);
      if (std::isnan(t_first)) t_first = t.front();
      t_last = t.back();
      // time_s is strictly increasing (checked by the reader): find the rows in [t0, t1].
      const auto lo =
          static_cast<std::size_t>(std::lower_bound(t.begin(), t.end(), t0) - t.begin());
      const auto hi =
          static_cast<std::size_t>(std::upper_bound(t.begin(), t.end(), t1) - t.begin());
      past = hi < t.size();
      if (hi > lo) {
        for (std::size_t k = 0; k < order.size(); ++k) {
          const auto eP = block.column(*order[k]->in_P);
          const auto eQ = block.column(*order[k]->in_Q);
          double sP = 0.0, sQ = 0.0;  // per-block partial sums limit rounding growth
          for (std::size_t i = lo; i < hi; ++i) {
            sP += eP[i];
            sQ += eQ[i];
          }
          sum_P[k] += sP;
          sum_Q[k] += sQ;
        }
        count += hi - lo;
      }
      if (show) progress.update(zero_reader->progress(), fmt::format("{:.1f} s of record", t_last));
    }
    progress.finish();
    if (count == 0) {
      throw_input_error({file, 0, acq::kTimeChannel},
                        fmt::format("expected samples in the --zero-from interval [{}, {}] s, got "
                                    "none (record spans {} .. {} s)",
                                    t0, t1, t_first, t_last));
    }
    for (std::size_t k = 0; k < order.size(); ++k) {
      const double e0P = sum_P[k] / static_cast<double>(count);
      const double e0Q = sum_Q[k] / static_cast<double>(count);
      for (Inverse& x : order[k]->inverses) {
        x.eps_P0 = e0P;
        x.eps_Q0 = e0Q;
      }
      summary.offsets[k].eps_P0 = e0P;
      summary.offsets[k].eps_Q0 = e0Q;
      summary.offsets[k].samples = count;
    }
    summary.zeroed_from_record = true;
  }

  // --- Pass 2: convert block by block into one reused output block.
  auto writer = acq::create_record(out, out_header);
  acq::Block out_block(out_header.channels.size(), options.block_rows);
  acq::Progress progress("converting", show);
  bool first = true;
  while (true) {
    const std::size_t n = reader->read(block);
    if (n == 0) break;
    if (n > out_block.capacity()) out_block.reset(out_header.channels.size(), n);
    const auto t = block.column(0);
    if (first) summary.t_begin_s = t.front();
    first = false;
    summary.t_end_s = t.back();
    std::copy(t.begin(), t.end(), out_block.column_storage(0));
    for (std::size_t j = 0; j < pass.size(); ++j) {
      const auto src = block.column(pass[j]);
      std::copy(src.begin(), src.end(), out_block.column_storage(j + 1));
    }
    for (const BridgePair* p : order) {
      const double* eP = block.column(*p->in_P).data();
      const double* eQ = block.column(*p->in_Q).data();
      double* P = out_block.column_storage(p->out_P);
      double* Q = out_block.column_storage(p->out_Q);
      if (!p->in_angle) {
        const Inverse& x = p->inverses.front();
        for (std::size_t i = 0; i < n; ++i) {
          const double dP = eP[i] - x.eps_P0;
          const double dQ = eQ[i] - x.eps_Q0;
          P[i] = x.i00 * dP + x.i01 * dQ;  // F = S^-1 (eps - eps0), not its transpose
          Q[i] = x.i10 * dP + x.i11 * dQ;
        }
      } else {
        const double* angle = block.column(*p->in_angle).data();
        for (std::size_t i = 0; i < n; ++i) {
          const Inverse& x = nearest(p->inverses, angle[i]);
          const double dP = eP[i] - x.eps_P0;
          const double dQ = eQ[i] - x.eps_Q0;
          P[i] = x.i00 * dP + x.i01 * dQ;
          Q[i] = x.i10 * dP + x.i11 * dQ;
        }
      }
    }
    out_block.set_rows(n);
    writer->write(out_block);
    summary.rows += n;
    if (show) {  // formatting allocates: only when drawn
      progress.update(reader->progress(), fmt::format("{:.1f} s of record", summary.t_end_s));
    }
  }
  progress.finish();
  // A header without rows is a valid empty record, but no conversion: an
  // empty force file would pass for a result (the writer removes its
  // temporary file).
  if (summary.rows == 0) {
    throw_input_error({file, 0, acq::kTimeChannel},
                      "expected at least one row of samples to convert, got a header and no rows");
  }
  writer->commit();
  return summary;
}

}  // namespace railval::calibration
