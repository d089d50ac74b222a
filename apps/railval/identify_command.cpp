// `railval identify SETUP.toml -o RESULT.toml [--fitted-vehicle OUT.toml]
// [--report OUT.html]`: the setup's parameters fitted so that the theory
// reproduces its test records (docs/formats.md "Identification setup",
// "Identification result"), on a pool of threads or over MPI ranks.

#include <fmt/format.h>
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <map>
#include <stdexcept>
#include <memory>
#include <string>
#include <vector>

#include "railval/acquisition/atomic_output.hpp"
#include "railval/acquisition/input_error.hpp"
#include "railval/commands.hpp"
#include "railval/output_guard.hpp"
#include "railval/reports/identification_report.hpp"
#include "railval/validation/identification.hpp"
#include "railval/validation/identification_result.hpp"
#include "railval/validation/identification_setup.hpp"
#include "railval/validation/task_executor.hpp"

namespace railval::app {
namespace {

namespace fs = std::filesystem;
namespace va = railval::validation;

struct IdentifyCli {
  std::string setup;
  std::string output;
  std::vector<std::string> fitted_vehicles;  // FILE, or TYPE=FILE per fitted type
  std::string report;
  std::string library = (fs::path(RAILVAL_SOURCE_DIR) / "datasets" / "vehicles").string();
  std::string couplers = (fs::path(RAILVAL_SOURCE_DIR) / "datasets" / "couplers").string();
  unsigned jobs = 1;
};

// One --fitted-vehicle value: TYPE=FILE, or a bare FILE (type empty).
struct FittedOutput {
  std::string given, type;
  fs::path file;
};

std::vector<FittedOutput> fitted_outputs(const IdentifyCli& cli) {
  std::vector<FittedOutput> out;
  for (const std::string& v : cli.fitted_vehicles) {
    const std::size_t eq = v.find('=');
    out.push_back(eq == std::string::npos ? FittedOutput{v, {}, v}
                                          : FittedOutput{v, v.substr(0, eq), v.substr(eq + 1)});
  }
  return out;
}

// The files by fitted type: a bare FILE needs a single fitted type; a type
// not fitted, or given twice, is refused.
std::map<std::string, fs::path> fitted_files(const std::vector<FittedOutput>& outputs,
                                             const std::vector<std::string>& types) {
  std::map<std::string, fs::path> out;
  for (const FittedOutput& o : outputs) {
    std::string type = o.type;
    if (type.empty()) {
      if (types.size() != 1)
        throw InputError(fmt::format("--fitted-vehicle {}: several types are fitted ({}): expected "
                                     "TYPE=FILE for each",
                                     o.given, fmt::join(types, ", ")));
      type = types.front();
    }
    if (std::find(types.begin(), types.end(), type) == types.end())
      throw InputError(fmt::format("--fitted-vehicle {}: expected a fitted type ({}), got '{}'",
                                   o.given, fmt::join(types, ", "), type));
    if (!out.emplace(type, o.file).second)
      throw InputError(fmt::format("--fitted-vehicle {}: expected each fitted type once, got {} "
                                   "again",
                                   o.given, type));
  }
  return out;
}

void run_identify(const IdentifyCli& cli) {
  va::MpiSession mpi;  // first: a rank started by mpirun joins the others
  const bool root = mpi.is_root();
  const std::vector<FittedOutput> fitted_given = fitted_outputs(cli);
  std::vector<OutputPath> outputs{{"-o", fs::path(cli.output)}, {"--report", fs::path(cli.report)}};
  for (const FittedOutput& f : fitted_given) outputs.push_back({"--fitted-vehicle", f.file});
  if (root) check_outputs(outputs, {fs::path(cli.setup)});
  const va::IdentificationSetup setup = va::read_identification_setup(cli.setup);
  va::IdentificationOptions o;
  o.library_dir = cli.library;
  o.couplers_dir = cli.couplers;
  o.threads = cli.jobs;
  if (root) fmt::print(stderr, "reading the runs, the vehicles and the test records ...\n");
  const va::Identification id(setup, o);
  if (root) refuse_outputs_over_read_inputs(outputs);
  const std::map<std::string, fs::path> fitted = fitted_files(fitted_given, id.fitted().fitted_types());
  if (root)
    fmt::print(stderr, "{} parameters, {} runs, {} residuals in {} groups{}\n",
               id.fitted().fit_parameters().size(), setup.runs.size(), id.residual_count(),
               id.groups().size(),
               mpi.active() ? fmt::format(", {} MPI ranks x {} threads", mpi.size(), cli.jobs)
                            : fmt::format(", {} threads", cli.jobs));

  const bool terminal = isatty(fileno(stderr)) != 0;
  const va::FitProgressFn progress = [&](const va::FitProgress& p) {
    const std::string line = fmt::format("start {} {:<14} iteration {:>3}  cost {:.6g}  {} evaluations",
                                         p.start + 1, p.stage, p.iteration, p.cost, p.evaluations);
    if (terminal)
      fmt::print(stderr, "\r{:<90}", line);
    else
      fmt::print(stderr, "{}\n", line);
  };
  const va::IdentificationOutcome outcome = id.fit(mpi, root ? progress : va::FitProgressFn{});
  if (!root) return;
  if (terminal) fmt::print(stderr, "\n");
  const va::FitSummary& f = outcome.fit;
  if (!f.usable)
    throw std::runtime_error(fmt::format("the fit gave no usable solution: {}", f.termination));
  fmt::print("{}\n{}", f.brief(), va::estimates_text(id, f));
  acquisition::write_file_atomically(cli.output, va::identification_result_toml(id, outcome));
  fmt::print("written: {}\n", cli.output);
  // The last iterate of a fit that did not converge is kept (converged =
  // false) for a restart from it, but nothing is built on it.
  if (!va::converged(f))
    throw std::runtime_error(fmt::format(
        "the fit did not converge ({}): {} holds the last iterate; raise [solver] max_iterations "
        "or start from it; no fitted vehicle or report written",
        f.termination, cli.output));
  for (const auto& [type, file] : fitted) {
    acquisition::write_file_atomically(file, va::fitted_vehicle_toml(id.fitted(), type, f, file));
    fmt::print("fitted vehicle {}: {}\n", type, file.string());
  }
  if (!cli.report.empty()) {
    std::vector<double> start, estimate;
    for (const va::ParameterEstimate& e : f.parameters) {
      start.push_back(e.start);
      estimate.push_back(e.estimate);
    }
    fmt::print(stderr, "simulating the start and the estimate for the report ...\n");
    reports::identification_report(
        setup.title.empty() ? fmt::format("Identification: {}", cli.setup) : setup.title, id,
        outcome, id.theory_beside_tests(start), id.theory_beside_tests(estimate),
        {{"setup", cli.setup}, {"runs", std::to_string(setup.runs.size())}})
        .write(cli.report);
    fmt::print("report: {}\n", cli.report);
  }
}

}  // namespace

void add_identify_command(CLI::App& app) {
  auto cli = std::make_shared<IdentifyCli>();
  CLI::App* sub = app.add_subcommand(
      "identify",
      "Fit uncertain vehicle parameters (Ceres Solver) so that the simulated runs reproduce the "
      "test records: estimates with standard errors, correlations and identifiability warnings");
  sub->add_option("SETUP.toml", cli->setup, "identification setup (docs/formats.md)")->required();
  sub->add_option("-o,--output", cli->output, "RESULT.toml")->required();
  sub->add_option("--fitted-vehicle", cli->fitted_vehicles,
                  "write a variant vehicle file (based_on the library's) with the estimates: "
                  "FILE when one type is fitted, else TYPE=FILE, repeated");
  sub->add_option("--report", cli->report, "also write an HTML report");
  sub->add_option("-j,--jobs", cli->jobs, "simulations at a time in this process")
      ->capture_default_str()
      ->check(CLI::PositiveNumber);
  sub->add_option("--library", cli->library, "vehicle library folder")->capture_default_str();
  sub->add_option("--couplers", cli->couplers, "coupler library folder")->capture_default_str();
  sub->footer(
      "Over MPI: mpirun -n 4 railval identify SETUP.toml -o RESULT.toml (each rank runs -j "
      "simulations at a time).\n\n"
      "Example:\n"
      "  railval identify datasets/identification/crh380b_r600.toml -o out/crh380b_fit.toml "
      "--fitted-vehicle out/crh380b_fitted.toml --report out/crh380b_fit.html -j 2\n");
  sub->callback([cli] { run_identify(*cli); });
}

}  // namespace railval::app
