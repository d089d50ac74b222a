// `railval simulate`: a case (one library vehicle or a formation) over its
// line (docs/formats.md "Simulation case"), written as a record that
// `railval assess` reads like a converted field record.

#include <fmt/format.h>

#include <array>
#include <cmath>
#include <filesystem>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>

#include "railval/acquisition/atomic_output.hpp"
#include "railval/acquisition/input_error.hpp"
#include "railval/acquisition/progress.hpp"
#include "railval/acquisition/record_io.hpp"
#include "railval/cli_ranges.hpp"
#include "railval/commands.hpp"
#include "railval/output_guard.hpp"
#include "railval/simulation/case/run_case.hpp"
#include "railval/simulation/vehicle/model_library.hpp"
#include "railval/validation/case_step_check.hpp"

namespace railval::app {
namespace {

namespace fs = std::filesystem;
namespace sv = simulation::vehicle;

struct SimulateOptions {
  std::string case_file;
  std::string output;
  std::string library = (fs::path(RAILVAL_SOURCE_DIR) / "datasets" / "vehicles").string();
  std::string couplers = (fs::path(RAILVAL_SOURCE_DIR) / "datasets" / "couplers").string();
  unsigned threads = 0;
  // --check-step: the window rerun at h/2 (and h/4), case_step_check.hpp.
  bool check_step = false;
  std::string check_window;  // "T0:T1" [s]; empty: the whole run
  double check_tolerance_pct = 5.0;
  std::string check_output;        // CHECK.csv; empty: none
  std::string check_option_given;  // the first of --check-window/-tolerance-pct/-output given
};

// The check's window: --check-window (parsed before the case is read)
// within [0, D], or the whole run.
validation::StepWindow check_window(const std::optional<Interval>& given,
                                    const simulation::PreparedCase& p) {
  validation::StepWindow w{0.0, p.options().duration};
  if (given) w = {given->begin, given->end};
  if (const std::string e = validation::step_check_refusal(p, w); !e.empty())
    throw_input_error({"command line", 0, "--check-window"}, e);
  return w;
}

// Reruns the window at h/2 (h/4) after the main run; the figures at h come
// from the main run's window. Progress on stderr as the main run's.
validation::CaseStepCheck run_step_check(
    const SimulateOptions& cli, const simulation::PreparedCase& prepared,
    const validation::StepWindow& window,
    const std::vector<assessment::VehicleSummaryRow>& at_step) {
  std::optional<acquisition::Progress> bar;
  double current = 0.0;
  const validation::CaseStepCheck check = validation::check_case_step(
      prepared, window, cli.check_tolerance_pct / 100, &at_step,
      [&](double step, double t, double end, double factor) {
        if (!bar || step != current) {
          if (bar) bar->finish();
          bar.emplace(fmt::format("check at {:g} s", step),
                      acquisition::Progress::terminal_or_log());
          current = step;
        }
        bar->update(t / end,
                    fmt::format("{:.2f} s of {:g} s simulated, {:.2f}x real time", t, end, factor));
      });
  if (bar) bar->finish();
  return check;
}

void list_vehicles(const SimulateOptions& cli) {
  for (const sv::LibraryEntry& e : sv::list_library(cli.library))
    fmt::print("{:<24} {:<16} {}\n", e.name, e.template_name, e.description);
}

void run_simulate(const SimulateOptions& cli) {
  const fs::path output(cli.output);
  acquisition::record_format_for(output);  // refuses an unknown extension before the run
  if (!cli.check_step && !cli.check_option_given.empty())
    throw_input_error({"command line", 0, cli.check_option_given},
                      "expected --check-step with it (it sets the step check)");
  if (!(cli.check_tolerance_pct > 0 && std::isfinite(cli.check_tolerance_pct)))
    throw_input_error({"command line", 0, "--check-tolerance-pct"},
                      fmt::format("expected a tolerance > 0 %, got {:g}", cli.check_tolerance_pct));
  const fs::path check_csv(cli.check_output);
  if (!cli.check_output.empty() && check_csv.extension() != ".csv")
    throw_input_error({"command line", 0, "--check-output"},
                      fmt::format("expected a .csv file, got '{}'", cli.check_output));
  std::optional<Interval> given_window;
  if (!cli.check_window.empty()) given_window = parse_interval(cli.check_window, "--check-window");
  const std::array<OutputPath, 2> outputs{{{"-o", output}, {"--check-output", check_csv}}};
  check_outputs(outputs, {fs::path(cli.case_file)});
  const simulation::SimulationCase c = simulation::read_simulation_case(cli.case_file, cli.library);

  sv::ContactTableCache cache;
  fmt::print(stderr, "building the vehicles and contact tables of {} ...\n",
             c.is_train() ? c.formation : c.vehicle);
  const simulation::PreparedCase prepared =
      simulation::prepare_case(c, {cli.library, cli.couplers, cli.threads, {}}, cache);
  if (c.is_train())
    fmt::print(stderr, "{} vehicles, {:.1f} t, {} contact tables shared by all\n",
               prepared.model().vehicles.size(), prepared.model().total_mass() * 1e-3,
               cache.size());
  // Everything the run reads is read now: the case, vehicle files, profiles, irregularities.
  refuse_outputs_over_read_inputs(outputs);
  std::optional<validation::StepWindow> window;
  if (cli.check_step)
    window = check_window(given_window, prepared);  // before the run: refused early

  // More than 2 GB of values: say so before the run (a [record] list or a
  // longer output interval keeps less).
  const double bytes = simulation::train::record_bytes(prepared.header(), prepared.options());
  if (bytes > 2e9)
    fmt::print(stderr,
               "warning: this run writes about {:.1f} GB ({} channels, {:g} s at {:g} s); "
               "[record] vehicles = [...] or a longer output_interval_s keeps less\n",
               bytes * 1e-9, prepared.header().channels.size(), prepared.options().duration,
               prepared.options().output_interval);
  const std::unique_ptr<acquisition::RecordWriter> writer =
      acquisition::create_record(output, prepared.header());
  // --check-step: the main run's rows in the window are assessed as they are
  // written (the figures at h), so the check reruns only h/2 (and h/4).
  std::optional<validation::WindowAssessment> at_step;
  std::optional<validation::TeeWriter> tee;
  if (window) {
    at_step.emplace(prepared, *window,
                    fmt::format("{} at step {:g} s", cli.case_file, prepared.options().step));
    tee.emplace(*writer, at_step->writer());
  }
  acquisition::RecordWriter& sink = tee ? static_cast<acquisition::RecordWriter&>(*tee) : *writer;
  // Off a terminal (a log, a batch job): a start line and one per tenth.
  acquisition::Progress progress("simulate", acquisition::Progress::terminal_or_log());
  const double duration = prepared.options().duration;
  const simulation::train::TrainRunSummary summary =
      simulation::run_case(prepared, sink, [&](double t, double factor) {
        progress.update(t / duration, fmt::format("{:.2f} s of {:g} s simulated, {:.2f}x real time",
                                                  t, duration, factor));
      });
  progress.finish();
  fmt::print("{}: {}\n{}\n", c.title,
             c.is_train() ? c.formation : prepared.model().vehicles[0].type->name, summary.brief());
  // Never a partial or invalid record: the writer removes its temporary
  // file unless committed.
  if (!summary.ok()) throw std::runtime_error("simulation failed; no output written");
  writer->commit();
  fmt::print("written: {}\n", cli.output);
  if (!window) return;

  const validation::CaseStepCheck check =
      run_step_check(cli, prepared, *window, at_step->finish().rows);
  fmt::print("step check: {}\n", check.verdict);
  // Steps are the cost (2 T1/D of the main run's when converged, 6 T1/D when not).
  fmt::print(
      "step check cost: {} steps, {:.2f}x the main run's {}; {:.3f} s simulated in {:.2f} s "
      "wall (main run {:.2f} s)\n",
      check.steps, summary.steps > 0 ? double(check.steps) / double(summary.steps) : 0.0,
      summary.steps, check.simulated_seconds, check.wall_seconds, summary.wall_seconds);
  if (!cli.check_output.empty()) {
    acquisition::write_file_atomically(check_csv, validation::step_check_csv(check));
    fmt::print("written: {}\n", cli.check_output);
  }
  // The record stays: the run is valid at the case's step; the step is what failed.
  if (!check.converged)
    throw std::runtime_error(fmt::format(
        "step check failed: {}; the record {} is written (a valid run at the case's step {:g} s)",
        check.verdict, cli.output, prepared.options().step));
}

}  // namespace

void add_simulate_command(CLI::App& app) {
  auto cli = std::make_shared<SimulateOptions>();
  CLI::App* sub = app.add_subcommand(
      "simulate",
      "Simulate one vehicle of the model library, or a train given as a formation, over a case's "
      "line and write the wheel-rail forces, carbody accelerations, body motions (and coupler "
      "forces) as a record that `railval assess` reads.\n"
      "Example: railval simulate datasets/cases/crh380b_class5_straight.toml -o out/crh380b.h5");
  sub->add_option("CASE.toml", cli->case_file, "simulation case (TOML, docs/formats.md)")
      ->required();
  sub->add_option("-o,--output", cli->output, "output record (.h5, .hdf5 or .csv)")->required();
  sub->add_option("--library", cli->library, "vehicle library folder")->capture_default_str();
  sub->add_option("--couplers", cli->couplers, "coupler library folder")->capture_default_str();
  sub->add_option("--threads", cli->threads, "threads stepping the vehicles (0: every core)")
      ->capture_default_str();
  sub->add_flag("--check-step", cli->check_step,
                "after the run, rerun the check window at half the step (and a quarter when "
                "they differ) and print whether the indices changed within the tolerance; exit 1 "
                "when not (the record is written all the same)");
  CLI::Option* window = sub->add_option(
      "--check-window", cli->check_window,
      "T0:T1 [s]: the rows the step check compares (default: the whole run 0:duration)");
  CLI::Option* tolerance =
      sub->add_option("--check-tolerance-pct", cli->check_tolerance_pct,
                      "largest relative change of an index from h to h/2 accepted [%]")
          ->capture_default_str();
  CLI::Option* check_output =
      sub->add_option("--check-output", cli->check_output,
                      "CHECK.csv: each vehicle's index at h, h/2 (h/4) and the changes [%]");
  // Runs while the command line is parsed (after --library, before the
  // check for CASE.toml and -o) and ends the command like --help does.
  sub->add_flag_callback(
      "--list-vehicles",
      [cli] {
        list_vehicles(*cli);
        throw CLI::Success();
      },
      "list the vehicles of --library and exit");
  sub->footer(
      "The case names a library vehicle or a formation, the line, irregularities, speed and\n"
      "step (docs/formats.md, \"Simulation case\"); its paths are relative to it. Progress goes\n"
      "to stderr: a bar on a terminal, a few lines in a log.\n\n"
      "--check-step reruns the case from 0 to the window's end T1 at h/2 (h the case's step)\n"
      "and compares each vehicle's largest Q/P, dP/P, H, Sperling, wheel lift over the window\n"
      "with the main run's (relative change, floors 0.05, 1 kN, 0.01 s); when they differ by\n"
      "more than the tolerance, also at h/4. Verdict on stdout: \"converged within X %\",\n"
      "\"step too large for this case: use h/2 s\" or \"not converged down to h/4 s\"; exit 0\n"
      "when converged, else 1 (the record is still written: a valid run at the case's step).\n"
      "Cost: 2 T1/D of the main run (D its duration) when converged, 6 T1/D when not.\n\n"
      "Examples:\n"
      "  railval simulate --list-vehicles\n"
      "  railval simulate datasets/cases/crh380b_r600_deficiency.toml -o out/crh380b_r600.h5\n"
      "  railval assess out/crh380b_r600.h5 --vehicle-class passenger --static-axle-load-kN 114.3 "
      "\\\n      -o out/crh380b_r600_indices.csv\n"
      "  railval simulate datasets/cases/crh380b_class5_straight.toml -o out/crh380b.h5 "
      "--check-step \\\n      --check-window 5:10 --check-output out/crh380b_step_check.csv\n");
  sub->callback([cli, window, tolerance, check_output] {
    for (const auto& [option, name] :
         {std::pair{window, "--check-window"}, std::pair{tolerance, "--check-tolerance-pct"},
          std::pair{check_output, "--check-output"}})
      if (option->count() > 0 && cli->check_option_given.empty()) cli->check_option_given = name;
    run_simulate(*cli);
  });
}

}  // namespace railval::app
