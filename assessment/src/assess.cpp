#include "railval/assessment/assess.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <iterator>
#include <memory>
#include <set>
#include <span>
#include <string_view>

#include "assessment_engine.hpp"
#include "railval/acquisition/channel_names.hpp"
#include "railval/acquisition/input_error.hpp"
#include "railval/acquisition/number_format.hpp"
#include "railval/acquisition/progress.hpp"
#include "railval/acquisition/record_io.hpp"

// Public API of the assessment. The work itself is done by the streaming
// detail::AssessmentEngine (assessment_engine.hpp), one per judged vehicle;
// this file finds the vehicles of a train record, reads the record and feeds
// it to the engines in blocks of options.block_rows rows.

namespace railval::assessment {

using acquisition::Record;
using acquisition::RecordHeader;
using detail::AssessmentEngine;

namespace {

// The vehicle prefix of a train-record channel name: "V17.W1.L.P_kN" gives
// position 17 and the prefix length 4. A position is written without leading
// zeros; anything else has no prefix.
struct VehiclePrefix {
  int position = 0;
  std::size_t length = 0;  // characters up to and including the dot
};
std::optional<VehiclePrefix> vehicle_prefix(std::string_view name) {
  if (name.size() < 4 || name[0] != 'V') return std::nullopt;
  const std::size_t dot = name.find('.');
  if (dot == std::string_view::npos || dot < 2 || dot + 1 == name.size()) return std::nullopt;
  const std::string_view digits = name.substr(1, dot - 1);
  if (digits.size() > 1 && digits[0] == '0') return std::nullopt;
  if (!std::all_of(digits.begin(), digits.end(), [](char c) { return c >= '0' && c <= '9'; })) {
    return std::nullopt;
  }
  int position = 0;
  const auto [ptr, ec] = std::from_chars(digits.data(), digits.data() + digits.size(), position);
  if (ec != std::errc() || ptr != digits.data() + digits.size()) return std::nullopt;
  return VehiclePrefix{position, dot + 1};
}

// A channel the assessment judges (name without a vehicle prefix): a wheel
// force or strain bridge, or a carbody acceleration.
bool is_judged_channel(std::string_view name) {
  if (const auto wheel = acquisition::parse_wheel_channel(name)) {
    const std::string& q = wheel->quantity;
    return q == "P_kN" || q == "Q_kN" || q == "eps_P" || q == "eps_Q";
  }
  return acquisition::is_acceleration_channel(name);
}

// A vehicle to judge: what the result reports and the engine's channels.
struct PlannedVehicle {
  VehicleResult info;
  detail::VehicleScope scope;
};

// A positive finite number from record attribute `key` of vehicle attributes, if present.
std::optional<double> numeric_attribute(const RecordHeader& header, const std::string& key,
                                        std::string_view unit, const std::string& source) {
  const auto it = header.attributes.find(key);
  if (it == header.attributes.end()) return std::nullopt;
  double value = 0;
  if (!acquisition::parse_double(it->second, value) || !std::isfinite(value)) {
    throw_input_error({.file = source, .channel = key},
                      fmt::format("expected a number [{}] in record attribute {}, got '{}'", unit,
                                  key, it->second));
  }
  if (!(value > 0)) {
    throw_input_error({.file = source, .channel = key},
                      fmt::format("expected a value > 0 {} in record attribute {}, got {}", unit,
                                  key, it->second));
  }
  return value;
}

std::string join_positions(const std::set<int>& positions) {
  std::string out;
  for (const int p : positions) out += (out.empty() ? "" : ", ") + std::to_string(p);
  return out;
}

// The vehicles to judge. A train record: the selected (or every) vehicle
// with judged channels, each with its own static axle load; a single-vehicle
// record: itself, with the options' static axle load.
std::vector<PlannedVehicle> plan_vehicles(const RecordHeader& header, const AssessOptions& options,
                                          const std::string& source) {
  std::set<int> recorded;
  std::optional<std::string> first_plain;
  for (const acquisition::Channel& channel : header.channels) {
    const std::string_view name = channel.name;
    if (const auto prefix = vehicle_prefix(name)) {
      if (is_judged_channel(name.substr(prefix->length))) recorded.insert(prefix->position);
    } else if (!first_plain && is_judged_channel(name)) {
      first_plain = channel.name;
    }
  }
  std::vector<PlannedVehicle> plan;
  if (recorded.empty()) {
    if (!options.vehicles.empty()) {
      throw_input_error({.file = source},
                        fmt::format("vehicle {} selected, but the record is not a train record: "
                                    "expected vehicle channels V<i>.W<n>.<L|R>.P_kN or "
                                    "V<i>.<location>.acc_y, found none",
                                    options.vehicles.front()));
    }
    if (options.static_axle_load_kN == 0) {
      throw_input_error({.file = source},
                        "static axle load: expected a value > 0 kN, got 0 (not given): a record "
                        "without per-vehicle V<i>.static_axle_load_kN attributes needs it "
                        "(--static-axle-load-kN)");
    }
    PlannedVehicle v;
    const auto type = header.attributes.find("vehicle");
    if (type != header.attributes.end()) v.info.type = type->second;
    v.info.static_axle_load_kN = options.static_axle_load_kN;
    plan.push_back(std::move(v));
    return plan;
  }
  if (first_plain) {
    throw_input_error({.file = source, .channel = *first_plain},
                      fmt::format("expected vehicle-prefixed names V<i>.… in a train record "
                                  "(vehicles {}), got a channel without a prefix",
                                  join_positions(recorded)));
  }
  std::set<int> selected(options.vehicles.begin(), options.vehicles.end());
  if (selected.empty()) selected = recorded;
  for (const int position : selected) {
    if (!recorded.contains(position)) {
      throw_input_error({.file = source},
                        fmt::format("vehicle {} is not in the record: expected one of the "
                                    "vehicles with force or acceleration channels ({})",
                                    position, join_positions(recorded)));
    }
  }
  for (const int position : selected) {
    PlannedVehicle v;
    const std::string prefix = fmt::format("V{}.", position);
    v.info.position = position;
    v.info.prefix = prefix;
    const auto type = header.attributes.find(prefix + "vehicle");
    if (type != header.attributes.end()) v.info.type = type->second;
    v.info.mass_kg = numeric_attribute(header, prefix + "mass_kg", "kg", source);
    const std::string load_key = prefix + "static_axle_load_kN";
    const auto load = numeric_attribute(header, load_key, "kN", source);
    if (options.static_axle_load_kN != 0) {
      v.info.static_axle_load_kN = options.static_axle_load_kN;  // the override, for all
    } else if (load) {
      v.info.static_axle_load_kN = *load;
      v.info.static_axle_load_from_record = true;
    } else {
      throw_input_error({.file = source, .channel = load_key},
                        fmt::format("expected the static axle load of vehicle {} in record "
                                    "attribute {}, not found (or give one for every vehicle: "
                                    "--static-axle-load-kN)",
                                    position, load_key));
    }
    // Its own distance and speed; the plain ones are vehicle 0's.
    v.scope.prefix = prefix;
    v.scope.distance_channel = prefix + std::string(acquisition::kDistanceChannel);
    v.scope.speed_channel = prefix + std::string(acquisition::kSpeedChannel);
    if (position == 0 && !header.has(v.scope.distance_channel)) {
      v.scope.distance_channel = acquisition::kDistanceChannel;
    }
    if (position == 0 && !header.has(v.scope.speed_channel)) {
      v.scope.speed_channel = acquisition::kSpeedChannel;
    }
    plan.push_back(std::move(v));
  }
  return plan;
}

// The options validated before the record is read: a static axle load of 0
// may still come from a train record's attributes.
std::string validate_before_record(const AssessOptions& options) {
  AssessOptions probe = options;
  if (probe.static_axle_load_kN == 0) probe.static_axle_load_kN = 1;
  return probe.validate();
}

// One engine per judged vehicle, all fed the same blocks; the single-vehicle
// result is the engine's own.
class RecordAssessment {
 public:
  RecordAssessment(const RecordHeader& header, const AssessOptions& options,
                   const std::vector<Section>& sections, const std::string& source)
      : options_(options) {
    if (const std::string problem = validate_before_record(options); !problem.empty()) {
      throw InputError(problem);
    }
    train_ = is_train_record(header);
    plan_ = plan_vehicles(header, options, source);
    for (const PlannedVehicle& v : plan_) {
      AssessOptions o = options;
      o.static_axle_load_kN = v.info.static_axle_load_kN;
      engines_.push_back(std::make_unique<AssessmentEngine>(header, o, sections, source, v.scope));
    }
  }

  void push(std::span<const std::span<const double>> columns, std::size_t rows) {
    for (const auto& engine : engines_) engine->push(columns, rows);
  }

  AssessmentResult finish() {
    AssessmentResult result;
    for (std::size_t k = 0; k < engines_.size(); ++k) {
      AssessmentResult part = engines_[k]->finish();
      VehicleResult vehicle = plan_[k].info;
      vehicle.axle_lateral_limit_kN = part.axle_lateral_limit_kN;
      std::vector<IndexRow> rows = std::move(part.rows);
      if (k == 0) {
        result = std::move(part);  // profile, sections and record facts are the same for all
        result.rows.clear();
      }
      vehicle.first_row = result.rows.size();
      std::move(rows.begin(), rows.end(), std::back_inserter(result.rows));
      vehicle.end_row = result.rows.size();
      result.vehicles.push_back(std::move(vehicle));
    }
    result.train_record = train_;
    if (train_) {
      // Per vehicle (result.vehicles); the options as given.
      result.options = options_;
      result.axle_lateral_limit_kN.reset();
    }
    return result;
  }

 private:
  AssessOptions options_;
  bool train_ = false;
  std::vector<PlannedVehicle> plan_;
  std::vector<std::unique_ptr<AssessmentEngine>> engines_;
};

}  // namespace

bool is_train_record(const RecordHeader& header) {
  for (const acquisition::Channel& channel : header.channels) {
    const auto prefix = vehicle_prefix(channel.name);
    if (prefix && is_judged_channel(std::string_view(channel.name).substr(prefix->length))) {
      return true;
    }
  }
  return false;
}

std::string AssessOptions::validate() const {
  if (standard.empty()) return "standard: expected a profile name, got an empty string";
  if (!std::isfinite(static_axle_load_kN) || !(static_axle_load_kN > 0) ||
      static_axle_load_kN > kMaximumStaticAxleLoad_kN) {
    return fmt::format("static axle load: expected a value in (0, {:g}] kN, got {}",
                       kMaximumStaticAxleLoad_kN, static_axle_load_kN);
  }
  if (block_rows == 0) return "block rows: expected a value > 0, got 0";
  for (const int v : vehicles) {
    if (v < 0) return fmt::format("vehicles: expected positions >= 0, got {}", v);
  }
  if (!(time_step_tolerance > 0 && time_step_tolerance < 1)) {
    return fmt::format("time step tolerance: expected a value in (0, 1), got {}",
                       time_step_tolerance);
  }
  return {};
}

bool AssessmentResult::all_pass() const {
  for (const IndexRow& row : rows) {
    if (row.verdict == "fail") return false;
  }
  return true;
}

std::string AssessmentResult::format_table() const {
  const bool with_sections = !sections.empty();
  auto number = [](const std::optional<double>& v) {
    return v && std::isfinite(*v) ? fmt::format("{:.4g}", *v) : std::string("-");
  };
  std::string out =
      fmt::format("{:<8} {:<26} {:>10} {:>10} {:<4} {:<9}{} {}\n", "item", "index", "value",
                  "limit", "unit", "verdict", with_sections ? " section" : "", "note");
  for (std::size_t i = 0; i < rows.size(); ++i) {
    const IndexRow& row = rows[i];
    // A Q/P above its limit that passes: the short-impulse rule, whose
    // duration row (derailment_impulse) follows it.
    std::string note;
    const IndexRow* next = i + 1 < rows.size() ? &rows[i + 1] : nullptr;
    if (row.verdict == "pass" && row.limit && row.value > *row.limit && next != nullptr &&
        next->index == "derailment_impulse" && next->item == row.item) {
      note = fmt::format("short impulse: above {:.4g} for {:.4g} s < {:.4g} s, within c/t = {:.4g}",
                         *row.limit, next->value, next->limit.value_or(0.0),
                         next->limit2.value_or(0.0));
    } else if (row.index == "derailment_impulse") {
      note = "duration of the exceedance (limit2 in the CSV: c/t)";
    }
    out += fmt::format("{:<8} {:<26} {:>10} {:>10} {:<4} {:<9}{} {}\n", row.item, row.index,
                       number(std::optional<double>(row.value)), number(row.limit), row.unit,
                       row.verdict, with_sections ? " " + row.section : "", note);
  }
  return out;
}

AssessmentResult assess_record(const Record& record, const AssessOptions& options,
                               const std::vector<Section>& sections,
                               const std::string& source_name) {
  RecordAssessment engine(record.header, options, sections, source_name);
  const std::size_t n = record.rows();
  std::vector<std::span<const double>> columns(record.columns.size());
  for (std::size_t start = 0; start < n; start += options.block_rows) {
    const std::size_t rows = std::min(options.block_rows, n - start);
    for (std::size_t c = 0; c < columns.size(); ++c) {
      columns[c] = std::span<const double>(record.columns[c]).subspan(start, rows);
    }
    engine.push(columns, rows);
  }
  return engine.finish();
}

AssessmentResult assess_file(const std::filesystem::path& forces, const AssessOptions& options) {
  if (const std::string problem = validate_before_record(options); !problem.empty()) {
    throw InputError(problem);
  }
  // Fail on a bad profile or sections file before reading a long record.
  StandardProfile profile = builtin_profile(options.standard);
  if (options.profile_file) apply_profile_file(profile, options.profile_file->string());
  std::vector<Section> sections;
  if (options.sections) sections = read_sections(*options.sections);
  acquisition::ReadOptions read_options;
  read_options.block_rows = options.block_rows;
  const auto reader = acquisition::open_record(forces, read_options);
  RecordAssessment engine(reader->header(), options, sections, forces.string());
  acquisition::Progress progress("assessing",
                                 options.progress && acquisition::Progress::stderr_is_terminal());
  acquisition::Block block;
  std::vector<std::span<const double>> columns(reader->header().channels.size());
  while (const std::size_t rows = reader->read(block)) {
    for (std::size_t c = 0; c < columns.size(); ++c) columns[c] = block.column(c);
    engine.push(columns, rows);
    progress.update(reader->progress());
  }
  progress.finish();
  return engine.finish();
}

}  // namespace railval::assessment
