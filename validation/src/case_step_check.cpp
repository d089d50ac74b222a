#include "railval/validation/case_step_check.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "railval/acquisition/channel_names.hpp"
#include "railval/acquisition/csv_table.hpp"
#include "railval/acquisition/number_format.hpp"
#include "railval/assessment/standard_profile.hpp"
#include "railval/validation/vehicle_record.hpp"

namespace railval::validation {
namespace {

namespace train = simulation::train;

// Why the case's run options cannot run [0, end] at `step` ("" when they
// can): the run's own timing rules (train_run.hpp: the smallest step, an
// output interval a whole number of steps).
std::string timing_refusal(const train::TrainRunOptions& options, double step, double end) {
  train::TrainRunOptions o = options;
  o.step = step;
  o.duration = end;
  return o.validate_timing();
}

// A row computed as k / rate may sit a rounding off a bound written in
// decimal: a millionth of the output interval decides (rows are a whole
// output interval apart).
double window_slack(const simulation::PreparedCase& p) {
  return 1e-6 * p.options().output_interval;
}

// The record's columns the window's assessment reads: every one, except the
// carbody accelerations when the window holds fewer rows than one Sperling
// window (the engine refuses such a record: Sperling is then left out).
std::vector<std::size_t> assessed_columns(const simulation::PreparedCase& p, const StepWindow& w) {
  const acquisition::RecordHeader& header = p.header();
  std::vector<std::size_t> all(header.channels.size());
  for (std::size_t c = 0; c < all.size(); ++c) all[c] = c;
  const assessment::StandardProfile profile =
      assessment::builtin_profile(step_check_assess_options(p).standard);
  const double dt = p.options().output_interval;
  const double rows = std::floor((w.end_s - w.begin_s) / dt + 1e-6) + 1;
  if (!profile.sperling.enabled || rows >= std::llround(profile.sperling.window_s / dt)) return all;
  std::vector<std::size_t> kept;
  for (const std::size_t c : all)
    if (!acquisition::is_acceleration_channel(header.channels[c].name)) kept.push_back(c);
  return kept;
}

// The window's assessed columns, a refused window (step_check_refusal)
// thrown before anything is built on it.
std::vector<std::size_t> checked_columns(const simulation::PreparedCase& p, const StepWindow& w) {
  if (const std::string e = step_check_refusal(p, w); !e.empty()) throw std::invalid_argument(e);
  return assessed_columns(p, w);
}

std::string run_failure(const train::TrainRunSummary& s) {
  if (s.divergence) return s.divergence->message();
  if (s.unsettled)
    return fmt::format("vehicle {}: {}", *s.unsettled, s.equilibria[*s.unsettled].brief());
  return {};
}

std::string step_text(double step) { return fmt::format("{:g} s", step); }

// "0.652 -> 0.655": 4 significant digits, more (up to 9) until a changed
// value reads changed.
std::string values_text(std::initializer_list<double> values) {
  std::vector<std::string> texts;
  for (int digits = 4; digits <= 9; ++digits) {
    texts.clear();
    for (const double v : values) texts.push_back(fmt::format("{:.{}g}", v, digits));
    bool ambiguous = false;
    auto v = values.begin();
    for (std::size_t k = 1; k < texts.size(); ++k)
      ambiguous = ambiguous || (texts[k] == texts[k - 1] && v[k] != v[k - 1]);
    if (!ambiguous) break;
  }
  return fmt::format("{}", fmt::join(texts, " -> "));
}

std::string percent_text(double fraction) { return fmt::format("{:.3g}", 100 * fraction); }

// "V0 W1.L derailment_coefficient"
std::string row_name(const IndexChange& r) {
  return r.item.empty() ? fmt::format("V{} {}", r.position, r.index)
                        : fmt::format("V{} {} {}", r.position, r.item, r.index);
}

const assessment::VehicleSummaryRow* find_row(
    const std::vector<assessment::VehicleSummaryRow>& rows, int position, const std::string& index,
    std::size_t* at = nullptr) {
  for (std::size_t k = 0; k < rows.size(); ++k)
    if (rows[k].position == position && rows[k].index == index) {
      if (at) *at = k;
      return &rows[k];
    }
  return nullptr;
}

// The largest finite value of `field` over the rows, and its row.
std::optional<std::size_t> largest_of(const std::vector<IndexChange>& rows,
                                      double IndexChange::*field) {
  std::optional<std::size_t> best;
  for (std::size_t k = 0; k < rows.size(); ++k)
    if (std::isfinite(rows[k].*field) && (!best || rows[k].*field > rows[*best].*field)) best = k;
  return best;
}

CaseStepCheck refused_run(CaseStepCheck check, double step, const train::TrainRunSummary& s) {
  check.converged = false;
  check.divergence = fmt::format("the run at {} diverged: {}", step_text(step), run_failure(s));
  check.verdict = fmt::format("not converged: {} (the figures at {} are not compared)",
                              *check.divergence, step_text(check.step));
  return check;
}

}  // namespace

std::string step_check_refusal(const simulation::PreparedCase& p, const StepWindow& w) {
  const train::TrainRunOptions& o = p.options();
  if (!(std::isfinite(w.begin_s) && std::isfinite(w.end_s) && w.begin_s >= 0 &&
        w.end_s <= o.duration + window_slack(p) && w.begin_s < w.end_s))
    return fmt::format(
        "expected a window within the run [0, {:g}] s with begin < end, got {:g}:{:g}", o.duration,
        w.begin_s, w.end_s);
  if (w.end_s - w.begin_s < o.output_interval * (1 - 1e-6))
    return fmt::format("expected a window of at least one output interval ({:g} s), got {:g} s",
                       o.output_interval, w.end_s - w.begin_s);
  if (const std::string e = timing_refusal(o, o.step / 2, w.end_s); !e.empty())
    return fmt::format("at h/2 = {:g} s: {}", o.step / 2, e);
  return {};
}

assessment::AssessOptions step_check_assess_options(const simulation::PreparedCase& p) {
  // Default standard and class: the compared values do not depend on the
  // class, only the limits do (and the H limit on the axle load).
  assessment::AssessOptions o;
  if (const auto pst = record_static_axle_load_kN(p.header()))
    o.static_axle_load_kN = *pst;
  else if (!p.options().prefix_channels)
    o.static_axle_load_kN = 1e-3 * p.model().vehicles.front().type->static_axle_load();
  // else 0: a train record's vehicles are judged with their own V<i>.static_axle_load_kN.
  return o;
}

WindowAssessment::WindowAssessment(const simulation::PreparedCase& p, const StepWindow& w,
                                   const std::string& source_name)
    : WindowAssessment(p, w, source_name, checked_columns(p, w)) {}

WindowAssessment::WindowAssessment(const simulation::PreparedCase& p, const StepWindow& w,
                                   const std::string& source_name,
                                   const std::vector<std::size_t>& columns)
    : assessing_(select_channels(p.header(), columns), step_check_assess_options(p), {},
                 source_name),
      window_(w.begin_s, w.end_s, assessing_, columns, window_slack(p)) {}

WindowFigures WindowAssessment::finish() {
  const assessment::AssessmentResult result = assessing_.finish();
  WindowFigures f;
  f.rows = assessment::vehicle_summary(result);
  for (const assessment::VehicleSummaryRow& s : f.rows) {
    std::string item;
    for (const assessment::VehicleResult& v : result.vehicles) {
      if (v.position != s.position) continue;
      for (std::size_t r = v.first_row; r < v.end_row && item.empty(); ++r) {
        const assessment::IndexRow& row = result.rows[r];
        if (row.index == s.index && row.value == s.value)
          item = row.item.substr(row.item.starts_with(v.prefix) ? v.prefix.size() : 0);
      }
    }
    f.items.push_back(std::move(item));
  }
  return f;
}

StepRun run_case_window(const simulation::PreparedCase& p, const StepWindow& w, double step,
                        simulation::vehicle::Integrator integrator,
                        const train::RunProgress& progress) {
  if (const std::string e = step_check_refusal(p, w); !e.empty()) throw std::invalid_argument(e);
  if (const std::string e = timing_refusal(p.options(), step, w.end_s); !e.empty())
    throw std::invalid_argument(fmt::format("a step check at {:g} s: {}", step, e));
  train::TrainRunOptions o = p.options();
  o.step = step;
  o.duration = w.end_s;
  o.integrator = integrator;
  StepRun run;
  run.step = step;
  WindowAssessment assessment(p, w, fmt::format("{} at step {:g} s", p.spec().file.string(), step));
  train::TrainState state(p.model());
  run.summary = train::run_train(p.model(), p.track(), o, state, assessment.writer(), progress);
  if (run.summary.ok()) run.figures = assessment.finish();
  return run;
}

std::optional<double> change_floor(const std::string& index) {
  if (index == "derailment_coefficient" || index == "wheel_load_reduction_rate" ||
      index == "offload_factor" || index == "sperling_lateral" || index == "sperling_vertical")
    return 0.05;
  if (index == "axle_lateral_force" || index == "wheel_lateral_force_kN" ||
      index == "wheel_vertical_force_kN")
    return 1.0;                                                             // kN
  if (index == "wheel_lift" || index == "derailment_impulse") return 0.01;  // s
  return std::nullopt;
}

std::string index_unit(const std::string& index) {
  if (index == "axle_lateral_force" || index == "wheel_lateral_force_kN" ||
      index == "wheel_vertical_force_kN")
    return "kN";
  if (index == "wheel_lift" || index == "derailment_impulse") return "s";
  return change_floor(index) ? "-" : "";
}

double relative_change(double a, double b, double floor) {
  if (std::isnan(a) || std::isnan(b)) return std::numeric_limits<double>::quiet_NaN();
  return std::abs(b - a) / std::max(std::abs(a), floor);
}

CaseStepCheck judge_step_figures(double step, const StepWindow& window, double tolerance,
                                 const std::vector<assessment::VehicleSummaryRow>& at_step,
                                 const WindowFigures& at_half, const WindowFigures* at_quarter) {
  CaseStepCheck c;
  c.step = step;
  c.window = window;
  c.tolerance = tolerance;
  c.quarter_step_run = at_quarter != nullptr;
  // Every (position, index) of either run: at h's order, then those only at h/2.
  const auto add = [&](const assessment::VehicleSummaryRow& s) {
    if (std::any_of(c.rows.begin(), c.rows.end(), [&](const IndexChange& r) {
          return r.position == s.position && r.index == s.index;
        }))
      return;
    IndexChange r;
    r.position = s.position;
    r.vehicle = s.vehicle;
    r.index = s.index;
    r.unit = index_unit(s.index);
    if (const auto* a = find_row(at_step, s.position, s.index)) r.at_step = a->value;
    std::size_t k = 0;
    if (const auto* b = find_row(at_half.rows, s.position, s.index, &k)) {
      r.at_half_step = b->value;
      if (k < at_half.items.size()) r.item = at_half.items[k];
    }
    if (at_quarter)
      if (const auto* q = find_row(at_quarter->rows, s.position, s.index))
        r.at_quarter_step = q->value;
    if (const auto floor = change_floor(s.index)) {
      r.change = relative_change(r.at_step, r.at_half_step, *floor);
      if (at_quarter)
        r.change_half_to_quarter = relative_change(r.at_half_step, r.at_quarter_step, *floor);
    }
    c.rows.push_back(std::move(r));
  };
  for (const auto& s : at_step) add(s);
  for (const auto& s : at_half.rows) add(s);

  const std::string over = fmt::format("{:g}-{:g} s", window.begin_s, window.end_s);
  const double h2 = step / 2, h4 = step / 4;
  c.largest = largest_of(c.rows, &IndexChange::change);
  if (!c.largest) {
    c.verdict = fmt::format("not converged: no index to compare over {} ({} against {})", over,
                            step_text(step), step_text(h2));
    return c;
  }
  const IndexChange& big = c.rows[*c.largest];
  c.largest_change = big.change;
  c.converged = c.largest_change <= tolerance;
  if (c.converged) {
    c.verdict = fmt::format("converged within {} % ({} against {} over {}; largest: {} {})",
                            percent_text(c.largest_change), step_text(step), step_text(h2), over,
                            row_name(big), values_text({big.at_step, big.at_half_step}));
    return c;
  }
  const std::string first = fmt::format(
      "{} % from {} to {} (largest: {} {})", percent_text(c.largest_change), step_text(step),
      step_text(h2), row_name(big), values_text({big.at_step, big.at_half_step}));
  if (!at_quarter) {
    c.verdict = fmt::format("not converged at {}: {} over {}; h/4 = {} cannot run", step_text(h2),
                            first, over, step_text(h4));
    return c;
  }
  c.largest_half_to_quarter = largest_of(c.rows, &IndexChange::change_half_to_quarter);
  std::string second = "nothing compared from h/2 to h/4";
  if (c.largest_half_to_quarter) {
    const IndexChange& q = c.rows[*c.largest_half_to_quarter];
    c.largest_change_half_to_quarter = q.change_half_to_quarter;
    second = fmt::format("{} % from {} to {} (largest: {} {})",
                         percent_text(q.change_half_to_quarter), step_text(h2), step_text(h4),
                         row_name(q), values_text({q.at_half_step, q.at_quarter_step}));
  }
  if (c.largest_half_to_quarter && c.largest_change_half_to_quarter <= tolerance) {
    c.recommended_step = h2;
    c.verdict = fmt::format("step too large for this case: use {} ({}; {}; over {})", step_text(h2),
                            first, second, over);
  } else {
    c.verdict = fmt::format(
        "not converged down to {}: {}; {}; over {} (peaks of flange impacts can follow any "
        "change of the trajectory; judge them over several irregularity seeds)",
        step_text(h4), first, second, over);
  }
  return c;
}

CaseStepCheck check_case_step(const simulation::PreparedCase& p, const StepWindow& window,
                              double tolerance,
                              const std::vector<assessment::VehicleSummaryRow>* at_step,
                              const StepCheckProgress& progress) {
  if (const std::string e = step_check_refusal(p, window); !e.empty())
    throw std::invalid_argument(e);
  if (!(tolerance > 0 && std::isfinite(tolerance)))
    throw std::invalid_argument(fmt::format("expected a tolerance > 0, got {:g}", tolerance));
  const double h = p.options().step;
  const simulation::vehicle::Integrator integrator = p.options().integrator;
  CaseStepCheck base;
  base.step = h;
  base.window = window;
  base.tolerance = tolerance;
  double simulated = 0, wall = 0;
  long long steps = 0;
  const auto run = [&](double step) {
    if (progress) progress(step, 0.0, window.end_s, 0.0);
    StepRun r = run_case_window(p, window, step, integrator, [&](double t, double factor) {
      if (progress) progress(step, t, window.end_s, factor);
    });
    simulated += r.summary.simulated_seconds;
    wall += r.summary.wall_seconds;
    steps += r.summary.steps;
    return r;
  };
  const auto done = [&](CaseStepCheck c) {
    c.simulated_seconds = simulated;
    c.wall_seconds = wall;
    c.steps = steps;
    return c;
  };

  std::vector<assessment::VehicleSummaryRow> own;
  if (!at_step) {
    StepRun r = run(h);
    if (!r.summary.ok()) return done(refused_run(base, h, r.summary));
    own = std::move(r.figures.rows);
    at_step = &own;
  }
  const StepRun half = run(h / 2);
  if (!half.summary.ok()) return done(refused_run(base, h / 2, half.summary));
  CaseStepCheck c = judge_step_figures(h, window, tolerance, *at_step, half.figures, nullptr);
  if (c.converged || !c.largest || !timing_refusal(p.options(), h / 4, window.end_s).empty())
    return done(std::move(c));  // nothing more to learn, or h/4 cannot run
  const StepRun quarter = run(h / 4);
  if (!quarter.summary.ok()) return done(refused_run(base, h / 4, quarter.summary));
  return done(judge_step_figures(h, window, tolerance, *at_step, half.figures, &quarter.figures));
}

std::string step_check_csv(const CaseStepCheck& check) {
  std::string out =
      "position,vehicle,index,unit,value_at_step,value_at_half_step,value_at_quarter_step,"
      "change_pct,change_pct_half_to_quarter\n";
  const auto number = [](double v) {
    return std::isnan(v) ? std::string() : acquisition::format_double(v);
  };
  for (const IndexChange& r : check.rows)
    out += fmt::format("{},{},{},{},{},{},{},{},{}\n", r.position,
                       acquisition::csv_field(r.vehicle), r.index, r.unit, number(r.at_step),
                       number(r.at_half_step), number(r.at_quarter_step), number(100 * r.change),
                       number(100 * r.change_half_to_quarter));
  return out;
}

}  // namespace railval::validation
