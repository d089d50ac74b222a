#include "railval/validation/comparison.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "railval/acquisition/channel_names.hpp"
#include "railval/acquisition/input_error.hpp"
#include "railval/acquisition/number_format.hpp"
#include "railval/validation/positions.hpp"
#include "railval/validation/vehicle_record.hpp"

namespace railval::validation {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// Governing value per index in one section ("all": every row), from one assessment.
double governing(const assessment::AssessmentResult& r, const std::string& index,
                 const std::string& section) {
  double best = kNaN;
  for (const assessment::IndexRow& row : r.rows) {
    if (row.index != index || !(section == "all" || row.section == section)) continue;
    if (std::isfinite(row.value) && !(row.value <= best)) best = row.value;
  }
  return best;
}

std::string unit_of_index(const std::string& index) {
  return index == "axle_lateral_force" ? "kN" : "-";
}

assessment::AssessmentResult assess(const acquisition::Record& record, const std::string& name,
                                    const ComparedRun& run, const ComparisonSettings& s,
                                    double fallback_axle_load_kN) {
  assessment::AssessOptions o = s.assess;
  if (o.static_axle_load_kN == 0)
    o.static_axle_load_kN = record_static_axle_load_kN(record.header).value_or(fallback_axle_load_kN);
  return assessment::assess_record(record, o, run.sections, name);
}

bool strictly_increasing(const std::vector<double>& x) {
  for (std::size_t i = 1; i < x.size(); ++i)
    if (!(x[i] > x[i - 1])) return false;
  return x.size() >= 2;
}

bool compared_channel(std::string_view name) {
  if (const auto wheel = acquisition::parse_wheel_channel(name))
    return wheel->quantity == "P_kN" || wheel->quantity == "Q_kN";
  return acquisition::is_acceleration_channel(name);
}

std::vector<std::string> channels_to_compare(const ComparedRun& run, const ComparisonSettings& s) {
  std::vector<std::string> out;
  if (!s.channels.empty()) {
    for (const std::string& c : s.channels) {
      if (!run.theory.header.has(c))
        throw_input_error({.file = run.theory_name, .channel = c},
                          "expected the channel asked for in the theory's record, not found");
      for (std::size_t t = 0; t < run.tests.size(); ++t)
        if (!run.tests[t].header.has(c))
          throw_input_error({.file = run.test_names[t], .channel = c},
                            "expected the channel asked for in the test record, not found");
    }
    return s.channels;
  }
  for (const acquisition::Channel& c : run.theory.header.channels) {
    if (!compared_channel(c.name)) continue;
    bool in_all = true;
    for (const acquisition::Record& t : run.tests) in_all = in_all && t.header.has(c.name);
    if (in_all) out.push_back(c.name);
  }
  if (out.empty())
    throw_input_error({.file = run.test_names.empty() ? run.theory_name : run.test_names.front()},
                      fmt::format("expected wheel forces or carbody accelerations that the test "
                                  "and the theory ({}) both have, found none",
                                  run.theory_name));
  return out;
}

double sample_rate_Hz(const acquisition::Record& r) {
  const auto& t = r.column(acquisition::kTimeChannel);
  return t.size() < 2 ? 0.0 : static_cast<double>(t.size() - 1) / (t.back() - t.front());
}

ComparisonRow base_row(const ComparedRun& run, std::string section, std::string quantity,
                       std::string metric, std::string unit) {
  ComparisonRow row;
  row.run = run.run;
  row.group = run.group;
  row.mode = run.mode;
  row.line = run.line;
  row.speed_kmh = run.speed_kmh;
  row.position = run.position;
  row.section = std::move(section);
  row.quantity = std::move(quantity);
  row.metric = std::move(metric);
  row.unit = std::move(unit);
  return row;
}

void judge(ComparisonRow& row, double value, double tolerance) {
  row.deviation = value;
  row.tolerance = tolerance;
  row.verdict = !std::isfinite(value) ? "n/a" : std::abs(value) <= tolerance ? "agree" : "disagree";
}

void compare_one(const ComparedRun& run, const ComparisonSettings& s, ComparisonResult& out) {
  if (run.tests.empty())
    throw_input_error({.file = run.theory_name},
                      fmt::format("run {} position {}: expected at least one test record",
                                  run.run, run.position));
  const double axle_load = record_static_axle_load_kN(run.theory.header).value_or(0.0);
  const assessment::AssessmentResult theory = assess(run.theory, run.theory_name, run, s, axle_load);
  std::vector<assessment::AssessmentResult> tests;
  for (std::size_t t = 0; t < run.tests.size(); ++t)
    tests.push_back(assess(run.tests[t], run.test_names[t], run, s, axle_load));

  std::vector<std::string> sections = {"all"};
  for (const assessment::Section& section : run.sections) sections.push_back(section.label);
  for (const std::string& section : sections) {
    for (const std::string& index : position_indices()) {
      ComparisonRow row = base_row(run, section, index, "maximum", unit_of_index(index));
      RunningStatistics stats;
      for (const assessment::AssessmentResult& t : tests) stats.add(governing(t, index, section));
      row.test = stats.summary();
      row.theory = governing(theory, index, section);
      if (row.test.count == 0 && !std::isfinite(row.theory)) continue;  // not in this section
      judge(row, (row.test.mean - row.theory) / std::abs(row.theory), s.tolerances.maximum_deviation);
      out.rows.push_back(std::move(row));
    }
  }

  // Time histories: on the distance when both run strictly forward on it, else on time.
  const auto abscissa_of = [&](const acquisition::Record& r) -> const std::vector<double>* {
    if (r.header.has(acquisition::kDistanceChannel) &&
        strictly_increasing(r.column(acquisition::kDistanceChannel)))
      return &r.column(acquisition::kDistanceChannel);
    return nullptr;
  };
  bool on_distance = abscissa_of(run.theory) != nullptr;
  for (const acquisition::Record& t : run.tests) on_distance = on_distance && abscissa_of(t) != nullptr;
  const std::string x_channel{on_distance ? acquisition::kDistanceChannel : acquisition::kTimeChannel};
  const std::string x_unit = on_distance ? "m" : "s";

  for (const std::string& channel : channels_to_compare(run, s)) {
    const std::string unit = run.theory.header.channels[*run.theory.header.find(channel)].unit;
    RunningStatistics magnitude, phase, combined, maximum;
    const SignalView theory_view{"theory " + channel, run.theory.column(x_channel),
                                 run.theory.column(channel)};
    std::vector<std::string> names;
    for (std::size_t t = 0; t < run.tests.size(); ++t) {
      const std::string name = fmt::format("test {} {}", run.test_names[t], channel);
      const ComparisonSummary c = compare_signals(
          theory_view, {name, run.tests[t].column(x_channel), run.tests[t].column(channel)}, s.signal);
      magnitude.add(c.sprague_geers.magnitude);
      phase.add(c.sprague_geers.phase);
      combined.add(c.sprague_geers.combined);
      maximum.add(c.rel_error_abs_max);
    }
    const std::pair<const char*, RunningStatistics*> metrics[] = {
        {"channel_maximum", &maximum},
        {"sprague_geers_magnitude", &magnitude},
        {"sprague_geers_phase", &phase},
        {"sprague_geers_combined", &combined}};
    for (const auto& [metric, stats] : metrics) {
      ComparisonRow row = base_row(run, "all", channel, metric, "-");
      row.test = stats->summary();
      const std::string m = metric;
      if (m == "channel_maximum")
        judge(row, row.test.mean, s.tolerances.maximum_deviation);
      else if (m == "sprague_geers_combined")
        judge(row, row.test.mean, s.tolerances.sprague_geers_combined);
      else {
        row.deviation = row.test.mean;
        row.verdict = "n/a";  // reported; C carries the verdict
      }
      out.rows.push_back(std::move(row));
    }
    if (!s.keep_curves) continue;
    const acquisition::Record& first = run.tests.front();
    out.histories.push_back({run.run, run.position, channel, "theory", x_unit, unit,
                             run.theory.column(x_channel), run.theory.column(channel)});
    out.histories.push_back({run.run, run.position, channel, "test", x_unit, unit,
                             first.column(x_channel), first.column(channel)});
    for (const auto& [record, source] :
         {std::pair{&run.theory, "theory"}, std::pair{&first, "test"}}) {
      const Spectrum psd = welch_psd(record->column(channel), sample_rate_Hz(*record), s.spectrum,
                                     channel);
      out.spectra.push_back({run.run, run.position, channel, source, "Hz",
                             unit.empty() ? "1/Hz" : "(" + unit + ")^2/Hz", psd.frequency_Hz,
                             psd.psd});
    }
  }
}

std::string number(double v) { return std::isfinite(v) ? acquisition::format_double(v) : ""; }

}  // namespace

std::string ComparisonTolerances::validate() const {
  if (!(maximum_deviation > 0) || !std::isfinite(maximum_deviation))
    return fmt::format("maximum_deviation: expected a relative tolerance > 0, got {}", maximum_deviation);
  if (!(sprague_geers_combined > 0) || !std::isfinite(sprague_geers_combined))
    return fmt::format("sprague_geers_combined: expected a tolerance > 0, got {}",
                       sprague_geers_combined);
  return {};
}

std::string ComparisonSettings::validate() const {
  if (std::string e = tolerances.validate(); !e.empty()) return e;
  if (std::string e = signal.validate(); !e.empty()) return e;
  return spectrum.validate();
}

ComparisonResult compare_runs(const std::vector<ComparedRun>& runs, const ComparisonSettings& s) {
  if (const std::string e = s.validate(); !e.empty()) throw InputError(e);
  ComparisonResult out;
  for (const ComparedRun& run : runs) compare_one(run, s, out);
  for (const ComparisonRow& row : out.rows) {
    out.agree += row.verdict == "agree";
    out.disagree += row.verdict == "disagree";
  }
  return out;
}

std::string ComparisonResult::brief() const {
  return fmt::format("{} comparison rows: {} agree, {} disagree, {} without a verdict",
                     rows.size(), agree, disagree, rows.size() - agree - disagree);
}

std::string comparison_csv(const ComparisonResult& r) {
  std::string out =
      "run,group,mode,speed_kmh,line,position,section,quantity,metric,unit,test_mean,test_std,"
      "test_count,theory,deviation,tolerance,verdict\n";
  for (const ComparisonRow& row : r.rows)
    out += fmt::format("{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{}\n", row.run, row.group,
                       row.mode, number(row.speed_kmh), row.line, row.position, row.section,
                       row.quantity, row.metric, row.unit, number(row.test.mean),
                       number(row.test.std_dev), row.test.count, number(row.theory),
                       number(row.deviation), number(row.tolerance), row.verdict);
  return out;
}

}  // namespace railval::validation
