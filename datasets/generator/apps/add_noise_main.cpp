// railval_add_noise: a copy of a force record with seeded Gaussian
// measurement noise on its wheel forces and accelerations, for synthetic
// identification "tests" (datasets/identification/README.md). The copy
// keeps what a field test measures (time, distance, speed, the wheel forces
// and the accelerations), rounded to a data logger's resolution (0.01 kN,
// 1e-4 m/s^2: far below the noise), so a shipped test stays small.

#include <CLI/CLI.hpp>
#include <fmt/format.h>

#include <cmath>
#include <exception>
#include <filesystem>
#include <iostream>

#include "railval/acquisition/record_io.hpp"
#include "railval/datasets/measurement_noise.hpp"

int main(int argc, char** argv) {
  std::filesystem::path in, out;
  double force_kN = 1.0, acceleration = 0.02;
  std::uint64_t seed = 1;
  CLI::App app{
      "Copy a record with seeded Gaussian noise on every *_kN channel and every *.acc_y / "
      "*.acc_z channel.\nExample: railval_add_noise clean.h5 test.h5 --force-kN 1 --acc 0.02"};
  app.add_option("IN", in, "record (h5 or csv)")->required()->check(CLI::ExistingFile);
  app.add_option("OUT", out, "noisy copy (h5 or csv)")->required();
  app.add_option("--force-kN", force_kN, "standard deviation on the forces [kN]")->capture_default_str();
  app.add_option("--acc", acceleration, "standard deviation on the accelerations [m/s^2]")
      ->capture_default_str();
  app.add_option("--seed", seed, "random seed")->capture_default_str();
  CLI11_PARSE(app, argc, argv);
  try {
    railval::acquisition::Record record = railval::acquisition::read_record(in);
    railval::datasets::add_measurement_noise(
        record, {{"_kN", force_kN}, {".acc_y", acceleration}, {".acc_z", acceleration}}, seed);
    railval::acquisition::Record measured;
    measured.header = record.header;
    measured.header.channels.clear();
    for (std::size_t c = 0; c < record.header.channels.size(); ++c) {
      const std::string& name = record.header.channels[c].name;
      const bool force = name.ends_with("_kN"), acc = name.ends_with(".acc_y") || name.ends_with(".acc_z");
      if (c > 0 && !force && !acc && name != "distance_m" && name != "speed_kmh") continue;
      std::vector<double> values = record.columns[c];
      // Steps per unit (x * n rounded, / n: the double nearest the decimal).
      const double per_unit = force ? 100.0 : acc ? 1e4 : 0.0;
      if (per_unit > 0)
        for (double& x : values) x = std::round(x * per_unit) / per_unit;
      measured.header.channels.push_back(record.header.channels[c]);
      measured.columns.push_back(std::move(values));
    }
    record = std::move(measured);
    record.header.attributes["noise"] =
        fmt::format("Gaussian, {} kN on forces, {} m/s^2 on accelerations, seed {}", force_kN,
                    acceleration, seed);
    railval::acquisition::write_record(out, record);
  } catch (const std::exception& e) {
    std::cerr << "railval_add_noise: error: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
