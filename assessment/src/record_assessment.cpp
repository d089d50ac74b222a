#include "railval/assessment/record_assessment.hpp"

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

// The streaming assessment of a record: finds the vehicles of a train
// record and feeds every block to one detail::AssessmentEngine per judged
// vehicle (assessment_engine.hpp does the work).

namespace railval::assessment {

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

}  // namespace

// The options validated before the record is read: a static axle load of 0
// may still come from a train record's attributes.
std::string detail::validate_before_record(const AssessOptions& options) {
  AssessOptions probe = options;
  if (probe.static_axle_load_kN == 0) probe.static_axle_load_kN = 1;
  return probe.validate();
}

// One engine per judged vehicle, all fed the same blocks; the single-vehicle
// result is the engine's own.
struct RecordAssessment::Impl {
  Impl(const RecordHeader& header, const AssessOptions& options,
       const std::vector<Section>& sections, const std::string& source, SeriesObserver* observer)
      : options_(options) {
    if (const std::string problem = detail::validate_before_record(options); !problem.empty()) {
      throw InputError(problem);
    }
    train_ = is_train_record(header);
    plan_ = plan_vehicles(header, options, source);
    for (const PlannedVehicle& v : plan_) {
      AssessOptions o = options;
      o.static_axle_load_kN = v.info.static_axle_load_kN;
      engines_.push_back(std::make_unique<AssessmentEngine>(header, o, sections, source, v.scope));
      if (observer != nullptr) engines_.back()->observe(observer, v.info.position);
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

  AssessOptions options_;
  bool train_ = false;
  std::vector<PlannedVehicle> plan_;
  std::vector<std::unique_ptr<AssessmentEngine>> engines_;
  std::vector<std::span<const double>> columns_;  // push(Block)'s column views, reused
};


RecordAssessment::RecordAssessment(const RecordHeader& header, const AssessOptions& options,
                                   const std::vector<Section>& sections,
                                   const std::string& source_name, SeriesObserver* observer)
    : impl_(std::make_unique<Impl>(header, options, sections, source_name, observer)) {}
RecordAssessment::~RecordAssessment() = default;
RecordAssessment::RecordAssessment(RecordAssessment&&) noexcept = default;
RecordAssessment& RecordAssessment::operator=(RecordAssessment&&) noexcept = default;

void RecordAssessment::push(std::span<const std::span<const double>> columns, std::size_t rows) {
  impl_->push(columns, rows);
}

void RecordAssessment::push(const acquisition::Block& block) {
  impl_->columns_.resize(block.channels());
  for (std::size_t c = 0; c < block.channels(); ++c) impl_->columns_[c] = block.column(c);
  impl_->push(impl_->columns_, block.rows());
}

AssessmentResult RecordAssessment::finish() { return impl_->finish(); }

AssessingWriter::AssessingWriter(const RecordHeader& header, const AssessOptions& options,
                                 const std::vector<Section>& sections,
                                 const std::string& source_name,
                                 acquisition::RecordWriter* forward, SeriesObserver* observer)
    : assessment_(header, options, sections, source_name, observer), forward_(forward) {}

void AssessingWriter::write(const acquisition::Block& block) {
  assessment_.push(block);
  if (forward_ != nullptr) forward_->write(block);
}

void AssessingWriter::commit() {
  if (forward_ != nullptr) forward_->commit();
}

bool is_train_record(const RecordHeader& header) {
  for (const acquisition::Channel& channel : header.channels) {
    const auto prefix = vehicle_prefix(channel.name);
    if (prefix && is_judged_channel(std::string_view(channel.name).substr(prefix->length))) {
      return true;
    }
  }
  return false;
}


}  // namespace railval::assessment
