// `railval demo`: the whole chain on the bundled data, into out/demo/:
//   1. theory: the demo campaign (datasets/campaigns/demo.toml: a locomotive
//      and four C70 wagons, two groups, traction and emergency braking)
//      simulated and assessed with the library's vehicles;
//   2. field test: the same runs with the wagons' "true" parameters (three
//      estimates of the library changed; the truth written beside it);
//   3. instrumentation: two wagons' wheelsets carry strain bridges whose
//      calibration has cross-talk (the synthetic generator's); the static
//      calibration is fitted from its load steps;
//   4. strain records of each field run, two repeats with their own noise;
//   5. railval compare: converted from strain, assessed, set beside the theory;
//   6. the HTML report;
//   7. railval identify: the three changed parameters fitted to one field
//      run's records of both instrumented wagons, estimate +- standard error
//      printed beside the truth.
// Every stage's files are left for the commands to rerun on
// (`railval compare out/demo/field/compare.toml -o ...`).

#include <fmt/format.h>

#include <filesystem>
#include <memory>
#include <string>
#include <thread>
#include <utility>

#include "railval/acquisition/atomic_output.hpp"
#include "railval/acquisition/record_io.hpp"
#include "railval/calibration/calibration_toml.hpp"
#include "railval/calibration/fit.hpp"
#include "railval/commands.hpp"
#include "railval/datasets/strain_from_forces.hpp"
#include "railval/datasets/synthetic_test.hpp"
#include "railval/output_guard.hpp"
#include "railval/reports/campaign_report.hpp"
#include "railval/reports/comparison_report.hpp"
#include "railval/validation/campaign.hpp"
#include "railval/validation/campaign_runner.hpp"
#include "railval/validation/compare_manifest.hpp"
#include "railval/validation/comparison.hpp"
#include "railval/validation/identification.hpp"
#include "railval/validation/identification_result.hpp"
#include "railval/validation/identification_setup.hpp"
#include "railval/validation/vehicle_record.hpp"

namespace railval::app {
namespace {

namespace fs = std::filesystem;
namespace va = railval::validation;

struct DemoOptions {
  fs::path campaign = fs::path(RAILVAL_SOURCE_DIR) / "datasets" / "campaigns" / "demo.toml";
  fs::path library = fs::path(RAILVAL_SOURCE_DIR) / "datasets" / "vehicles";
  fs::path couplers = fs::path(RAILVAL_SOURCE_DIR) / "datasets" / "couplers";
  fs::path out_dir = "out/demo";
  unsigned jobs = 0;  // 0: one run per core
};

// The field test's truth: three of the C70's estimates (datasets/vehicles/
// c70_loaded.toml) set otherwise on the four wagons, values within the
// ranges the file's comments give.
struct TruthChange {
  const char* path;
  double library, truth;
  const char* what;
};
constexpr TruthChange kTruth[] = {
    {"wedges.friction_coefficient", 0.30, 0.36, "wedge on column wear plate (0.3-0.4)"},
    {"spring_nest.stiffness_N_per_m[3]", 1.5e6, 1.8e6, "first-stage vertical nest stiffness"},
    {"centre_plate.friction_coefficient", 0.15, 0.18, "centre plate (0.1-0.2)"},
};
constexpr int kInstrumented[] = {1, 3};  // wagon positions with strain-gauge wheelsets
constexpr int kRepeats = 2;              // field runs of each condition
constexpr double kCalibratedWheelLoad_kN = 115.0;  // the loaded C70's wheel: the rig's range

toml::array truth_overrides() {
  toml::table parameters;
  for (const TruthChange& t : kTruth) parameters.insert(t.path, t.truth);
  toml::table override_table;
  override_table.insert("positions", toml::array{1, 2, 3, 4});
  override_table.insert("parameters", std::move(parameters));
  toml::array out;
  out.push_back(std::move(override_table));
  return out;
}

// The identification of stage 7: the three parameters tied across the
// loaded and the empty wagon (the truth changed both), from run `run`'s
// first field repeat on both instrumented wagons. The blocks are statistical
// or quasi-static because the wagons' fine time histories are chaotic
// (docs/validation.md, "Identification"): carbody acceleration band powers
// (bounce and sway: nest stiffness, wedge damping) and the quasi-static
// wheel forces of the curve (the centre plate's yaw friction). Few
// iterations keep the demo short; the termination says whether it converged.
std::string identification_setup(const fs::path& campaign, const std::string& run,
                                 const fs::path& field_dir) {
  std::string out = fmt::format(
      "# Written by railval demo: the field test's truth parameters fitted to its records.\n"
      "# railval identify {} -o result.toml --report identification.html\n"
      "title = \"railval demo: the field test's wagon parameters identified\"\n\n",
      (field_dir.parent_path() / "identification" / "setup.toml").string());
  const char* bounds[] = {"lower = 0.2\nupper = 0.5", "lower = 1.0e6\nupper = 2.5e6",
                          "lower = 0.08\nupper = 0.30"};
  for (std::size_t k = 0; k < std::size(kTruth); ++k)
    out += fmt::format(
        "[[parameter]]\npath = \"{}\"\nvehicles = [\"C70-loaded\", \"C70-empty\"]\n{}\n"
        "relative_step = 0.05   # wide: the responses scatter at small parameter steps\n\n",
        kTruth[k].path, bounds[k]);
  out += fmt::format("[[run]]\nname = \"{}\"\ncampaign = \"{}\"\ncampaign_run = \"{}\"\n\n", run,
                     fs::absolute(campaign).string(), run);
  for (const int position : kInstrumented)
    out += fmt::format(
        "[[run.test]]\nname = \"V{}\"\nrecord = \"{}\"\ncalibration = \"{}\"\nposition = {}\n\n",
        position, fs::absolute(field_dir / fmt::format("{}_V{}_run1.csv", run, position)).string(),
        fs::absolute(field_dir / fmt::format("calibration_V{}.toml", position)).string(), position);
  for (const char* channel : {"CB1.B1.acc_z", "CB1.B2.acc_z"})
    out += fmt::format("[[residual]]\nkind = \"spectrum\"\nchannel = \"{}\"\n"
                       "bands_Hz = [[1.0, 2.0], [2.0, 4.0], [4.0, 8.0]]\nsigma_dB = 1.0\n\n",
                       channel);
  out += "[[residual]]\nkind = \"spectrum\"\nchannel = \"CB1.acc_y\"\n"
         "bands_Hz = [[0.5, 1.0], [1.0, 2.0], [2.0, 4.0]]\nsigma_dB = 1.0\n\n"
         "[[residual]]\nkind = \"time_history\"\n"
         "channels = [\"W1.L.Q_kN\", \"W1.R.Q_kN\", \"W2.L.Q_kN\", \"W2.R.Q_kN\", "
         "\"W3.L.Q_kN\", \"W3.R.Q_kN\", \"W4.L.Q_kN\", \"W4.R.Q_kN\"]\n"
         "step = 10.0\nlowpass_Hz = 0.5\nsigma = 2.0\n\n"
         "[solver]\nmax_iterations = 8\n";
  return out;
}

std::string truth_text() {
  std::string out =
      "# The demo's field-test truth: the parameters the \"field\" runs were\n"
      "# simulated with on wagons 1-4, beside the library's values.\n";
  for (const TruthChange& t : kTruth)
    out += fmt::format("[\"{}\"]\nlibrary = {}\ntruth = {}\nnote = \"{}\"\n\n", t.path, t.library,
                       t.truth, t.what);
  return out;
}

va::CampaignSummary run_stage(const va::Campaign& c, const fs::path& out, const DemoOptions& o) {
  va::CampaignOptions options;
  options.library_dir = o.library;
  options.couplers_dir = o.couplers;
  const unsigned cores = std::max(1u, std::thread::hardware_concurrency());
  options.jobs = o.jobs > 0 ? o.jobs : cores;
  options.threads_per_run = 1;
  const va::MpiSession no_mpi;  // the demo runs in one process
  va::CampaignSummary s = va::run_campaign(c, out, options, no_mpi);
  fmt::print("{}\n", s.brief());
  if (!s.ok()) throw std::runtime_error(fmt::format("{} runs failed (see {})", s.failed,
                                                    (out / "runs.csv").string()));
  return s;
}

void run_demo(const DemoOptions& o) {
  const fs::path theory_dir = o.out_dir / "theory", field_dir = o.out_dir / "field";
  const fs::path report = o.out_dir / "report.html";
  check_outputs({{"--out", o.out_dir / "comparison.csv"}, {"--out", report}}, {o.campaign});

  fmt::print("1/7 theory: {} -> {}\n", o.campaign.string(), theory_dir.string());
  const va::Campaign theory = va::read_campaign(o.campaign, o.library);
  const va::CampaignSummary theory_summary = run_stage(theory, theory_dir, o);

  fmt::print("\n2/7 field test: the same runs with the wagons' true parameters -> {}\n",
             (field_dir / "runs").string());
  for (const TruthChange& t : kTruth)
    fmt::print("    {:<36} library {:<8g} truth {:g}\n", t.path, t.library, t.truth);
  va::Campaign field = theory;
  field.vehicle_overrides = truth_overrides();
  acquisition::write_file_atomically(field_dir / "truth.toml", truth_text());
  run_stage(field, field_dir, o);

  fmt::print("\n3/7 instrumentation: strain-gauge wheelsets on wagons {} and {}, static "
             "calibration with cross-talk\n",
             kInstrumented[0], kInstrumented[1]);
  std::vector<datasets::SyntheticTruth> truths;
  for (const int position : kInstrumented) {
    datasets::WheelsetTruthOptions w;
    w.seed = 20261221 + static_cast<std::uint64_t>(position);  // each wagon its own bridges
    w.static_wheel_load_kN = kCalibratedWheelLoad_kN;
    truths.push_back(datasets::make_wheelset_truth(w));
    datasets::SyntheticOptions steps_options;
    steps_options.seed = w.seed;
    const fs::path steps = field_dir / fmt::format("calibration_steps_V{}.csv", position);
    const fs::path cal_path = field_dir / fmt::format("calibration_V{}.toml", position);
    datasets::write_calibration_steps(steps, truths.back(), steps_options);
    calibration::Calibration cal;
    const calibration::FitSummary fit = calibration::fit_calibration(
        datasets::calibration_steps(truths.back(), steps_options), {}, cal, steps.string());
    if (!fit.ok) throw std::runtime_error("calibration refused: " + fit.message);
    calibration::write_calibration_toml(cal, cal_path);
    fmt::print("    V{}: {} -> {}\n", position, steps.string(), cal_path.string());
  }

  fmt::print("\n4/7 strain records: {} repeats of each field run, bridge noise 0.5 ue\n", kRepeats);
  std::string manifest = fmt::format(
      "# Written by railval demo: the field test's strain records beside the campaign runs\n"
      "# they repeat. railval compare {} -o comparison.csv\n"
      "campaign = \"{}\"\ntheory = \"{}\"\n"
      "# The time histories and spectra compared and shown (every index is compared).\n"
      "channels = [\"W1.L.Q_kN\", \"W1.L.P_kN\", \"CB1.acc_y\"]\n\n",
      (field_dir / "compare.toml").string(), fs::absolute(o.campaign).string(),
      fs::absolute(theory_dir).string());
  std::size_t records = 0;
  for (const va::CampaignRun& run : field.runs) {
    const fs::path field_record = va::run_folder(field_dir, run) / ("record" + field.record_extension);
    for (std::size_t k = 0; k < std::size(kInstrumented); ++k) {
      const int position = kInstrumented[k];
      const acquisition::Record forces = va::read_vehicle_record(field_record, position);
      for (int repeat = 1; repeat <= kRepeats; ++repeat) {
        datasets::StrainFromForcesOptions noise;
        noise.seed = 1000 * run.index + 10 * static_cast<std::uint64_t>(position) + repeat;
        const fs::path name = fmt::format("{}_V{}_run{}.csv", run.id, position, repeat);
        acquisition::write_record(field_dir / name,
                                  datasets::strain_from_forces(forces, truths[k], noise, name.string()));
        manifest += fmt::format(
            "[[test]]\nrecord = \"{}\"\nrun = \"{}\"\nposition = {}\ncalibration = "
            "\"calibration_V{}.toml\"\n\n",
            name.string(), run.id, position, position);
        ++records;
      }
    }
  }
  acquisition::write_file_atomically(field_dir / "compare.toml", manifest);
  fmt::print("    {} strain records and {}\n", records, (field_dir / "compare.toml").string());

  fmt::print("\n5/7 compare: convert from strain, assess, set beside the theory\n");
  const va::CompareManifest m = va::read_compare_manifest(field_dir / "compare.toml");
  const va::ComparisonResult result =
      va::compare_runs(va::load_compared_runs(m, theory), va::comparison_settings(m, theory));
  acquisition::write_file_atomically(o.out_dir / "comparison.csv", va::comparison_csv(result));
  for (const va::ComparisonRow& row : result.rows)
    if (row.metric == "maximum" && row.section == "all")
      fmt::print("    {:<40} V{} {:<26} test {:>8.4g} (s {:.2g}, n {})  theory {:>8.4g}  {:+6.1f} %  {}\n",
                 row.run, row.position, row.quantity, row.test.mean, row.test.std_dev,
                 row.test.count, row.theory, 100 * row.deviation, row.verdict);
  fmt::print("    {}\n", result.brief());

  fmt::print("\n6/7 report -> {}\n", report.string());
  reports::HtmlReport page = reports::comparison_report(
      "railval demo: theory against a synthetic field test", result,
      {{"campaign", o.campaign.string()},
       {"theory", theory_dir.string()},
       {"field test truth", (field_dir / "truth.toml").string()},
       {"test records", std::to_string(records)}});
  page.add_positions(reports::position_points(theory_summary.positions));
  page.write(report);

  const std::string run = theory.runs.front().id;
  const fs::path id_dir = o.out_dir / "identification";
  fmt::print("\n7/7 identify: the three parameters from {}'s field records of wagons {} and {}\n",
             run, kInstrumented[0], kInstrumented[1]);
  const fs::path setup_file = id_dir / "setup.toml";
  acquisition::write_file_atomically(setup_file, identification_setup(o.campaign, run, field_dir));
  va::IdentificationOptions id_options;
  id_options.library_dir = o.library;
  id_options.couplers_dir = o.couplers;
  id_options.threads = o.jobs > 0 ? o.jobs : std::max(1u, std::thread::hardware_concurrency());
  const va::Identification identification(va::read_identification_setup(setup_file), id_options);
  const va::MpiSession no_mpi;
  const va::IdentificationOutcome outcome =
      identification.fit(no_mpi, [](const va::FitProgress& p) {
        fmt::print("    {} iteration {}: cost {:.5g}, {} simulations\n", p.stage, p.iteration, p.cost,
                   p.evaluations);
      });
  acquisition::write_file_atomically(id_dir / "result.toml",
                                     va::identification_result_toml(identification, outcome));
  fmt::print("    {}\n    {:<36} {:>12} {:>24} {:>12}\n", outcome.fit.termination, "parameter",
             "library", "estimate +- std. error", "truth");
  for (std::size_t k = 0; k < std::size(kTruth); ++k) {
    const va::ParameterEstimate& e = outcome.fit.parameters[k];
    fmt::print("    {:<36} {:>12.4g} {:>12.4g} +- {:<9.2g} {:>12.4g}\n", kTruth[k].path,
               kTruth[k].library, e.estimate, e.standard_error, kTruth[k].truth);
  }
  for (const va::NonIdentifiable& n : outcome.fit.non_identifiable)
    fmt::print("    not identifiable from these data: {}\n", n.text);
  if (!va::converged(outcome.fit))
    fmt::print("    not converged: the estimates are the last iterate, their errors those of the\n"
               "    last Jacobian; rerun `railval identify {}` with a larger [solver] max_iterations\n",
               setup_file.string());
  fmt::print(
      "\nThe field test was made with the wagons' truth (field/truth.toml), the theory with the\n"
      "library's estimates: the deviations above are the model error a test engineer would see;\n"
      "stage 7 fits the changed parameters back (the estimates' errors against the truth show\n"
      "how far these records pin them down, docs/identification.md).\n"
      "written: {} {} {} {}\n",
      (o.out_dir / "comparison.csv").string(), report.string(), (field_dir / "compare.toml").string(),
      (id_dir / "result.toml").string());
}

}  // namespace

void add_demo_command(CLI::App& app) {
  auto options = std::make_shared<DemoOptions>();
  auto* cmd = app.add_subcommand(
      "demo",
      "The whole chain on the bundled data: a small campaign simulated, a synthetic field test "
      "of the same runs (other vehicle parameters, strain gauges with cross-talk), converted, "
      "assessed, compared with the theory, an HTML report, and the changed parameters "
      "identified back from the field records");
  cmd->add_option("--out", options->out_dir, "Output folder")->capture_default_str();
  cmd->add_option("--campaign", options->campaign, "the campaign (its wagons at positions 1-4)")
      ->capture_default_str();
  cmd->add_option("-j,--jobs", options->jobs, "runs at a time (0: one per core)")
      ->capture_default_str();
  cmd->footer("Example:\n  railval demo --out out/demo");
  cmd->callback([options] { run_demo(*options); });
}

}  // namespace railval::app
