// `railval compare MANIFEST.toml -o comparison.csv`: test records beside the
// campaign runs they repeat (docs/formats.md "Compare manifest",
// "comparison.csv"), assessed by one engine, with an HTML report.

#include <fmt/format.h>

#include <filesystem>
#include <memory>
#include <string>

#include "railval/acquisition/atomic_output.hpp"
#include "railval/commands.hpp"
#include "railval/output_guard.hpp"
#include "railval/reports/comparison_report.hpp"
#include "railval/validation/campaign.hpp"
#include "railval/validation/compare_manifest.hpp"
#include "railval/validation/comparison.hpp"

namespace railval::app {
namespace {

namespace fs = std::filesystem;
namespace va = railval::validation;

struct CompareCli {
  std::string manifest;
  std::string output;
  std::string report;
  std::string library = (fs::path(RAILVAL_SOURCE_DIR) / "datasets" / "vehicles").string();
};

// The governing values, one line each: what an engineer reads first.
void print_table(const va::ComparisonResult& r) {
  fmt::print("{:<44} {:>3} {:<14} {:<26} {:>10} {:>8} {:>10} {:>9}  {}\n", "run", "pos",
             "section", "index", "test mean", "n", "theory", "deviation", "verdict");
  for (const va::ComparisonRow& row : r.rows) {
    if (row.metric != "maximum" && row.metric != "sprague_geers_combined") continue;
    const std::string quantity =
        row.metric == "maximum" ? row.quantity : "SG C " + row.quantity;
    fmt::print("{:<44} {:>3} {:<14} {:<26} {:>10.4g} {:>8} {:>10.4g} {:>+9.3f}  {}\n", row.run,
               row.position, row.section, quantity, row.test.mean, row.test.count, row.theory,
               row.deviation, row.verdict);
  }
}

void run_compare(const CompareCli& cli) {
  check_outputs({{"-o", fs::path(cli.output)}, {"--report", fs::path(cli.report)}},
                {fs::path(cli.manifest)});
  const va::CompareManifest manifest = va::read_compare_manifest(cli.manifest);
  const va::Campaign campaign = va::read_campaign(manifest.campaign_file, cli.library);
  const std::vector<va::ComparedRun> runs = va::load_compared_runs(manifest, campaign);
  refuse_outputs_over_read_inputs({{"-o", fs::path(cli.output)}, {"--report", fs::path(cli.report)}});
  const va::ComparisonResult result =
      va::compare_runs(runs, va::comparison_settings(manifest, campaign));
  print_table(result);
  acquisition::write_file_atomically(cli.output, va::comparison_csv(result));
  fmt::print("{}\nwritten: {}\n", result.brief(), cli.output);
  if (!cli.report.empty()) {
    reports::comparison_report(
        fmt::format("{}: theory against test", campaign.title), result,
        {{"manifest", cli.manifest},
         {"campaign", manifest.campaign_file.string()},
         {"theory", manifest.theory_dir.string()},
         {"test records", std::to_string(manifest.tests.size())},
         {"standard", campaign.assess.standard},
         {"tolerance: maximum deviation", fmt::format("{:g}", manifest.tolerances.maximum_deviation)},
         {"tolerance: Sprague-Geers C", fmt::format("{:g}", manifest.tolerances.sprague_geers_combined)}})
        .write(cli.report);
    fmt::print("report: {}\n", cli.report);
  }
}

}  // namespace

void add_compare_command(CLI::App& app) {
  auto cli = std::make_shared<CompareCli>();
  CLI::App* sub = app.add_subcommand(
      "compare",
      "Set test records beside the campaign runs they repeat: both assessed by one engine, per "
      "index and section (test mean, std, count; theory; deviation) and per channel "
      "(Sprague-Geers, maxima), with verdicts against tolerances");
  sub->add_option("MANIFEST.toml", cli->manifest, "compare manifest (docs/formats.md)")->required();
  sub->add_option("-o,--output", cli->output, "comparison.csv")->required();
  sub->add_option("--report", cli->report, "also write an HTML report");
  sub->add_option("--library", cli->library, "vehicle library folder")->capture_default_str();
  sub->footer(
      "Deviations are the test's against the theory: (test mean - theory) / |theory|.\n\n"
      "Example (after `railval demo`):\n"
      "  railval compare out/demo/field/compare.toml -o out/demo/comparison.csv "
      "--report out/demo/comparison.html\n");
  sub->callback([cli] { run_compare(*cli); });
}

}  // namespace railval::app
