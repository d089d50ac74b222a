#include "railval/simulation/vehicle/critical_speed_step_check.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "railval/simulation/vehicle/vehicle_stepping.hpp"

namespace railval::simulation::vehicle {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

double relative_change(double a, double b) {
  if (!std::isfinite(a) || !std::isfinite(b)) return 0.0;  // compared by the verdicts
  return a == b ? 0.0 : std::abs(b - a) / std::abs(a);
}

// Verdicts equal at every decisive speed; the largest change of amplitude
// and frequency where both runs are unstable (a limit cycle's; a
// disturbance's growing transient over its last 100 m has no settled
// amplitude or frequency to converge, so there only the verdicts count).
std::pair<bool, double> compare(const StepRun& a, const StepRun& b, bool limit_cycle) {
  bool agree = a.speeds.size() == b.speeds.size();
  double change = 0.0;
  for (std::size_t i = 0; agree && i < a.speeds.size(); ++i) {
    const DecisiveSpeed &x = a.speeds[i], &y = b.speeds[i];
    agree = x.unstable == y.unstable;
    if (agree && x.unstable && limit_cycle)
      change = std::max({change, relative_change(x.amplitude, y.amplitude),
                         relative_change(x.frequency_hz, y.frequency_hz)});
  }
  return {agree, change};
}

std::string describe(const StepRun& r, const char* alive, const char* dead) {
  std::string text = fmt::format("at {:g} s:", r.step);
  for (const DecisiveSpeed& d : r.speeds) {
    text += fmt::format(" {:.1f} km/h {}", d.speed * 3.6, d.unstable ? alive : dead);
    if (std::isinf(d.amplitude))
      text += " (left its contact table)";
    else if (d.unstable)
      text += std::isnan(d.frequency_hz)
                  ? fmt::format(" ({:.2f} mm)", d.amplitude * 1e3)
                  : fmt::format(" ({:.2f} mm, {:.2f} Hz)", d.amplitude * 1e3, d.frequency_hz);
    text += ',';
  }
  text.pop_back();
  return text;
}

// Runs the decisive speeds at h/2 (and h/4 when h/2 disagrees) with
// `rerun(step, simulated seconds)`, and judges them.
template <class Rerun>
SearchStepCheck check_step(StepRun at_step, double tolerance, bool limit_cycle, Rerun&& rerun) {
  const auto t0 = std::chrono::steady_clock::now();
  double simulated = 0.0;
  std::vector<StepRun> runs{std::move(at_step)};
  runs.push_back(rerun(runs[0].step / 2, simulated));
  SearchStepCheck c = judge_step_runs(runs, tolerance, limit_cycle);
  if (!c.converged) {
    runs.push_back(rerun(runs[0].step / 4, simulated));
    c = judge_step_runs(runs, tolerance, limit_cycle);
  }
  c.simulated_seconds = simulated;
  c.wall_seconds = seconds_since(t0);
  return c;
}

}  // namespace

SearchStepCheck judge_step_runs(const std::vector<StepRun>& runs, double tolerance,
                                bool limit_cycle) {
  if (runs.size() < 2 || runs.size() > 3)
    throw std::invalid_argument("judge_step_runs: expected the runs at h, h/2 and perhaps h/4");
  const char* alive = limit_cycle ? "alive" : "grows";
  const char* dead = limit_cycle ? "dead" : "decays";
  SearchStepCheck c;
  c.tolerance = tolerance;
  c.runs = runs;
  const double h = runs[0].step;
  std::tie(c.verdicts_agree, c.change) = compare(runs[0], runs[1], limit_cycle);
  c.converged = c.verdicts_agree && c.change <= tolerance;
  std::string all;
  for (const StepRun& r : runs) all += (all.empty() ? "" : "; ") + describe(r, alive, dead);
  const std::string what = c.verdicts_agree
                               ? fmt::format("the cycle moves by {:.2g} %", c.change * 100)
                               : std::string("a decisive speed changes its verdict");
  if (c.converged) {
    c.verdict = limit_cycle
                    ? fmt::format("converged within {:.2g} % ({:g} s against {:g} s; {})",
                                  c.change * 100, h, h / 2, all)
                    : fmt::format("converged: every decisive speed keeps its verdict ({:g} s "
                                  "against {:g} s; {})",
                                  h, h / 2, all);
  } else if (runs.size() == 2) {
    c.verdict = fmt::format("not converged at {:g} s: {} between {:g} and {:g} s ({})", h, what,
                            h, h / 2, all);
  } else {
    const auto [agree, change] = compare(runs[1], runs[2], limit_cycle);
    if (agree && change <= tolerance) {
      c.recommended_step = h / 2;
      c.verdict = fmt::format(
          "step too large for this case: use {:g} s ({} between {:g} and {:g} s, {:.2g} % between "
          "{:g} and {:g} s; {})",
          h / 2, what, h, h / 2, change * 100, h / 2, h / 4, all);
    } else {
      c.verdict = fmt::format(
          "not converged down to {:g} s: {} between {:g} and {:g} s and {} between {:g} and "
          "{:g} s ({}): the critical speed depends on the step here",
          h / 4, what, h, h / 2,
          agree ? fmt::format("{:.2g} %", change * 100) : std::string("a verdict changes"), h / 2,
          h / 4, all);
    }
  }
  return c;
}

SearchStepCheck check_limit_cycle_step(const VehicleType& vehicle, const CriticalSpeedOptions& o,
                                       const CriticalSpeedSummary& s, double tolerance) {
  if (!s.found || !s.critical_entry)
    throw std::invalid_argument("check_limit_cycle_step: the search found no critical speed");
  // The decisive speeds: the critical one and, when the search went below
  // it, the next one down (where the cycle died or left its table).
  std::vector<double> speeds{s.speed};
  for (std::size_t i = 0; i + 1 < s.trace.size(); ++i)
    if (s.trace[i].first == s.speed) speeds.push_back(s.trace[i + 1].first);
  StepRun at_step{o.step, {}};
  for (double v : speeds) {
    const auto it = std::find_if(s.trace.begin(), s.trace.end(),
                                 [&](const auto& p) { return p.first == v; });
    const double amplitude = it->second;
    at_step.speeds.push_back({v, v == s.speed, amplitude, v == s.speed ? s.frequency_hz : kNaN});
  }
  return check_step(std::move(at_step), tolerance, true,
                    [&](double step, double& simulated) {
                      CriticalSpeedOptions half = o;
                      half.step = step;
                      VehicleState state = *s.critical_entry;
                      state.has_previous = false;  // Zhai's history belongs to the old step
                      VehicleWorkspace ws(vehicle);
                      StepRun run{step, {}};
                      bool alive = true;  // the chain goes on while the cycle lives
                      for (double v : speeds) {
                        DecisiveSpeed d{v, false, kNaN, kNaN};
                        if (alive) {
                          const CycleResponse r = limit_cycle_response(vehicle, v, half, state, ws);
                          simulated += r.simulated_seconds;
                          d.amplitude = r.amplitude;
                          d.frequency_hz = r.frequency_hz;
                          d.unstable = r.alive(o.alive_amplitude);
                          alive = d.unstable;
                        }
                        run.speeds.push_back(d);
                      }
                      return run;
                    });
}

SearchStepCheck check_disturbance_step(const VehicleType& vehicle, const DisturbanceOptions& o,
                                       const CriticalSpeedSummary& s, double tolerance) {
  if (!s.found)
    throw std::invalid_argument("check_disturbance_step: the search found no critical speed");
  // The bisection's last stable speed (the fastest stable one tried) and
  // its result, the slowest unstable one.
  const auto stable = [&](double amplitude) {
    return std::isfinite(amplitude) && amplitude < o.decayed_fraction * o.kick;
  };
  StepRun at_step{o.step, {}};
  double lo = -1.0, lo_amplitude = 0.0, hi_amplitude = 0.0;
  for (const auto& [v, amplitude] : s.trace) {
    if (stable(amplitude) && v > lo && v < s.speed) std::tie(lo, lo_amplitude) = std::pair{v, amplitude};
    if (v == s.speed) hi_amplitude = amplitude;
  }
  if (lo > 0.0) at_step.speeds.push_back({lo, false, lo_amplitude, kNaN});
  at_step.speeds.push_back({s.speed, true, hi_amplitude, s.frequency_hz});
  std::vector<double> speeds;
  for (const DecisiveSpeed& d : at_step.speeds) speeds.push_back(d.speed);
  return check_step(std::move(at_step), tolerance, false,
                    [&](double step, double& simulated) {
                      DisturbanceOptions half = o;
                      half.step = step;
                      StepRun run{step, {}};
                      for (double v : speeds) {
                        const DisturbanceResponse r = disturbance_response(vehicle, v, half);
                        simulated += o.distance / v;
                        run.speeds.push_back({v, r.unstable(o),
                                              r.diverged ? std::numeric_limits<double>::infinity()
                                                         : r.amplitude,
                                              r.frequency_hz});
                      }
                      return run;
                    });
}

SearchStartCheck check_limit_cycle_start(const VehicleType& vehicle, const CriticalSpeedOptions& o,
                                         const CriticalSpeedSummary& s) {
  SearchStartCheck c;
  CriticalSpeedOptions second = o;
  second.kick = 0.5 * o.kick;
  c.kick = second.kick;
  c.second = nonlinear_critical_speed(vehicle, second);
  const auto where = [](const CriticalSpeedSummary& r) {
    return r.found ? fmt::format("{:.1f} km/h", r.speed * 3.6) : std::string("no cycle");
  };
  c.agrees = s.found == c.second.found &&
             (!s.found || std::abs(s.speed - c.second.speed) <= 0.5 * o.speed_step);
  const std::string both =
      fmt::format("from a {:g} mm kick at {:.1f} km/h: {}; from {:g} mm: {}", o.kick * 1e3,
                  o.speed_max * 3.6, where(s), second.kick * 1e3, where(c.second));
  c.verdict = c.agrees ? "the same from both starts (" + both + ")"
                       : "depends on the start (" + both +
                             "): more than one cycle lives here, and the search follows the one "
                             "its start reaches";
  return c;
}

}  // namespace railval::simulation::vehicle
