#include "railval/assessment/assess.hpp"

#include <fmt/format.h>

#include <array>
#include <cmath>
#include <map>
#include <span>
#include <stdexcept>

#include "railval/acquisition/channel_names.hpp"
#include "railval/acquisition/input_error.hpp"
#include "railval/acquisition/record_io.hpp"
#include "railval/assessment/filters.hpp"
#include "railval/assessment/safety_indices.hpp"
#include "railval/assessment/sliding_window.hpp"
#include "railval/assessment/sperling.hpp"

namespace railval::assessment {
namespace {

using acquisition::Record;

struct WheelChannels {
  std::optional<std::size_t> p, q;  // column indices
};
struct WheelsetChannels {
  std::array<WheelChannels, 2> side;  // [0] = L, [1] = R (vehicle-fixed)
};
struct CarbodyChannels {
  std::optional<std::size_t> acc_y, acc_z;
};

// The record's time and location columns and the sample rate.
struct Basis {
  const std::vector<double>* time = nullptr;
  const std::vector<double>* distance = nullptr;  // null when absent
  const std::vector<double>* speed = nullptr;
  double fs_hz = 0;
};

// A series reduced to the points its statistic works on: each raw sample, or
// each sliding-mean window (located at the first sample at/after its centre).
struct Points {
  std::vector<double> value;
  std::vector<std::size_t> sample;  // record sample locating each point
  std::vector<double> position_m;   // distance used for section membership
};

std::string verdict_for_limit(double value, const std::optional<double>& limit) {
  if (std::isnan(value) || !limit) return "n/a";
  return value <= *limit ? "pass" : "fail";
}

std::string verdict_for_grades(double value, const std::vector<double>& grades) {
  if (std::isnan(value) || grades.size() != 3) return "n/a";
  if (value < grades[0]) return "excellent";
  if (value < grades[1]) return "good";
  if (value < grades[2]) return "qualified";
  return "fail";
}

Basis make_basis(const Record& record, const AssessOptions& options, const std::string& source) {
  Basis basis;
  const auto t = record.header.find(acquisition::kTimeChannel);
  if (!t) throw_input_error({.file = source, .channel = "time_s"}, "expected a time_s channel");
  basis.time = &record.columns[*t];
  if (const auto d = record.header.find(acquisition::kDistanceChannel)) {
    basis.distance = &record.columns[*d];
  }
  if (const auto v = record.header.find(acquisition::kSpeedChannel)) {
    basis.speed = &record.columns[*v];
  }
  const std::vector<double>& time = *basis.time;
  const std::size_t n = time.size();
  if (n < 2) {
    throw_input_error({.file = source, .channel = "time_s"},
                      fmt::format("expected at least 2 samples, got {}", n));
  }
  const double dt = (time.back() - time.front()) / static_cast<double>(n - 1);
  if (!(dt > 0))
    throw_input_error({.file = source, .channel = "time_s"}, "expected increasing time");
  for (std::size_t i = 1; i < n; ++i) {
    const double step = time[i] - time[i - 1];
    if (std::abs(step - dt) > options.time_step_tolerance * dt) {
      throw_input_error(
          {.file = source, .channel = "time_s"},
          fmt::format("expected a uniform time step of {} s (within {} %) for filtering, got {} s "
                      "at sample {} (time {} s)",
                      dt, 100 * options.time_step_tolerance, step, i, time[i]));
    }
  }
  basis.fs_hz = 1 / dt;
  if (basis.distance) {
    const std::vector<double>& d = *basis.distance;
    for (std::size_t i = 1; i < n; ++i) {
      if (d[i] < d[i - 1]) {
        throw_input_error({.file = source, .channel = "distance_m"},
                          fmt::format("expected non-decreasing distance, got {} m after {} m at "
                                      "sample {} (time {} s)",
                                      d[i], d[i - 1], i, time[i]));
      }
    }
  }
  return basis;
}

Points make_points(const std::vector<double>& series, const Basis& basis,
                   const ForceProcessing& forces) {
  Points points;
  if (forces.sliding_window_m > 0) {
    SlidingMean sm = sliding_mean_by_distance(*basis.distance, series, forces.sliding_window_m,
                                              forces.sliding_step_m);
    points.value = std::move(sm.value);
    points.sample = std::move(sm.sample);
    points.position_m = std::move(sm.centre_m);
    return points;
  }
  points.value = series;
  points.sample.resize(series.size());
  for (std::size_t i = 0; i < series.size(); ++i) points.sample[i] = i;
  if (basis.distance) points.position_m = *basis.distance;
  return points;
}

class Assessor {
 public:
  Assessor(AssessmentResult& result, const Basis& basis) : result_(result), basis_(basis) {}

  // One row per section (or one without sections) from the points of a series.
  void add_force_rows(const std::string& item, const std::string& index, const std::string& unit,
                      const Points& points, bool two_sided, const LimitPair& limits) {
    const ForceProcessing& f = result_.profile.forces;
    for_each_section([&](const Section* section) {
      std::vector<double> values;
      std::vector<std::size_t> where;
      for (std::size_t k = 0; k < points.value.size(); ++k) {
        if (section && !section->contains(points.position_m[k])) continue;
        values.push_back(points.value[k]);
        where.push_back(points.sample[k]);
      }
      IndexRow row = base_row(item, index, unit, section);
      if (const auto g = governing_value(values, f.statistic, two_sided, f.percentile_high,
                                         f.percentile_low)) {
        row.value = g->value;
        locate(row, where[g->index]);
      }
      row.limit = limits.limit;
      row.limit2 = limits.limit2;
      row.verdict = verdict_for_limit(row.value, row.limit);
      result_.rows.push_back(std::move(row));
    });
  }

  // Wheel lift rows (only where lift occurred): total lifted time [s], located
  // at the first lifted sample.
  void add_lift_rows(const std::string& item, const std::vector<double>& p_kN) {
    const double threshold = result_.profile.forces.lift_threshold_kN;
    for_each_section([&](const Section* section) {
      std::size_t count = 0;
      std::optional<std::size_t> first;
      for (std::size_t i = 0; i < p_kN.size(); ++i) {
        if (section && !section->contains((*basis_.distance)[i])) continue;
        if (p_kN[i] < threshold || p_kN[i] <= 0) {
          ++count;
          if (!first) first = i;
        }
      }
      if (count == 0) return;
      IndexRow row = base_row(item, "wheel_lift", "s", section);
      row.value = static_cast<double>(count) / basis_.fs_hz;
      locate(row, *first);
      row.verdict = "n/a";
      result_.rows.push_back(std::move(row));
    });
  }

  void add_sperling_rows(const std::string& item, const std::string& index,
                         const SperlingWindows& windows, const std::vector<double>& grades) {
    for_each_section([&](const Section* section) {
      IndexRow row = base_row(item, index, "-", section);
      std::optional<std::size_t> best;
      for (std::size_t k = 0; k < windows.w.size(); ++k) {
        if (section && !section->contains((*basis_.distance)[windows.centre[k]])) continue;
        if (!best || windows.w[k] > windows.w[*best]) best = k;
      }
      if (best) {
        row.value = windows.w[*best];
        locate(row, windows.centre[*best]);
      }
      if (grades.size() == 3) row.limit = grades[2];
      row.verdict = verdict_for_grades(row.value, grades);
      result_.rows.push_back(std::move(row));
    });
  }

 private:
  template <typename F>
  void for_each_section(F&& f) {
    if (result_.sections.empty()) {
      f(nullptr);
      return;
    }
    for (const Section& s : result_.sections) f(&s);
  }

  IndexRow base_row(const std::string& item, const std::string& index, const std::string& unit,
                    const Section* section) const {
    IndexRow row;
    row.item = item;
    row.index = index;
    row.unit = unit;
    if (section) row.section = section->label;
    return row;
  }

  void locate(IndexRow& row, std::size_t sample) const {
    row.time_s = (*basis_.time)[sample];
    if (basis_.distance) row.distance_m = (*basis_.distance)[sample];
    if (basis_.speed) row.speed_kmh = (*basis_.speed)[sample];
  }

  AssessmentResult& result_;
  const Basis& basis_;
};

std::vector<double> filter_channel(const std::vector<double>& x, const FilterSettings& settings,
                                   double fs_hz, const std::string& source,
                                   const std::string& channel, const std::string& key) {
  auto check = [&](double corner) {
    if (!(corner < fs_hz / 2)) {
      throw_input_error({.file = source, .channel = channel},
                        fmt::format("setting {} = {} Hz must be below half the sample rate "
                                    "({} Hz)",
                                    key, corner, fs_hz / 2));
    }
  };
  switch (settings.kind) {
    case FilterKind::kNone:
      return x;
    case FilterKind::kLowPass:
      check(settings.f_high_hz);
      return filtfilt(butterworth_lowpass(settings.order, settings.f_high_hz, fs_hz), x);
    case FilterKind::kBandPass:
      check(settings.f_high_hz);
      return filtfilt(
          butterworth_bandpass(settings.order, settings.f_low_hz, settings.f_high_hz, fs_hz), x);
  }
  return x;
}

}  // namespace

std::string AssessOptions::validate() const {
  if (standard.empty()) return "standard: expected a profile name, got an empty string";
  if (!std::isfinite(static_axle_load_kN) || !(static_axle_load_kN > 0)) {
    return fmt::format("static axle load: expected a value > 0 kN, got {}", static_axle_load_kN);
  }
  if (!(time_step_tolerance > 0 && time_step_tolerance < 1)) {
    return fmt::format("time step tolerance: expected a value in (0, 1), got {}",
                       time_step_tolerance);
  }
  return {};
}

bool AssessmentResult::all_pass() const {
  for (const IndexRow& row : rows) {
    if (row.verdict == "fail") return false;
  }
  return true;
}

std::string AssessmentResult::format_table() const {
  const bool with_sections = !sections.empty();
  auto number = [](const std::optional<double>& v) {
    return v && std::isfinite(*v) ? fmt::format("{:.4g}", *v) : std::string("-");
  };
  std::string out = fmt::format("{:<8} {:<26} {:>10} {:>10} {:<9}{}\n", "item", "index", "value",
                                "limit", "verdict", with_sections ? " section" : "");
  for (const IndexRow& row : rows) {
    out += fmt::format("{:<8} {:<26} {:>10} {:>10} {:<9}{}\n", row.item, row.index,
                       number(std::optional<double>(row.value)), number(row.limit), row.verdict,
                       with_sections ? " " + row.section : "");
  }
  return out;
}

AssessmentResult assess_record(const Record& record, const AssessOptions& options,
                               const std::vector<Section>& sections,
                               const std::string& source_name) {
  if (const std::string problem = options.validate(); !problem.empty()) throw InputError(problem);
  AssessmentResult result;
  result.options = options;
  result.source_name = source_name;
  result.sections = sections;
  result.profile = builtin_profile(options.standard);
  if (options.profile_file) apply_profile_file(result.profile, options.profile_file->string());
  const StandardProfile& profile = result.profile;

  const int direction = record.header.running_direction;
  if (direction != 1 && direction != -1) {
    throw_input_error({.file = source_name},
                      fmt::format("expected running direction +1 or -1, got {}", direction));
  }
  result.running_direction = direction;
  const Basis basis = make_basis(record, options, source_name);
  result.sample_rate_hz = basis.fs_hz;
  result.samples = record.rows();
  if (!sections.empty() && !basis.distance) {
    throw_input_error({.file = source_name, .channel = "distance_m"},
                      "a sections file needs distance_m in the record, which has none");
  }

  // Discover the force and acceleration channels.
  std::map<int, WheelsetChannels> wheelsets;
  std::map<std::string, CarbodyChannels> carbodies;
  for (std::size_t c = 0; c < record.header.channels.size(); ++c) {
    const std::string& name = record.header.channels[c].name;
    if (const auto wheel = acquisition::parse_wheel_channel(name); wheel && wheel->group.empty()) {
      WheelChannels& w = wheelsets[wheel->wheelset].side[wheel->side == 'L' ? 0 : 1];
      if (wheel->quantity == "P_kN") w.p = c;
      if (wheel->quantity == "Q_kN") w.q = c;
    } else if (acquisition::is_acceleration_channel(name)) {
      const std::size_t dot = name.rfind('.');
      CarbodyChannels& cb = carbodies[name.substr(0, dot)];
      (name.substr(dot + 1) == "acc_y" ? cb.acc_y : cb.acc_z) = c;
    }
  }
  std::erase_if(wheelsets, [](const auto& entry) {
    const auto& s = entry.second.side;
    return !s[0].p && !s[0].q && !s[1].p && !s[1].q;  // only strain etc. channels
  });
  for (const auto& [n, ws] : wheelsets) {
    for (int side = 0; side < 2; ++side) {
      const char s = side == 0 ? 'L' : 'R';
      const WheelChannels& w = ws.side[side];
      if (w.p.has_value() != w.q.has_value()) {
        const std::string have = acquisition::wheel_channel_name(n, s, w.p ? "P_kN" : "Q_kN");
        const std::string missing = acquisition::wheel_channel_name(n, s, w.p ? "Q_kN" : "P_kN");
        throw_input_error({.file = source_name, .channel = have},
                          fmt::format("expected {} beside it, not found", missing));
      }
      if (!w.p) {
        const std::string other = acquisition::wheel_id(n, side == 0 ? 'R' : 'L');
        throw_input_error({.file = source_name, .channel = other + ".P_kN"},
                          fmt::format("expected the forces of both wheels of W{}, got none for {}",
                                      n, acquisition::wheel_id(n, s)));
      }
    }
  }
  const bool force_indices =
      profile.derailment.enabled || profile.load_reduction.enabled || profile.axle_lateral.enabled;
  const bool assess_forces = !wheelsets.empty() && force_indices;
  const bool assess_ride = !carbodies.empty() && profile.sperling.enabled;
  if (wheelsets.empty() && carbodies.empty()) {
    throw_input_error({.file = source_name},
                      "expected force channels W<n>.<L|R>.P_kN and .Q_kN or carbody accelerations "
                      "<location>.acc_y/.acc_z, found none");
  }
  if (!assess_forces && !assess_ride) {
    throw_input_error({.file = source_name},
                      fmt::format("nothing to assess: profile {} disables the indices of the "
                                  "channels this record has",
                                  profile.name));
  }
  if (assess_forces && profile.forces.sliding_window_m > 0 && !basis.distance) {
    throw_input_error({.file = source_name, .channel = "distance_m"},
                      fmt::format("profile {} uses a {} m sliding mean over distance and needs "
                                  "distance_m in the record, which has none",
                                  profile.name, profile.forces.sliding_window_m));
  }
  result.axle_lateral_limit_kN =
      profile.axle_lateral_limit_kN(options.static_axle_load_kN, options.vehicle_class);

  Assessor assessor(result, basis);
  if (assess_forces) {
    // Filter every force channel once (zero-phase: no shift of the located peaks).
    const ForceProcessing& f = profile.forces;
    std::optional<SosFilter> lowpass;
    if (f.lowpass_hz > 0) {
      if (!(f.lowpass_hz < basis.fs_hz / 2)) {
        throw_input_error({.file = source_name, .channel = "time_s"},
                          fmt::format("setting forces.lowpass_hz = {} Hz must be below half the "
                                      "sample rate ({} Hz)",
                                      f.lowpass_hz, basis.fs_hz / 2));
      }
      lowpass = butterworth_lowpass(f.filter_order, f.lowpass_hz, basis.fs_hz);
    }
    auto filtered = [&](std::size_t column) {
      return lowpass ? filtfilt(*lowpass, record.columns[column]) : record.columns[column];
    };
    struct Forces {
      std::array<std::vector<double>, 2> p, q;  // [L, R], vehicle-fixed
    };
    std::map<int, Forces> forces;
    for (const auto& [n, ws] : wheelsets) {
      Forces& fs = forces[n];
      for (int side = 0; side < 2; ++side) {
        fs.p[side] = filtered(*ws.side[side].p);
        fs.q[side] = filtered(*ws.side[side].q);
      }
    }
    if (profile.derailment.enabled) {
      for (const auto& [n, fs] : forces) {
        for (int side = 0; side < 2; ++side) {
          const std::string item = acquisition::wheel_id(n, side == 0 ? 'L' : 'R');
          const auto qp = derailment_coefficient(fs.p[side], fs.q[side], f.lift_threshold_kN);
          assessor.add_force_rows(item, "derailment_coefficient", "-", make_points(qp, basis, f),
                                  false, profile.derailment.limits);
        }
      }
      for (const auto& [n, fs] : forces) {
        for (int side = 0; side < 2; ++side) {
          assessor.add_lift_rows(acquisition::wheel_id(n, side == 0 ? 'L' : 'R'), fs.p[side]);
        }
      }
    }
    if (profile.load_reduction.enabled) {
      for (const auto& [n, fs] : forces) {
        const auto rate = wheel_load_reduction_rate(
            fs.p[0], fs.p[1], profile.load_reduction.reference, options.static_axle_load_kN / 2,
            f.lift_threshold_kN);
        assessor.add_force_rows(fmt::format("W{}", n), "wheel_load_reduction_rate", "-",
                                make_points(rate, basis, f), false, profile.load_reduction.limits);
      }
    }
    if (profile.axle_lateral.enabled) {
      for (const auto& [n, fs] : forces) {
        const auto h = axle_lateral_force(fs.q[0], fs.q[1], direction);
        assessor.add_force_rows(fmt::format("W{}", n), "axle_lateral_force", "kN",
                                make_points(h, basis, f), true,
                                LimitPair{result.axle_lateral_limit_kN, std::nullopt});
      }
    }
  }
  if (assess_ride) {
    const SperlingSettings& s = profile.sperling;
    const auto& grades = profile.sperling_grades(options.vehicle_class);
    for (const SperlingDirection dir :
         {SperlingDirection::kLateral, SperlingDirection::kVertical}) {
      const bool lateral = dir == SperlingDirection::kLateral;
      for (const auto& [location, cb] : carbodies) {
        const auto column = lateral ? cb.acc_y : cb.acc_z;
        if (!column) continue;
        const std::string& channel = record.header.channels[*column].name;
        const auto acc =
            filter_channel(record.columns[*column], s.acceleration_filter, basis.fs_hz, source_name,
                           channel, "sperling.acceleration_filter.f_high_hz");
        SperlingWindows windows;
        try {
          windows = sperling_windows(acc, basis.fs_hz, dir, s);
        } catch (const std::invalid_argument& e) {
          throw_input_error({.file = source_name, .channel = channel}, e.what());
        }
        assessor.add_sperling_rows(location, lateral ? "sperling_lateral" : "sperling_vertical",
                                   windows, grades);
      }
    }
  }
  return result;
}

AssessmentResult assess_file(const std::filesystem::path& forces, const AssessOptions& options) {
  if (const std::string problem = options.validate(); !problem.empty()) throw InputError(problem);
  // Fail on a bad profile or sections file before reading a long record.
  StandardProfile profile = builtin_profile(options.standard);
  if (options.profile_file) apply_profile_file(profile, options.profile_file->string());
  std::vector<Section> sections;
  if (options.sections) sections = read_sections(*options.sections);
  const Record record = acquisition::read_record(forces);
  return assess_record(record, options, sections, forces.string());
}

}  // namespace railval::assessment
