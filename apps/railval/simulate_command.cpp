// `railval simulate`: a case (one library vehicle or a formation) over its
// line (docs/formats.md "Simulation case"), written as a record that
// `railval assess` reads like a converted field record.

#include <fmt/format.h>

#include <filesystem>
#include <memory>
#include <stdexcept>
#include <string>

#include "railval/acquisition/atomic_output.hpp"
#include "railval/acquisition/progress.hpp"
#include "railval/acquisition/record_io.hpp"
#include "railval/commands.hpp"
#include "railval/output_guard.hpp"
#include "railval/simulation/case/run_case.hpp"
#include "railval/simulation/vehicle/model_library.hpp"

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
};

void list_vehicles(const SimulateOptions& cli) {
  for (const sv::LibraryEntry& e : sv::list_library(cli.library))
    fmt::print("{:<24} {:<16} {}\n", e.name, e.template_name, e.description);
}

void run_simulate(const SimulateOptions& cli) {
  const fs::path output(cli.output);
  acquisition::record_format_for(output);  // refuses an unknown extension before the run
  check_outputs({{"-o", output}}, {fs::path(cli.case_file)});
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
  refuse_outputs_over_read_inputs({{"-o", output}});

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
  // Off a terminal (a log, a batch job): a start line and one per tenth.
  acquisition::Progress progress("simulate", acquisition::Progress::terminal_or_log());
  const double duration = prepared.options().duration;
  const simulation::train::TrainRunSummary summary =
      simulation::run_case(prepared, *writer, [&](double t, double factor) {
        progress.update(t / duration, fmt::format("{:.2f} s of {:g} s simulated, {:.2f}x real time",
                                                  t, duration, factor));
      });
  progress.finish();
  fmt::print("{}: {}\n{}\n", c.title, c.is_train() ? c.formation : prepared.model().vehicles[0].type->name,
             summary.brief());
  // Never a partial or invalid record: the writer removes its temporary
  // file unless committed.
  if (!summary.ok()) throw std::runtime_error("simulation failed; no output written");
  writer->commit();
  fmt::print("written: {}\n", cli.output);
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
      "Examples:\n"
      "  railval simulate --list-vehicles\n"
      "  railval simulate datasets/cases/crh380b_r600_deficiency.toml -o out/crh380b_r600.h5\n"
      "  railval assess out/crh380b_r600.h5 --vehicle-class passenger --static-axle-load-kN 114.3 "
      "\\\n      -o out/crh380b_r600_indices.csv\n");
  sub->callback([cli] { run_simulate(*cli); });
}

}  // namespace railval::app
