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
//
// A train record (channels of vehicle i prefixed "V<i>.", e.g. V17.W1.L.P_kN,
// V17.CB1.acc_y; attributes V<i>.vehicle, V<i>.mass_kg,
// V<i>.static_axle_load_kN) is judged vehicle by vehicle, each with its own
// static axle load; items keep the prefix (V17.W1.L):
//
//   AssessOptions train;                   // static_axle_load_kN = 0: from the record
//   train.vehicles = {17, 18};             // empty: every recorded vehicle
//   AssessmentResult r = assess_file("TRAIN.h5", train);
//   write_indices(r, "INDICES.csv", "BY_VEHICLE.csv");  // + the per-vehicle summary

#include <cstddef>
#include <filesystem>
#include <functional>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include "railval/acquisition/record.hpp"
#include "railval/assessment/sections.hpp"
#include "railval/assessment/standard_profile.hpp"

namespace railval::assessment {

// kN: above any axle in service (heavy haul runs 40 t, 392 kN); a larger
// static axle load is a unit mistake (N for kN) that would pass every wheel.
inline constexpr double kMaximumStaticAxleLoad_kN = 500.0;

struct AssessOptions {
  std::string standard = "gb5599-1985";               // built-in profile name
  std::optional<std::filesystem::path> profile_file;  // TOML overrides of the profile
  // Pst [kN], > 0. Left 0 (unset), a train record gives each vehicle's own
  // (attribute V<i>.static_axle_load_kN); a record without those attributes
  // needs it. Set, it is used for every vehicle.
  double static_axle_load_kN = 0;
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
  // Train record: positions i (V<i>. prefix, 0 the front) of the vehicles to
  // judge, any order; empty: every vehicle with force or acceleration
  // channels. A position not in the record, or a selection for a
  // single-vehicle record, is refused.
  std::vector<int> vehicles;

  // Explains the first bad option ("" when all are fine). Here a static axle
  // load of 0 is bad (this checks the options one vehicle is judged with);
  // assess_file and assess_record accept 0 for a train record (above).
  std::string validate() const;
};

// One judged vehicle of the assessed record, with its rows of
// AssessmentResult::rows: every vehicle of a train record, or the whole
// single-vehicle record (position 0, empty prefix).
struct VehicleResult {
  int position = 0;                             // i of V<i>., 0 the front of the train
  std::string prefix;                           // "V17." ("" for a single-vehicle record)
  std::string type;                             // attribute V<i>.vehicle (single: vehicle)
  std::optional<double> mass_kg;                // attribute V<i>.mass_kg [kg], if any
  double static_axle_load_kN = 0;               // Pst used [kN]
  bool static_axle_load_from_record = false;    // from V<i>.static_axle_load_kN
  std::optional<double> axle_lateral_limit_kN;  // H limit from its Pst [kN]
  std::size_t first_row = 0, end_row = 0;       // its rows: [first_row, end_row)
};

// One row of the per-vehicle summary (write_indices' by_vehicle_csv): the
// largest value of one index over all items and sections of one vehicle.
struct VehicleSummaryRow {
  std::string vehicle;  // type name (VehicleResult::type)
  int position = 0;
  std::string index;                                        // as IndexRow::index
  double value = std::numeric_limits<double>::quiet_NaN();  // largest value; NaN when none
  std::optional<double> limit;                              // that row's limit
  std::string verdict;  // "fail" when any row of the index fails, else that row's verdict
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
  std::optional<double> axle_lateral_limit_kN;  // from Pst and the vehicle class (train
                                                // record: per vehicle, in `vehicles`)
  bool train_record = false;                    // channels carry vehicle prefixes V<i>.
  std::vector<VehicleResult> vehicles;          // in position order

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
// The same, plus the per-vehicle summary CSV
// (vehicle,position,index,value,limit,verdict), committed last; refused
// when it is an input or one of the other two outputs.
void write_indices(const AssessmentResult& result, const std::filesystem::path& indices_csv,
                   const std::filesystem::path& by_vehicle_csv);

// One row per vehicle and index, vehicles in position order, indices in the
// order of INDICES.csv (docs/formats.md).
std::vector<VehicleSummaryRow> vehicle_summary(const AssessmentResult& result);
// The same over the rows `include` accepts (a campaign line's judged
// sections); an index with no such row is left out.
std::vector<VehicleSummaryRow> vehicle_summary(const AssessmentResult& result,
                                               const std::function<bool(const IndexRow&)>& include);
// The per-vehicle summary as CSV text, header included.
std::string vehicle_summary_csv(const AssessmentResult& result);

// Throws InputError when the indices CSV or its settings file is the same
// file as an input of `result` (the force record named by source_name, the
// sections file, the profile file): inputs are never overwritten.
// write_indices() calls it first.
void refuse_overwriting_inputs(const AssessmentResult& result,
                               const std::filesystem::path& indices_csv);

// True when the record's channels carry vehicle prefixes (V<i>.W<n>..., V<i>.<loc>.acc_y):
// a train record, whose vehicles are judged each with its own static axle load.
bool is_train_record(const acquisition::RecordHeader& header);

// The settings file path for an indices CSV path.
std::filesystem::path settings_path_for(const std::filesystem::path& indices_csv);

}  // namespace railval::assessment
