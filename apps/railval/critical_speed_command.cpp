// `railval critical-speed`: the lateral stability of one library vehicle on
// straight smooth track by one of critical_speed.hpp's three methods, with
// each speed tried written to a trace CSV (docs/formats.md).

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <memory>
#include <string>

#include "railval/acquisition/atomic_output.hpp"
#include "railval/acquisition/input_error.hpp"
#include "railval/acquisition/number_format.hpp"
#include "railval/cli_ranges.hpp"
#include "railval/commands.hpp"
#include "railval/output_guard.hpp"
#include "railval/simulation/vehicle/critical_speed.hpp"
#include "railval/simulation/vehicle/critical_speed_step_check.hpp"
#include "railval/simulation/vehicle/model_library.hpp"

namespace railval::app {
namespace {

namespace fs = std::filesystem;
namespace sv = simulation::vehicle;
constexpr double kKmh = 1.0 / 3.6;  // m/s per km/h

struct CriticalSpeedCommandOptions {
  std::string vehicle;
  std::string library = (fs::path(RAILVAL_SOURCE_DIR) / "datasets" / "vehicles").string();
  std::string method = "limit-cycle";
  std::string speed_kmh = "36:360";
  double kick_mm = std::nan("");  // method default: limit-cycle 10, disturbance 3
  double step_s = 5e-5;
  double speed_step_kmh = 7.2;
  double run_s = 6.0;
  double distance_m = 600.0;
  std::string output;
  bool check_step = false;
  bool check_start = false;
  double check_tolerance_pct = std::nan("");  // default 5 (with --check-step)
};

// A name of the library, or a vehicle file (a path ending in .toml).
fs::path vehicle_file(const CriticalSpeedCommandOptions& cli) {
  const fs::path given(cli.vehicle);
  if (given.extension() == ".toml") {
    if (!fs::is_regular_file(given))
      throw InputError(fmt::format("{}: no such vehicle file", cli.vehicle));
    return given;
  }
  return sv::find_in_library(cli.library, cli.vehicle);
}

void require_positive(double value, const char* option) {
  if (!(value > 0.0) || !std::isfinite(value))
    throw InputError(fmt::format("{}: expected a positive number, got {}", option, value));
}

void run_critical_speed(const CriticalSpeedCommandOptions& cli) {
  const Interval bracket = parse_interval(cli.speed_kmh, "--speed-kmh");
  if (!(bracket.begin > 0.0))
    throw InputError(fmt::format("--speed-kmh: expected speeds above 0, got {}", cli.speed_kmh));
  require_positive(cli.step_s, "--step-s");
  require_positive(cli.speed_step_kmh, "--speed-step-kmh");
  if (!(cli.run_s >= 2.0) || !std::isfinite(cli.run_s))
    throw InputError(fmt::format(
        "--run-s: expected at least 2 s (the cycle is judged over the last two), got {}",
        cli.run_s));
  require_positive(cli.distance_m, "--distance-m");
  const bool linear = cli.method == "linear";
  const bool limit_cycle = cli.method == "limit-cycle";
  if (!linear && !limit_cycle && cli.method != "disturbance")
    throw InputError(
        fmt::format("--method: expected limit-cycle, disturbance or linear, got '{}'", cli.method));
  if (linear && (cli.check_step || cli.check_start))
    throw InputError(fmt::format(
        "{}: the linear method has no time step and no start (an eigenvalue bisection)",
        cli.check_step ? "--check-step" : "--check-start"));
  if (cli.check_start && !limit_cycle)
    throw InputError("--check-start: only the limit-cycle search has a start to check");
  if (!std::isnan(cli.check_tolerance_pct) && !cli.check_step)
    throw InputError("--check-tolerance-pct: only with --check-step");
  const double tolerance = std::isnan(cli.check_tolerance_pct) ? 5.0 : cli.check_tolerance_pct;
  require_positive(tolerance, "--check-tolerance-pct");
  const double kick_mm = std::isnan(cli.kick_mm) ? (limit_cycle ? 10.0 : 3.0) : cli.kick_mm;
  require_positive(kick_mm, "--kick-mm");
  const fs::path file = vehicle_file(cli);
  check_outputs({{"-o", cli.output}}, {file});

  sv::ContactTableCache cache;
  fmt::print(stderr, "building the contact tables of {} ...\n", cli.vehicle);
  const sv::VehicleType vehicle = sv::load_vehicle_type(file, cache);
  // The vehicle file, its based_on chain, profiles and tables are read now.
  refuse_outputs_over_read_inputs({{"-o", cli.output}});
  // A kick must leave the wheelsets on their contact tables (+-16 mm by
  // default: flange contact and gauge irregularities): beyond them a wheel
  // has no contact at all, the run ends at once and nothing is found.
  for (const sv::WheelsetSpec& w : vehicle.wheelsets)
    for (const auto* table : {w.left.get(), w.right.get()}) {
      const double reach = std::min(-table->grid().lateral_min, table->grid().lateral_max);
      if (!(kick_mm * 1e-3 < reach))
        throw InputError(fmt::format(
            "--kick-mm: expected a kick inside the contact tables' lateral range (below {:g} mm), "
            "got {:g} mm",
            reach * 1e3, kick_mm));
    }
  // One line per speed tried (each is seconds to a minute of simulation).
  const auto report = [&](double v, double value) {
    if (linear)
      fmt::print(stderr, "  {:.1f} km/h: growth {:.4g} 1/s\n", v / kKmh, value);
    else
      fmt::print(stderr, "  {:.1f} km/h: W1 {}\n", v / kKmh,
                 std::isinf(value) ? std::string("left its contact table")
                                   : fmt::format("{:.3f} mm", value * 1e3));
  };

  sv::CriticalSpeedSummary s;
  sv::CriticalSpeedOptions o;
  sv::DisturbanceOptions d;
  if (linear || limit_cycle) {
    o.speed_min = bracket.begin * kKmh;
    o.speed_max = bracket.end * kKmh;
    o.kick = kick_mm * 1e-3;
    o.speed_step = cli.speed_step_kmh * kKmh;
    o.run_time = cli.run_s;
    o.step = cli.step_s;
    o.on_speed = report;
    s = linear ? sv::linear_critical_speed(vehicle, o) : sv::nonlinear_critical_speed(vehicle, o);
  } else {
    d.speed_min = bracket.begin * kKmh;
    d.speed_max = bracket.end * kKmh;
    d.kick = kick_mm * 1e-3;
    d.distance = cli.distance_m;
    d.window = std::min(d.window, cli.distance_m / 2.0);
    d.step = cli.step_s;
    d.on_speed = report;
    s = sv::disturbance_critical_speed(vehicle, d);
  }

  fmt::print("{}: {}\n", vehicle.name, s.brief(cli.method.c_str()));
  // What was tried is kept (the trace), but a search that did not establish
  // its result says why and which start would, and exits 1.
  std::string advice;
  if (!s.found) {
    if (s.trace.empty() || std::isinf(s.trace.front().second))
      advice = fmt::format(
          "the run at {:.1f} km/h left the contact tables before anything was measured (flange "
          "climb, or a step too large): a smaller --step-s or a lower top speed",
          bracket.end);
    else if (limit_cycle && s.decaying_at_top)
      advice = fmt::format(
          "the kick was still decaying at {:.1f} km/h, so no cycle was established there: raise "
          "the top speed, or a larger --kick-mm or a longer --run-s",
          bracket.end);
    else if (limit_cycle)
      advice = fmt::format("no cycle of 1 mm lives at {:.1f} km/h: raise the top speed or the kick",
                           bracket.end);
    else if (s.trace.size() == 1)
      advice = fmt::format("stable at the top of the bracket, {:.1f} km/h: raise it", bracket.end);
    else
      advice = fmt::format(
          "unstable at the bottom of the bracket, {:.1f} km/h: lower it (or a smaller --step-s)",
          bracket.begin);
  }
  if (!cli.output.empty()) {
    acquisition::write_file_atomically(cli.output, sv::critical_speed_trace_csv(s, linear));
    fmt::print("written: {} (the speeds tried)\n", cli.output);
  }
  if (!advice.empty()) throw std::runtime_error("no critical speed established: " + advice);

  // The checks: a result that moves with the step or the start is said to,
  // and is not established (exit 1).
  std::string failed;
  if (cli.check_step) {
    fmt::print(stderr, "step check: the decisive speeds again at {:g} s ...\n", cli.step_s / 2);
    const sv::SearchStepCheck c =
        limit_cycle ? sv::check_limit_cycle_step(vehicle, o, s, tolerance * 1e-2)
                    : sv::check_disturbance_step(vehicle, d, s, tolerance * 1e-2);
    fmt::print("step check: {} [{:.1f} s simulated, {:.1f} s wall]\n", c.verdict,
               c.simulated_seconds, c.wall_seconds);
    if (!c.converged) failed = "the result depends on the step";
  }
  if (cli.check_start) {
    fmt::print(stderr, "start check: the search again from a {:g} mm kick ...\n", kick_mm / 2);
    const sv::SearchStartCheck c = sv::check_limit_cycle_start(vehicle, o, s);
    fmt::print("start check: {} [{:.1f} s simulated, {:.1f} s wall]\n", c.verdict,
               c.second.simulated_seconds, c.second.wall_seconds);
    if (!c.agrees) failed += std::string(failed.empty() ? "" : " and ") + "the result depends on the start";
  }
  if (!failed.empty())
    throw std::runtime_error("critical speed not established: " + failed + " (above)");
}

}  // namespace

void add_critical_speed_command(CLI::App& app) {
  auto cli = std::make_shared<CriticalSpeedCommandOptions>();
  CLI::App* sub = app.add_subcommand(
      "critical-speed",
      "Lateral stability of one vehicle on straight smooth track: the lowest speed at which a "
      "hunting cycle lives (limit-cycle), at which a lateral kick of the leading wheelset no "
      "longer decays (disturbance), or at which the linearised model has an unstable mode "
      "(linear).\nExample: railval critical-speed C70-empty -o trace.csv");
  sub->add_option("vehicle", cli->vehicle, "a library vehicle's name, or a vehicle file (.toml)")
      ->required();
  sub->add_option("--library", cli->library, "vehicle library folder")->capture_default_str();
  sub->add_option("--method", cli->method, "limit-cycle, disturbance or linear")
      ->capture_default_str();
  sub->add_option("--speed-kmh", cli->speed_kmh,
                  "bracket LO:HI in km/h (limit-cycle: followed down from HI)")
      ->capture_default_str();
  sub->add_option("--kick-mm", cli->kick_mm,
                  "initial lateral offset in mm: every wheelset (limit-cycle, default 10) or "
                  "the leading one (disturbance, default 3)");
  sub->add_option("--step-s", cli->step_s, "time step in s (Zhai)")->capture_default_str();
  sub->add_option("--speed-step-kmh", cli->speed_step_kmh, "limit-cycle: speed decrement")
      ->capture_default_str();
  sub->add_option("--run-s", cli->run_s, "limit-cycle: seconds run at each speed")
      ->capture_default_str();
  sub->add_option("--distance-m", cli->distance_m, "disturbance: metres run at each speed")
      ->capture_default_str();
  sub->add_option("-o,--output", cli->output, "trace CSV: one row per speed tried");
  sub->add_flag("--check-step", cli->check_step,
                "rerun the search's decisive speeds at half the step (a quarter when half "
                "disagrees) and say whether the result holds; exit 1 when it does not");
  sub->add_option("--check-tolerance-pct", cli->check_tolerance_pct,
                  "--check-step: largest change of the cycle's amplitude and frequency, in % "
                  "(default 5)");
  sub->add_flag("--check-start", cli->check_start,
                "limit-cycle: the search again from half the kick; exit 1 when it ends "
                "elsewhere (more than one cycle lives)");
  sub->footer(
      "limit-cycle: alive while W1's half peak-to-peak over the last second exceeds 1 mm.\n"
      "disturbance: stable when W1's motion over the last 100 m is below a tenth of the kick;\n"
      "  bisection to 0.9 km/h. linear: bisection to 0.36 km/h.\n"
      "Columns: speed_kmh,speed_m_per_s, then w1_amplitude_mm,diverged (1: left its contact\n"
      "table, amplitude empty) or, for linear, growth_per_s (> 0: unstable).\n"
      "--check-step: limit-cycle reruns the critical speed and the next one down from the\n"
      "  state the search entered them with (2 x 2 x --run-s simulated at half the step, ~4x\n"
      "  the cost of those two speeds); disturbance reruns the last stable and unstable speeds\n"
      "  (~4x two speeds). Converged when every decisive speed keeps its verdict and the\n"
      "  cycle's amplitude and frequency move within the tolerance; otherwise a quarter step\n"
      "  decides between 'use HALF s' and 'not converged'.\n"
      "--check-start: the whole search again (its cost once more).\n"
      "Example: railval critical-speed C70-loaded --check-step --check-start");
  sub->callback([cli] { run_critical_speed(*cli); });
}

}  // namespace railval::app
