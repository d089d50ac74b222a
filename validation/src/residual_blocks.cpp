#include "railval/validation/residual_blocks.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>
#include <stdexcept>
#include <type_traits>

#include "railval/acquisition/channel_names.hpp"
#include "railval/acquisition/input_error.hpp"
#include "railval/assessment/filters.hpp"
#include "railval/validation/signal_metrics.hpp"
#include "railval/validation/vehicle_record.hpp"

namespace railval::validation {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr int kLowpassOrder = 4;  // Butterworth order of the time-history low-pass
// A grid finer than this is a wrong step (1e8 doubles = 800 MB per channel).
constexpr std::size_t kMaxGridPoints = 100'000'000;
// A theory band power below the test's by more than this is taken at this
// level [dB]: a theory with no power in a band (a constant channel) gives a
// large finite residual, -120 dB / sigma_dB, instead of -inf, so a fit moves
// away from it rather than failing.
constexpr double kTheoryPowerFloor_dB = -120.0;

bool finite_positive(double x) { return x > 0 && std::isfinite(x); }

std::string range(double a, double b) { return fmt::format("[{}, {}]", a, b); }

// Empty when the time base t is uniform within `tolerance` (relative to the
// mean step) over rows [lo, hi]; sets fs [Hz]. Else what is wrong.
std::string uniform_rate(const std::vector<double>& t, std::size_t lo, std::size_t hi,
                         double tolerance, double& fs_Hz) {
  if (hi <= lo) return fmt::format("expected at least 2 samples of time_s, got {}", hi + 1 - lo);
  const double dt = (t[hi] - t[lo]) / static_cast<double>(hi - lo);
  if (!finite_positive(dt))
    return fmt::format("expected an increasing time base, got a mean step of {} s", dt);
  for (std::size_t i = lo + 1; i <= hi; ++i) {
    const double step = t[i] - t[i - 1];
    if (!(std::abs(step - dt) <= tolerance * dt))
      return fmt::format(
          "expected a uniform time step of {} s (within {} %) for filtering and "
          "spectra, got {} s at sample {} (time {} s)",
          dt, 100 * tolerance, step, i, t[i]);
  }
  fs_Hz = 1.0 / dt;
  return {};
}

// The rows [lo, hi] of a record's abscissa x that cover [a, b]: x[lo] <= a,
// x[hi] >= b, x strictly increasing on [lo, hi]. Empty when found, else why.
std::string stretch(const std::vector<double>& x, double a, double b, std::size_t& lo,
                    std::size_t& hi, std::string_view unit) {
  if (x.size() < 2) return fmt::format("expected at least 2 samples, got {}", x.size());
  std::size_t k = 0;
  while (k < x.size() && !(x[k] >= a)) ++k;
  if (k == x.size())
    return fmt::format("does not reach the grid's start {} {}: it ends at {} {} ({:.6g} {} short)",
                       a, unit, x.back(), unit, a - x.back(), unit);
  if (x[k] > a) {
    if (k == 0)
      return fmt::format("starts {:.6g} {} after the grid's start (expected <= {} {}, got {} {})",
                         x[0] - a, unit, a, unit, x[0], unit);
    lo = k - 1;
  } else {
    while (k + 1 < x.size() && x[k + 1] == a) ++k;  // a standing start: the last sample at a
    lo = k;
  }
  std::size_t m = lo;
  while (m < x.size() && !(x[m] >= b)) ++m;
  if (m == x.size())
    return fmt::format("ends {:.6g} {} before the grid's end (expected >= {} {}, got {} {})",
                       b - x.back(), unit, b, unit, x.back(), unit);
  hi = std::max(m, lo + 1);
  for (std::size_t i = lo + 1; i <= hi; ++i)
    if (!(x[i] > x[i - 1]))
      return fmt::format(
          "expected a strictly increasing abscissa over the grid, got {} {} after "
          "{} {} at row {}",
          x[i], unit, x[i - 1], unit, i);
  return {};
}

// Linear interpolation of y(x) at g_i + shift, x strictly increasing on
// [lo, hi] and covering the points. (1-t) y0 + t y1 returns a sample exactly
// where a point meets it, so identical records give identical values.
void interpolate(const std::vector<double>& x, const std::vector<double>& y, std::size_t lo,
                 std::size_t hi, const std::vector<double>& g, double shift,
                 std::vector<double>& out) {
  out.resize(g.size());
  std::size_t j = lo;
  for (std::size_t i = 0; i < g.size(); ++i) {
    const double p = g[i] + shift;
    while (j + 1 < hi && x[j + 1] <= p) ++j;
    const double t = std::clamp((p - x[j]) / (x[j + 1] - x[j]), 0.0, 1.0);
    out[i] = (1 - t) * y[j] + t * y[j + 1];
  }
}

void remove_mean(std::vector<double>& v) {
  double sum = 0;
  for (double x : v) sum += x;
  const double mean = sum / static_cast<double>(v.size());
  for (double& x : v) x -= mean;
}

// Sum of psd_k df over the bins with f_low <= f_k < f_high [unit^2].
double half_open_band_power(const Spectrum& s, double f_low, double f_high, std::size_t& bins) {
  double sum = 0;
  bins = 0;
  for (std::size_t k = 0; k < s.frequency_Hz.size(); ++k) {
    if (s.frequency_Hz[k] >= f_low && s.frequency_Hz[k] < f_high) {
      sum += s.psd[k];
      ++bins;
    }
  }
  return sum * s.resolution_Hz;
}

// Governing value of `index` in `section` ("all": every row), over every
// item or only `item` (non-empty); NaN when the assessment gives none.
double governing(const assessment::AssessmentResult& r, const IndexBlock& b) {
  double best = kNaN;
  for (const assessment::IndexRow& row : r.rows) {
    if (row.index != b.index || !(b.section == "all" || row.section == b.section)) continue;
    if (!b.item.empty() && row.item != b.item) continue;
    if (std::isfinite(row.value) && !(row.value <= best)) best = row.value;
  }
  return best;
}

std::string unit_of(const assessment::AssessmentResult& r, const IndexBlock& b) {
  for (const assessment::IndexRow& row : r.rows)
    if (row.index == b.index) return row.unit;
  return "-";
}

std::string indices_given(const assessment::AssessmentResult& r) {
  std::vector<std::string> seen;
  for (const assessment::IndexRow& row : r.rows) {
    if (!std::isfinite(row.value)) continue;
    const std::string key = row.index + "/" + (row.item.empty() ? "" : row.item) +
                            (row.section.empty() ? "" : "/" + row.section);
    if (std::find(seen.begin(), seen.end(), key) == seen.end()) seen.push_back(key);
  }
  return seen.empty() ? "none" : fmt::format("{}", fmt::join(seen, ", "));
}

std::string block_name(const ResidualBlock& b) {
  return std::visit(
      [](const auto& x) -> std::string {
        using T = std::decay_t<decltype(x)>;
        if constexpr (std::is_same_v<T, TimeHistoryBlock>) return "time_history";
        if constexpr (std::is_same_v<T, SpectrumBlock>) return "spectrum";
        return "index";
      },
      b);
}

// What a block is about, for messages: its channels, channel or index.
std::string block_subject(const ResidualBlock& b) {
  if (const auto* t = std::get_if<TimeHistoryBlock>(&b))
    return fmt::format("{}", fmt::join(t->channels, ","));
  if (const auto* s = std::get_if<SpectrumBlock>(&b)) return s->channel;
  return std::get<IndexBlock>(b).index;
}

// A channel's values ready to resample: the column itself, or its zero-phase
// low-pass on the record's own time base.
class ChannelValues {
 public:
  // On a problem returns false with `why` set (the caller throws its kind).
  bool prepare(const acquisition::Record& r, const std::string& channel, double lowpass_Hz,
               double tolerance, std::string& why) {
    if (!r.header.has(channel)) {
      why = "expected the channel in the record, not found";
      return false;
    }
    const std::vector<double>& raw = r.column(channel);
    values_ = &raw;
    if (lowpass_Hz <= 0) return true;
    for (std::size_t i = 0; i < raw.size(); ++i)
      if (!std::isfinite(raw[i])) {
        why = fmt::format(
            "expected finite values to low-pass (a filter spreads a NaN), got {} at "
            "row {}",
            raw[i], i);
        return false;
      }
    const std::vector<double>& t = r.column(acquisition::kTimeChannel);
    double fs = 0;
    why = uniform_rate(t, 0, t.size() - 1, tolerance, fs);
    if (!why.empty()) return false;
    if (!(lowpass_Hz < fs / 2)) {
      why = fmt::format("lowpass_Hz: expected below the Nyquist frequency {} Hz, got {} Hz", fs / 2,
                        lowpass_Hz);
      return false;
    }
    filtered_ =
        assessment::filtfilt(assessment::butterworth_lowpass(kLowpassOrder, lowpass_Hz, fs), raw);
    values_ = &filtered_;
    return true;
  }
  const std::vector<double>& values() const { return *values_; }

 private:
  const std::vector<double>* values_ = nullptr;
  std::vector<double> filtered_;
};

// First non-finite value of y on [lo, hi], as a message; empty when none.
std::string non_finite(const std::vector<double>& y, std::size_t lo, std::size_t hi) {
  for (std::size_t i = lo; i <= hi; ++i)
    if (!std::isfinite(y[i]))
      return fmt::format("expected finite values over the grid, got {} at row {}", y[i], i);
  return {};
}

// The test or the theory resampled onto one time-history block's grid. `fail`
// receives (channel, message) and throws.
template <class Fail>
void resample(const acquisition::Record& r, const TimeHistoryBlock& b, const std::string& channel,
              const std::vector<double>& grid, double shift, double tolerance,
              std::vector<double>& out, Fail&& fail) {
  if (!r.header.has(b.abscissa)) fail(b.abscissa, "expected the abscissa channel, not found");
  ChannelValues v;
  std::string why;
  if (!v.prepare(r, channel, b.lowpass_Hz, tolerance, why)) fail(channel, why);
  const std::vector<double>& x = r.column(b.abscissa);
  const std::string unit = r.header.channels[*r.header.find(b.abscissa)].unit;
  std::size_t lo = 0, hi = 0;
  why = stretch(x, grid.front() + shift, grid.back() + shift, lo, hi, unit);
  if (!why.empty()) fail(b.abscissa, fmt::format("for channel {}: {}", channel, why));
  why = non_finite(v.values(), lo, hi);
  if (!why.empty()) fail(channel, why);
  interpolate(x, v.values(), lo, hi, grid, shift, out);
  if (b.remove_mean) remove_mean(out);
}

// Rows of time t within [a, b] (tolerance eps [s]); false when none.
bool time_rows(const std::vector<double>& t, double a, double b, double eps, std::size_t& lo,
               std::size_t& hi) {
  lo = 0;
  while (lo < t.size() && !(t[lo] >= a - eps)) ++lo;
  hi = lo;
  while (hi + 1 < t.size() && t[hi + 1] <= b + eps) ++hi;
  return lo < t.size() && t[hi] <= b + eps;
}

}  // namespace

std::string TimeHistoryBlock::validate() const {
  if (channels.empty()) return "channels: expected at least one channel, got none";
  for (const std::string& c : channels)
    if (c.empty()) return "channels: expected channel names, got an empty one";
  if (abscissa.empty()) return "abscissa: expected a channel name (distance_m, time_s), got none";
  if (!(step > 0) || !std::isfinite(step))
    return fmt::format("step: expected a finite grid step > 0, got {}", step);
  if (std::isnan(from) || std::isnan(to) || !(from < to))
    return fmt::format("from, to: expected from < to, got {}", range(from, to));
  if (!(lowpass_Hz >= 0) || !std::isfinite(lowpass_Hz))
    return fmt::format("lowpass_Hz: expected a finite frequency >= 0 (0: none), got {}",
                       lowpass_Hz);
  if (!finite_positive(sigma))
    return fmt::format("sigma: expected a finite number > 0, got {}", sigma);
  if (!(max_shift >= 0) || !std::isfinite(max_shift))
    return fmt::format("max_shift: expected a finite number >= 0, got {}", max_shift);
  return {};
}

std::string SpectrumBlock::validate() const {
  if (channel.empty()) return "channel: expected a channel name, got none";
  if (bands_Hz.empty()) return "bands_Hz: expected at least one band, got none";
  for (const auto& [f1, f2] : bands_Hz)
    if (!(f1 > 0) || !(f2 > f1) || !std::isfinite(f2))
      return fmt::format("bands_Hz: expected 0 < f_low < f_high, got {}", range(f1, f2));
  if (std::isnan(from_s) || std::isnan(to_s) || !(from_s < to_s))
    return fmt::format("from_s, to_s: expected from_s < to_s, got {}", range(from_s, to_s));
  if (std::string w = welch.validate(); !w.empty()) return "welch." + w;
  if (!finite_positive(sigma_dB))
    return fmt::format("sigma_dB: expected a finite number > 0, got {}", sigma_dB);
  return {};
}

std::string IndexBlock::validate() const {
  if (std::find(std::begin(kIndexNames), std::end(kIndexNames), index) == std::end(kIndexNames))
    return fmt::format("index: expected one of {}, got \"{}\"", fmt::join(kIndexNames, ", "),
                       index);
  if (section.empty()) return "section: expected a section label or \"all\", got none";
  if (statistic != "maximum")
    return fmt::format("statistic: expected \"maximum\" (the governing value), got \"{}\"",
                       statistic);
  if (!finite_positive(sigma))
    return fmt::format("sigma: expected a finite number > 0, got {}", sigma);
  return {};
}

RecordResiduals::RecordResiduals(const acquisition::Record& test, std::vector<ResidualBlock> blocks,
                                 ResidualContext context, std::string source)
    : spec_(std::move(blocks)), context_(std::move(context)), source_(std::move(source)) {
  const double tolerance = context_.assess.time_step_tolerance;
  if (!test.header.has(acquisition::kTimeChannel))
    throw_input_error({.file = source_, .channel = acquisition::kTimeChannel},
                      "expected the time base, not found");
  const std::vector<double>& time = test.column(acquisition::kTimeChannel);
  if (time.size() < 2)
    throw_input_error({.file = source_, .channel = acquisition::kTimeChannel},
                      fmt::format("expected at least 2 samples, got {}", time.size()));

  std::optional<assessment::AssessmentResult> assessed;  // the test, once, if an index block asks
  shift_.assign(spec_.size(), 0.0);
  for (std::size_t k = 0; k < spec_.size(); ++k) {
    const std::string kind = block_name(spec_[k]);
    const auto fail = [&](std::string_view channel, std::string_view what) {
      throw_input_error({.file = source_, .channel = channel},
                        fmt::format("residual block {} ({}): {}", k + 1, kind, what));
    };
    offset_.push_back(size_);
    if (std::string why = std::visit([](const auto& b) { return b.validate(); }, spec_[k]);
        !why.empty())
      fail(block_subject(spec_[k]), why);

    if (const auto* b = std::get_if<TimeHistoryBlock>(&spec_[k])) {
      if (!test.header.has(b->abscissa))
        fail(b->abscissa, "expected the abscissa channel, not found");
      const std::vector<double>& x = test.column(b->abscissa);
      const std::string unit = test.header.channels[*test.header.find(b->abscissa)].unit;
      const double start = std::max(b->from, x.front());
      const double end = std::min(b->to, x.back());
      const double points = std::floor((end - start) / b->step * (1 + 1e-12)) + 1;
      if (!(points >= 2))
        fail(b->abscissa,
             fmt::format("window {} clipped to the test's {} is {}: expected at least 2 grid "
                         "points of step {} {}, got {}",
                         range(b->from, b->to), range(x.front(), x.back()), range(start, end),
                         b->step, unit, std::max(points, 0.0)));
      if (points > static_cast<double>(kMaxGridPoints))
        fail(b->abscissa, fmt::format("expected at most {} grid points, got {} (step {} {})",
                                      kMaxGridPoints, points, b->step, unit));
      TimeHistoryData d;
      d.grid.resize(static_cast<std::size_t>(points));
      for (std::size_t i = 0; i < d.grid.size(); ++i)
        d.grid[i] = start + static_cast<double>(i) * b->step;
      d.grid.back() = std::min(d.grid.back(), end);  // rounding of the last whole step
      for (const std::string& c : b->channels) {
        d.values.emplace_back();
        resample(test, *b, c, d.grid, 0.0, tolerance, d.values.back(), fail);
        const std::string cunit = test.header.channels[*test.header.find(c)].unit;
        info_.push_back({"time_history " + c, kind, size_, d.grid.size(), cunit, k, b->sigma});
        size_ += d.grid.size();
      }
      data_.emplace_back(std::move(d));
    } else if (const auto* s = std::get_if<SpectrumBlock>(&spec_[k])) {
      if (!test.header.has(s->channel))
        fail(s->channel, "expected the channel in the record, not found");
      SpectrumData d;
      std::size_t lo = 0, hi = 0;
      if (!time_rows(time, s->from_s, s->to_s, 0.0, lo, hi) || hi <= lo)
        fail(
            acquisition::kTimeChannel,
            fmt::format("expected at least 2 samples in the time window {} s, the test covers {} s",
                        range(s->from_s, s->to_s), range(time.front(), time.back())));
      double fs = 0;
      if (std::string why = uniform_rate(time, lo, hi, tolerance, fs); !why.empty())
        fail(acquisition::kTimeChannel, why);
      const std::vector<double>& y = test.column(s->channel);
      if (std::string why = non_finite(y, lo, hi); !why.empty()) fail(s->channel, why);
      d.start_s = time[lo];
      d.end_s = time[hi];
      Spectrum psd;
      try {
        psd = welch_psd(std::span(y).subspan(lo, hi - lo + 1), fs, s->welch, s->channel);
      } catch (const std::invalid_argument& e) {
        fail(s->channel, fmt::format("time window {} s: {}", range(d.start_s, d.end_s), e.what()));
      }
      for (const auto& [f1, f2] : s->bands_Hz) {
        if (!(f2 <= fs / 2))
          fail(s->channel, fmt::format("band {} Hz: expected within (0, {}] Hz (Nyquist), got "
                                       "f_high {} Hz",
                                       range(f1, f2), fs / 2, f2));
        std::size_t bins = 0;
        const double p = half_open_band_power(psd, f1, f2, bins);
        if (bins == 0)
          fail(s->channel, fmt::format("band {} Hz: expected at least one PSD bin (resolution {} "
                                       "Hz), got none",
                                       range(f1, f2), psd.resolution_Hz));
        if (!(p > 0))
          fail(s->channel,
               fmt::format("band {} Hz: expected test power > 0 (a dB residual), got {}",
                           range(f1, f2), p));
        d.test_dB.push_back(10 * std::log10(p));
      }
      info_.push_back(
          {"spectrum " + s->channel, kind, size_, s->bands_Hz.size(), "dB", k, s->sigma_dB});
      size_ += s->bands_Hz.size();
      data_.emplace_back(std::move(d));
    } else {
      const auto& b = std::get<IndexBlock>(spec_[k]);
      if (b.section != "all" &&
          std::none_of(context_.sections.begin(), context_.sections.end(),
                       [&](const assessment::Section& x) { return x.label == b.section; }))
        fail(b.index, fmt::format("section: expected \"all\" or a section label of the context "
                                  "({} sections), got \"{}\"",
                                  context_.sections.size(), b.section));
      if (!assessed) {
        assessment::AssessOptions o = context_.assess;
        if (o.static_axle_load_kN == 0) {
          const auto pst = record_static_axle_load_kN(test.header);
          if (!pst)
            fail("static_axle_load_kN",
                 "expected a static axle load in the context or the test record's attributes, got "
                 "none");
          o.static_axle_load_kN = *pst;
        }
        test_axle_load_kN_ = o.static_axle_load_kN;
        assessed = assessment::assess_record(test, o, context_.sections, source_);
      }
      IndexData d;
      d.test = governing(*assessed, b);
      d.unit = unit_of(*assessed, b);
      if (!std::isfinite(d.test))
        fail(b.index, fmt::format("expected a governing value of {} in section {}{} from the "
                                  "test's assessment, got none (it gives {})",
                                  b.index, b.section, b.item.empty() ? "" : " for item " + b.item,
                                  indices_given(*assessed)));
      info_.push_back(
          {fmt::format("index {} {}{}", b.index, b.section, b.item.empty() ? "" : " " + b.item),
           kind, size_, 1, d.unit, k, b.sigma});
      size_ += 1;
      data_.emplace_back(std::move(d));
    }
  }
}

std::vector<double> RecordResiduals::grid(std::size_t block) const {
  if (block >= data_.size()) throw std::out_of_range(fmt::format("no residual block {}", block));
  if (const auto* d = std::get_if<TimeHistoryData>(&data_[block])) return d->grid;
  return {};
}

std::vector<double> RecordResiduals::estimate_alignment(const acquisition::Record& theory,
                                                        std::string_view theory_name) {
  std::vector<double> shifts(spec_.size(), 0.0);
  for (std::size_t k = 0; k < spec_.size(); ++k) {
    const auto* b = std::get_if<TimeHistoryBlock>(&spec_[k]);
    if (!b || b->max_shift == 0) continue;
    const auto& d = std::get<TimeHistoryData>(data_[k]);
    const auto fail = [&](std::string_view channel, std::string_view what) {
      throw std::invalid_argument(
          fmt::format("{}: residual block {} (time_history), channel {}: {}", theory_name, k + 1,
                      channel, what));
    };
    double weighted = 0, weights = 0;
    std::vector<std::string> why;
    std::vector<double> th;
    for (std::size_t c = 0; c < b->channels.size(); ++c) {
      resample(theory, *b, b->channels[c], d.grid, 0.0, context_.assess.time_step_tolerance, th,
               fail);
      const ShiftEstimate e = estimate_shift(d.values[c], th, b->step, b->max_shift);
      if (e.ok && !e.at_limit && e.correlation > 0) {
        weighted += e.correlation * e.shift;
        weights += e.correlation;
      } else {
        why.push_back(
            fmt::format("{}: {}", b->channels[c],
                        e.ok ? (e.at_limit ? fmt::format("peak at the limit ±{}", b->max_shift)
                                           : fmt::format("correlation {} <= 0", e.correlation))
                             : e.message));
      }
    }
    if (!(weights > 0))
      fail(fmt::format("{}", fmt::join(b->channels, ", ")),
           fmt::format("expected a shift within ±{} from at least one channel, got none ({})",
                       b->max_shift, fmt::join(why, "; ")));
    shifts[k] = weighted / weights;
  }
  set_alignment(shifts);
  return shifts;
}

void RecordResiduals::set_alignment(std::vector<double> shifts) {
  if (shifts.size() != spec_.size())
    throw std::invalid_argument(
        fmt::format("alignment: expected one shift per residual block ({}), "
                    "got {}",
                    spec_.size(), shifts.size()));
  for (std::size_t k = 0; k < spec_.size(); ++k) {
    const auto* b = std::get_if<TimeHistoryBlock>(&spec_[k]);
    const double limit = b ? b->max_shift : 0.0;
    if (!(std::abs(shifts[k]) <= limit))
      throw std::invalid_argument(
          fmt::format("alignment: residual block {}: expected a shift within "
                      "±{} (max_shift), got {}",
                      k + 1, limit, shifts[k]));
  }
  shift_ = std::move(shifts);
}

void RecordResiduals::evaluate(const acquisition::Record& theory, std::span<double> out,
                               std::string_view theory_name) const {
  if (out.size() != size_)
    throw std::invalid_argument(
        fmt::format("residuals: expected an output of {} values, got {}", size_, out.size()));
  const double tolerance = context_.assess.time_step_tolerance;
  std::optional<assessment::AssessmentResult> assessed;
  std::vector<double> th;
  for (std::size_t k = 0; k < spec_.size(); ++k) {
    const std::string kind = block_name(spec_[k]);
    const auto fail = [&](std::string_view channel, std::string_view what) {
      throw std::invalid_argument(fmt::format("{}: residual block {} ({}), channel {}: {}",
                                              theory_name, k + 1, kind, channel, what));
    };
    double* r = out.data() + offset_[k];
    if (const auto* b = std::get_if<TimeHistoryBlock>(&spec_[k])) {
      const auto& d = std::get<TimeHistoryData>(data_[k]);
      for (std::size_t c = 0; c < b->channels.size(); ++c) {
        resample(theory, *b, b->channels[c], d.grid, shift_[k], tolerance, th, fail);
        for (std::size_t i = 0; i < th.size(); ++i) *r++ = (th[i] - d.values[c][i]) / b->sigma;
      }
    } else if (const auto* s = std::get_if<SpectrumBlock>(&spec_[k])) {
      const auto& d = std::get<SpectrumData>(data_[k]);
      if (!theory.header.has(s->channel)) fail(s->channel, "expected the channel, not found");
      if (!theory.header.has(acquisition::kTimeChannel))
        fail(acquisition::kTimeChannel, "expected the time base, not found");
      const std::vector<double>& t = theory.column(acquisition::kTimeChannel);
      const std::vector<double>& y = theory.column(s->channel);
      if (t.size() < 2) fail(acquisition::kTimeChannel, "expected at least 2 samples");
      // The test's window, on the theory's own samples: those within half a
      // theory step of it, so an equal time base takes the same rows.
      const double half = 0.5 * (t.back() - t.front()) / static_cast<double>(t.size() - 1);
      if (t.front() > d.start_s + half || t.back() < d.end_s - half)
        fail(acquisition::kTimeChannel,
             fmt::format(
                 "expected the test's time window {} s, the theory covers {} s ({:.6g} s short)",
                 range(d.start_s, d.end_s), range(t.front(), t.back()),
                 std::max(t.front() - d.start_s, d.end_s - t.back())));
      std::size_t lo = 0, hi = 0;
      time_rows(t, d.start_s, d.end_s, half * (1 - 1e-9), lo, hi);
      double fs = 0;
      if (std::string why = uniform_rate(t, lo, hi, tolerance, fs); !why.empty())
        fail(acquisition::kTimeChannel, why);
      if (std::string why = non_finite(y, lo, hi); !why.empty()) fail(s->channel, why);
      Spectrum psd;
      try {
        psd = welch_psd(std::span(y).subspan(lo, hi - lo + 1), fs, s->welch, s->channel);
      } catch (const std::invalid_argument& e) {
        fail(s->channel, e.what());
      }
      for (std::size_t j = 0; j < s->bands_Hz.size(); ++j) {
        const auto [f1, f2] = s->bands_Hz[j];
        if (!(f2 <= fs / 2))
          fail(s->channel, fmt::format("band {} Hz: expected within the theory's Nyquist {} Hz",
                                       range(f1, f2), fs / 2));
        std::size_t bins = 0;
        const double p = half_open_band_power(psd, f1, f2, bins);
        if (bins == 0)
          fail(s->channel, fmt::format("band {} Hz: expected at least one PSD bin of the theory "
                                       "(resolution {} Hz), got none",
                                       range(f1, f2), psd.resolution_Hz));
        const double dB = p > 0 ? std::max(10 * std::log10(p), d.test_dB[j] + kTheoryPowerFloor_dB)
                                : d.test_dB[j] + kTheoryPowerFloor_dB;
        *r++ = (dB - d.test_dB[j]) / s->sigma_dB;
      }
    } else {
      const auto& b = std::get<IndexBlock>(spec_[k]);
      const auto& d = std::get<IndexData>(data_[k]);
      if (!assessed) {
        assessment::AssessOptions o = context_.assess;
        if (o.static_axle_load_kN == 0)
          o.static_axle_load_kN =
              record_static_axle_load_kN(theory.header).value_or(test_axle_load_kN_);
        try {
          assessed =
              assessment::assess_record(theory, o, context_.sections, std::string(theory_name));
        } catch (const InputError& e) {
          fail(b.index, fmt::format("assessment: {}", e.what()));
        }
      }
      const double v = governing(*assessed, b);
      if (!std::isfinite(v))
        fail(b.index, fmt::format("expected a governing value of {} in section {}{}, got none (the "
                                  "theory's assessment gives {})",
                                  b.index, b.section, b.item.empty() ? "" : " for item " + b.item,
                                  indices_given(*assessed)));
      *r = (v - d.test) / b.sigma;
    }
  }
}

std::vector<double> RecordResiduals::evaluate(const acquisition::Record& theory,
                                              std::string_view theory_name) const {
  std::vector<double> r(size_);
  evaluate(theory, r, theory_name);
  return r;
}

std::string RecordResiduals::brief() const {
  std::string s = fmt::format("{}: {} residuals in {} blocks", source_, size_, info_.size());
  for (const ResidualBlockInfo& i : info_)
    s += fmt::format("\n  {:<12} {:<40} {:>8} residuals at {:>8}, sigma {} {}", i.kind, i.name,
                     i.count, i.offset, i.sigma, i.unit);
  return s;
}

}  // namespace railval::validation
