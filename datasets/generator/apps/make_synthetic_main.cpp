// railval_make_synthetic: writes a seeded synthetic on-track test (static
// calibration steps, field record, true forces, truth TOML, sections) into a
// folder. Same seed and options -> identical files.

#include <CLI/CLI.hpp>

#include <exception>
#include <filesystem>
#include <iostream>
#include <optional>
#include <string>

#include "railval/datasets/synthetic_test.hpp"

int main(int argc, char** argv) {
  namespace ds = railval::datasets;
  ds::SyntheticOptions options;
  std::filesystem::path out_dir;
  std::string format = "csv";
  std::optional<double> strain_noise;

  CLI::App app{
      "Write a seeded synthetic instrumented-wheelset test: calibration_steps.csv,\n"
      "field_record.<csv|h5>, truth_forces.<csv|h5>, truth.toml, sections.csv.\n"
      "Example: railval_make_synthetic --out-dir /tmp/syn --duration-s 90 --rate-hz 2000"};
  app.add_option("--out-dir", out_dir, "Folder for the files (created)")->required();
  app.add_option("--seed", options.seed, "Random seed")->capture_default_str();
  app.add_option("--duration-s", options.duration_s, "Record length [s]")->capture_default_str();
  app.add_option("--rate-hz", options.rate_hz, "Sample rate [Hz]")->capture_default_str();
  app.add_option("--speed-kmh", options.speed_kmh, "Running speed [km/h]")->capture_default_str();
  app.add_option("--format", format, "Record format")
      ->check(CLI::IsMember({"csv", "h5"}))
      ->capture_default_str();
  app.add_option("--strain-unit", options.strain_unit, "Strain unit of the bridges")
      ->check(CLI::IsMember({"ue", "mV/V"}))
      ->capture_default_str();
  app.add_option("--strain-noise", strain_noise,
                 "Record bridge noise [strain unit RMS] (default 0.5 ue, 0.001 mV/V)");
  app.add_option("--calibration-noise", options.calibration_noise,
                 "Calibration reading noise [ue RMS]")
      ->capture_default_str();
  app.add_option("--offset-drift", options.offset_drift,
                 "RMS bridge offset shift calibration -> field [ue]")
      ->capture_default_str();
  app.add_option("--zero-stretch-s", options.zero_stretch_s,
                 "Lifted-wheelset stretch at the start [s] (0 = none)")
      ->capture_default_str();
  app.add_flag("--daq-resolution", options.daq_resolution,
               "Round values to DAQ resolution (0.01 ue, 1e-4 m/s^2): smaller files");
  CLI11_PARSE(app, argc, argv);

  try {
    // Noise figures given in µε follow the unit; an explicit --strain-noise is
    // taken in the chosen unit as is.
    const double per_ue = options.strain_unit == "mV/V" ? 1.0 / 500.0 : 1.0;
    options.calibration_noise *= per_ue;
    options.offset_drift *= per_ue;
    options.strain_noise = strain_noise ? *strain_noise : options.strain_noise * per_ue;
    if (options.zero_stretch_s == 0) options.settle_s = 0;
    if (const std::string why = options.validate(); !why.empty()) {
      std::cerr << "railval_make_synthetic: " << why << "\n";
      return 2;
    }
    std::filesystem::create_directories(out_dir);
    const ds::SyntheticTruth truth = ds::make_truth(options);
    const std::string ext = format == "h5" ? ".h5" : ".csv";
    ds::write_calibration_steps(out_dir / "calibration_steps.csv", truth, options);
    ds::write_field_record(out_dir / ("field_record" + ext), truth, options,
                           out_dir / ("truth_forces" + ext));
    ds::write_truth_toml(out_dir / "truth.toml", truth, options);
    ds::write_sections_csv(out_dir / "sections.csv", truth);
    std::cout << "wrote " << (out_dir / "calibration_steps.csv").string() << ", field_record" << ext
              << ", truth_forces" << ext << ", truth.toml, sections.csv\n";
  } catch (const std::exception& e) {
    std::cerr << "railval_make_synthetic: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
