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
//   6. the HTML report.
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

  fmt::print("1/6 theory: {} -> {}\n", o.campaign.string(), theory_dir.string());
  const va::Campaign theory = va::read_campaign(o.campaign, o.library);
  const va::CampaignSummary theory_summary = run_stage(theory, theory_dir, o);

  fmt::print("\n2/6 field test: the same runs with the wagons' true parameters -> {}\n",
             (field_dir / "runs").string());
  for (const TruthChange& t : kTruth)
    fmt::print("    {:<36} library {:<8g} truth {:g}\n", t.path, t.library, t.truth);
  va::Campaign field = theory;
  field.vehicle_overrides = truth_overrides();
  acquisition::write_file_atomically(field_dir / "truth.toml", truth_text());
  run_stage(field, field_dir, o);

  fmt::print("\n3/6 instrumentation: strain-gauge wheelsets on wagons {} and {}, static "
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

  fmt::print("\n4/6 strain records: {} repeats of each field run, bridge noise 0.5 ue\n", kRepeats);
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

  fmt::print("\n5/6 compare: convert from strain, assess, set beside the theory\n");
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

  fmt::print("\n6/6 report -> {}\n", report.string());
  reports::HtmlReport page = reports::comparison_report(
      "railval demo: theory against a synthetic field test", result,
      {{"campaign", o.campaign.string()},
       {"theory", theory_dir.string()},
       {"field test truth", (field_dir / "truth.toml").string()},
       {"test records", std::to_string(records)}});
  page.add_positions(reports::position_points(theory_summary.positions));
  page.write(report);
  fmt::print(
      "\nThe field test was made with the wagons' truth (field/truth.toml), the theory with the\n"
      "library's estimates: the deviations above are the model error a test engineer would see.\n"
      "written: {} {} {}\n",
      (o.out_dir / "comparison.csv").string(), report.string(), (field_dir / "compare.toml").string());
}

}  // namespace

void add_demo_command(CLI::App& app) {
  auto options = std::make_shared<DemoOptions>();
  auto* cmd = app.add_subcommand(
      "demo",
      "The whole chain on the bundled data: a small campaign simulated, a synthetic field test "
      "of the same runs (other vehicle parameters, strain gauges with cross-talk), converted, "
      "assessed, compared with the theory, and an HTML report");
  cmd->add_option("--out", options->out_dir, "Output folder")->capture_default_str();
  cmd->add_option("--campaign", options->campaign, "the campaign (its wagons at positions 1-4)")
      ->capture_default_str();
  cmd->add_option("-j,--jobs", options->jobs, "runs at a time (0: one per core)")
      ->capture_default_str();
  cmd->footer("Example:\n  railval demo --out out/demo");
  cmd->callback([options] { run_demo(*options); });
}

}  // namespace railval::app
