#pragma once
// The setup of `railval identify` (TOML, docs/formats.md "Identification
// setup"): the parameters to fit, the runs (each the case that reproduces a
// test run, with its test records), the residual blocks, the scalar targets
// and the solver's options. Bad setups throw InputError naming the file, the
// line and the key.

#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "railval/assessment/assess.hpp"
#include "railval/validation/fit_solver.hpp"
#include "railval/validation/fitted_vehicles.hpp"
#include "railval/validation/residual_blocks.hpp"

namespace railval::validation {

// One test record of a run: a vehicle of it, measured.
struct IdentificationTest {
  std::string name;  // "<run>/<k>" unless named
  std::filesystem::path record;
  std::optional<std::filesystem::path> calibration;     // the record holds strain
  std::optional<std::pair<double, double>> zero_from_s;  // [s], its unloaded stretch
  int position = 0;  // the vehicle of the run's train it measured (0: the first)
  std::int64_t line = 0;
};

// A run the theory repeats: a case file, or a campaign's run.
struct IdentificationRun {
  std::string name;
  std::filesystem::path case_file;      // or:
  std::filesystem::path campaign_file;  // with
  std::string campaign_run;             // the run's id in that campaign
  std::vector<IdentificationTest> tests;
  std::int64_t line = 0;
};

// A [[residual]] table: one block for each test it names (empty: every test).
struct ResidualSpec {
  ResidualBlock block;
  std::vector<std::string> tests;
  std::int64_t line = 0;
};

// A [[scalar]] target: a figure of a vehicle type itself, measured.
struct ScalarTarget {
  // "static_axle_load_kN" (the vehicle's weight over its axles) or
  // "linear_critical_speed_kmh" (its linear stability limit on straight
  // track, critical_speed.hpp).
  std::string quantity;
  std::string vehicle;  // library name; empty: the one fitted type (set so by Identification)
  double measured = 0;  // in the quantity's unit
  double sigma = 1;     // measurement standard deviation, same unit
  std::int64_t line = 0;
};

struct IdentificationSetup {
  std::filesystem::path file;
  std::string title;
  std::optional<std::filesystem::path> library_dir;  // library = "..." (else the command's)
  std::vector<FittedParameterSpec> parameters;
  std::vector<IdentificationRun> runs;
  std::vector<ResidualSpec> residuals;
  std::vector<ScalarTarget> scalars;
  FitOptions solver;
  assessment::AssessOptions assess;                  // [assessment], for index blocks
  std::optional<std::filesystem::path> sections_file;  // else one section per segment of the line
};

IdentificationSetup read_identification_setup(const std::filesystem::path& file);

}  // namespace railval::validation
