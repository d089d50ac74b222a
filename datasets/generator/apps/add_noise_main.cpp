// railval_add_noise: a copy of a force record with seeded Gaussian
// measurement noise on its wheel forces and accelerations, for synthetic
// identification "tests" (datasets/identification/README.md).

#include <CLI/CLI.hpp>
#include <fmt/format.h>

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
