#pragma once
// Assessment of a force record (measured or simulated) against a standard
// profile: derailment coefficient per wheel, wheel load reduction rate and
// axle lateral force per wheelset, Sperling indices per carbody location,
// one governing value per item, index and section (docs/formats.md).
//
//   AssessOptions options;
//   options.static_axle_load_kN = 63.2;
//   AssessmentResult result = assess_file("FORCES.csv", options);
//   write_indices(result, "INDICES.csv");  // + INDICES.settings.toml

#include <cstddef>
#include <filesystem>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include "railval/acquisition/record.hpp"
#include "railval/assessment/sections.hpp"
#include "railval/assessment/standard_profile.hpp"

namespace railval::assessment {

struct AssessOptions {
  std::string standard = "gb5599-1985";               // built-in profile name
  std::optional<std::filesystem::path> profile_file;  // TOML overrides of the profile
  double static_axle_load_kN = 0;                     // Pst [kN], required > 0
  VehicleClass vehicle_class = VehicleClass::kFreight;
  std::optional<std::filesystem::path> sections;  // sections CSV (assess_file only)
  // Largest relative deviation of one time step from the mean step; filters
  // and FFTs need a uniform time base.
  double time_step_tolerance = 0.01;
  // Rows per block: the record is assessed as a stream of blocks of this many
  // rows (assess_file reads it so; assess_record feeds its columns so), in
  // memory that does not grow with the record length (docs/formats.md).
  // Results do not depend on it beyond rounding (tested to 1e-12 relative).
  std::size_t block_rows = 8192;
  // Progress on stderr while reading (assess_file; only when it is a terminal).
  bool progress = false;

  // Explains the first bad option ("" when all are fine).
  std::string validate() const;
};

// One row of INDICES.csv. Empty optionals and a NaN value are written as empty fields.
struct IndexRow {
  std::string item;   // "W1.L" (wheel), "W1" (wheelset), "CB1" (carbody location)
  std::string index;  // derailment_coefficient, wheel_load_reduction_rate,
                      // axle_lateral_force, sperling_lateral, sperling_vertical, wheel_lift,
                      // derailment_impulse (short-impulse rule, docs/formats.md)
  double value = std::numeric_limits<double>::quiet_NaN();  // governing value; NaN when the
                                                            // section has no data
  std::string unit;                                         // "-", "kN" or "s"
  std::optional<double> limit;       // pass/fail limit (Sperling: the qualified bound)
  std::string verdict;               // pass|fail, excellent|good|qualified|fail, or n/a
  std::optional<double> time_s;      // where the governing value occurred
  std::optional<double> distance_m;  // empty when the record has no distance_m
  std::optional<double> speed_kmh;   // empty when the record has no speed_kmh
  std::string section;               // section label, empty without sections
  std::optional<double> limit2;      // the profile's second limit, if any
};

struct AssessmentResult {
  std::vector<IndexRow> rows;
  StandardProfile profile;  // as used, overrides applied
  AssessOptions options;
  std::string source_name;
  std::vector<Section> sections;
  double sample_rate_hz = 0;
  std::size_t samples = 0;
  int running_direction = 1;
  std::optional<double> axle_lateral_limit_kN;  // from Pst and the vehicle class

  // True when no row has verdict "fail".
  bool all_pass() const;
  // Plain-text table (item, index, value, limit, verdict[, section]).
  std::string format_table() const;
};

// Streams the force record (CSV or HDF5) in blocks of options.block_rows
// after reading the optional sections file of options.sections; gives the
// same rows as assess_record() on the record read whole with the same options.
AssessmentResult assess_file(const std::filesystem::path& forces, const AssessOptions& options);

// Assesses an in-memory record, fed to the same streaming engine in blocks of
// options.block_rows; `source_name` names it in messages. Bad input
// (options, missing channels, non-uniform time, sections without distance_m,
// profile overrides) throws InputError.
AssessmentResult assess_record(const acquisition::Record& record, const AssessOptions& options,
                               const std::vector<Section>& sections,
                               const std::string& source_name);

// Writes INDICES.csv and, beside it, the settings used (INDICES.csv →
// INDICES.settings.toml), both through AtomicOutput: on failure neither new
// file is left, and an earlier run's files are never removed. Refuses
// (InputError) to write over an input (refuse_overwriting_inputs).
void write_indices(const AssessmentResult& result, const std::filesystem::path& indices_csv);

// Throws InputError when the indices CSV or its settings file is the same
// file as an input of `result` (the force record named by source_name, the
// sections file, the profile file): inputs are never overwritten.
// write_indices() calls it first.
void refuse_overwriting_inputs(const AssessmentResult& result,
                               const std::filesystem::path& indices_csv);

// The settings file path for an indices CSV path.
std::filesystem::path settings_path_for(const std::filesystem::path& indices_csv);

}  // namespace railval::assessment
