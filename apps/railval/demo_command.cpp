// `railval demo`: calibrate, convert and assess the bundled synthetic data
// (datasets/sample/) into out/demo/, then print the indices table.

#include <filesystem>
#include <string>
#include <utility>

#include <fmt/format.h>

#include "railval/acquisition/input_error.hpp"
#include "railval/assessment/assess.hpp"
#include "railval/calibration/calibration_toml.hpp"
#include "railval/calibration/convert.hpp"
#include "railval/calibration/fit.hpp"
#include "railval/calibration/load_steps.hpp"
#include "railval/commands.hpp"

namespace railval::app {
namespace {

namespace fs = std::filesystem;

struct DemoOptions {
  fs::path data_dir = fs::path(RAILVAL_SOURCE_DIR) / "datasets" / "sample";
  fs::path out_dir = "out/demo";
  // Static axle load of the sample's empty C70-class wagon (datasets/sample/README.md).
  double static_axle_load_kN = 63.2;
  // The sample starts with the wheelsets lifted for 2 s (P = Q = 0): re-zero there.
  std::pair<double, double> zero_from_s{0.0, 1.9};
};

fs::path require_file(const fs::path& path) {
  if (!fs::is_regular_file(path)) {
    throw_input_error({path.string()}, "expected the bundled sample file, which is missing "
                                       "(see datasets/sample/README.md)");
  }
  return path;
}

void run_demo(const DemoOptions& options) {
  const fs::path steps = require_file(options.data_dir / "calibration_steps.csv");
  const fs::path record = require_file(options.data_dir / "field_record.csv");
  const fs::path sections = require_file(options.data_dir / "sections.csv");
  fs::create_directories(options.out_dir);
  const fs::path cal_path = options.out_dir / "calibration.toml";
  const fs::path forces_path = options.out_dir / "forces.csv";
  const fs::path indices_path = options.out_dir / "indices.csv";

  fmt::print("1/3 calibrate {} -> {}\n", steps.string(), cal_path.string());
  calibration::Calibration cal;
  const auto fit = calibration::fit_calibration(calibration::read_load_steps(steps),
                                                calibration::FitOptions{}, cal, steps.string());
  if (!fit.ok) throw std::runtime_error("calibration refused: " + fit.message);
  calibration::write_calibration_toml(cal, cal_path);
  fmt::print("{}\n", fit.brief());

  fmt::print("2/3 convert {} -> {}\n", record.string(), forces_path.string());
  calibration::ConvertOptions convert;
  convert.zero_from_s = options.zero_from_s;
  const auto converted = calibration::convert_record(record, cal, convert, forces_path);
  fmt::print("{}\n", converted.brief());

  fmt::print("3/3 assess {} -> {}\n", forces_path.string(), indices_path.string());
  assessment::AssessOptions assess;
  assess.static_axle_load_kN = options.static_axle_load_kN;
  assess.sections = sections;
  const auto result = assessment::assess_file(forces_path, assess);
  assessment::write_indices(result, indices_path);

  fmt::print("\n{}", result.format_table());
  fmt::print("\nwritten: {} {} {}\n", cal_path.string(), forces_path.string(),
             indices_path.string());
}

}  // namespace

void add_demo_command(CLI::App& app) {
  auto options = std::make_shared<DemoOptions>();
  auto* cmd = app.add_subcommand(
      "demo", "Run calibrate -> convert -> assess on the bundled synthetic data");
  cmd->add_option("--data", options->data_dir, "Folder with the sample files")
      ->capture_default_str();
  cmd->add_option("--out", options->out_dir, "Output folder")->capture_default_str();
  cmd->add_option("--static-axle-load-kN", options->static_axle_load_kN,
                  "Static axle load of the sample wagon [kN]")
      ->capture_default_str();
  cmd->footer("Example:\n  railval demo --out out/demo");
  cmd->callback([options] { run_demo(*options); });
}

}  // namespace railval::app
