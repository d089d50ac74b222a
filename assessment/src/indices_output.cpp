// INDICES.csv, INDICES.settings.toml and the per-vehicle summary (docs/formats.md).
#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <optional>
#include <sstream>
#include <stdexcept>

#include "railval/acquisition/atomic_output.hpp"
#include "railval/acquisition/csv_table.hpp"
#include "railval/acquisition/input_error.hpp"
#include "railval/acquisition/input_files.hpp"
#include "railval/acquisition/number_format.hpp"
#include "railval/assessment/assess.hpp"

namespace railval::assessment {
namespace {

std::string field(const std::optional<double>& v) {
  return v && !std::isnan(*v) ? acquisition::format_double(*v) : std::string();
}

void write_text(const acquisition::AtomicOutput& output, const std::string& text) {
  std::ofstream out(output.temporary(), std::ios::binary | std::ios::trunc);
  out << text;
  out.close();
  if (!out) {
    throw std::runtime_error("cannot write " + output.target().string() + " (via " +
                             output.temporary().string() + ")");
  }
}

std::string indices_csv_text(const AssessmentResult& result) {
  std::string out =
      "item,index,value,unit,limit,verdict,time_s,distance_m,speed_kmh,section,limit2\n";
  for (const IndexRow& r : result.rows) {
    out += fmt::format("{},{},{},{},{},{},{},{},{},{},{}\n", r.item, r.index,
                       field(std::optional<double>(r.value)), r.unit, field(r.limit), r.verdict,
                       field(r.time_s), field(r.distance_m), field(r.speed_kmh), r.section,
                       field(r.limit2));
  }
  return out;
}

std::string settings_text(const AssessmentResult& result) {
  const AssessOptions& o = result.options;
  toml::table run{
      {"source", result.source_name},
      {"standard", o.standard},
      {"profile_file", o.profile_file ? o.profile_file->string() : std::string()},
      {"vehicle_class", std::string(to_string(o.vehicle_class))},
      {"sections_file", o.sections ? o.sections->string() : std::string()},
      {"sample_rate_hz", result.sample_rate_hz},
      {"samples", static_cast<std::int64_t>(result.samples)},
      {"running_direction", result.running_direction},
      {"time_step_tolerance", o.time_step_tolerance},
  };
  // A train record without the override has one static axle load per vehicle (below).
  if (!result.train_record || o.static_axle_load_kN != 0) {
    run.insert("static_axle_load_kN", o.static_axle_load_kN);
  }
  if (result.axle_lateral_limit_kN)
    run.insert("axle_lateral_limit_kN", *result.axle_lateral_limit_kN);
  if (result.train_record) {
    toml::array vehicles;
    for (const VehicleResult& v : result.vehicles) {
      toml::table t{{"position", v.position},
                    {"prefix", v.prefix},
                    {"vehicle", v.type},
                    {"static_axle_load_kN", v.static_axle_load_kN},
                    {"static_axle_load_source",
                     std::string(v.static_axle_load_from_record ? "record" : "option")}};
      if (v.mass_kg) t.insert("mass_kg", *v.mass_kg);
      if (v.axle_lateral_limit_kN) t.insert("axle_lateral_limit_kN", *v.axle_lateral_limit_kN);
      vehicles.push_back(std::move(t));
    }
    run.insert("vehicles", std::move(vehicles));
  }
  toml::array sections;
  for (const Section& s : result.sections) {
    toml::table t{{"label", s.label},
                  {"start_m", s.start_m},
                  {"end_m", s.end_m},
                  {"kind", std::string(to_string(s.kind))}};
    if (s.radius_m) t.insert("radius_m", *s.radius_m);
    sections.push_back(std::move(t));
  }
  run.insert("sections", std::move(sections));
  toml::table root = profile_to_toml(result.profile);
  root.insert("run", std::move(run));
  std::ostringstream text;
  text << "# Settings used by railval assess. The profile keys (all but [run]) can be\n"
          "# given back as --profile-file to repeat the assessment.\n"
       << to_toml_text(root);
  return text.str();
}

}  // namespace

std::vector<VehicleSummaryRow> vehicle_summary(const AssessmentResult& result) {
  return vehicle_summary(result, {});
}

std::vector<VehicleSummaryRow> vehicle_summary(
    const AssessmentResult& result, const std::function<bool(const IndexRow&)>& include) {
  std::vector<VehicleSummaryRow> out;
  for (const VehicleResult& v : result.vehicles) {
    // Indices in the order they first occur in the vehicle's rows (that of INDICES.csv).
    std::vector<std::string> indices;
    for (std::size_t r = v.first_row; r < v.end_row; ++r) {
      const std::string& index = result.rows[r].index;
      if (std::find(indices.begin(), indices.end(), index) == indices.end()) {
        indices.push_back(index);
      }
    }
    for (const std::string& index : indices) {
      const IndexRow* largest = nullptr;  // first row with the largest value
      const IndexRow* first = nullptr;
      bool any_fail = false;
      for (std::size_t r = v.first_row; r < v.end_row; ++r) {
        const IndexRow& row = result.rows[r];
        if (row.index != index || (include && !include(row))) continue;
        if (!first) first = &row;
        any_fail = any_fail || row.verdict == "fail";
        if (!std::isnan(row.value) && (!largest || row.value > largest->value)) largest = &row;
      }
      if (first == nullptr) continue;  // every row of the index left out
      VehicleSummaryRow s;
      s.vehicle = v.type;
      s.position = v.position;
      s.index = index;
      const IndexRow& governing = largest ? *largest : *first;
      s.value = governing.value;
      s.limit = governing.limit;
      s.verdict = any_fail ? "fail" : governing.verdict;
      out.push_back(std::move(s));
    }
  }
  return out;
}

std::string vehicle_summary_csv(const AssessmentResult& result) {
  std::string out = "vehicle,position,index,value,limit,verdict\n";
  for (const VehicleSummaryRow& r : vehicle_summary(result)) {
    out += fmt::format("{},{},{},{},{},{}\n", acquisition::csv_field(r.vehicle), r.position,
                       r.index, field(std::optional<double>(r.value)), field(r.limit), r.verdict);
  }
  return out;
}

std::filesystem::path settings_path_for(const std::filesystem::path& indices_csv) {
  std::filesystem::path settings = indices_csv;
  settings.replace_extension(".settings.toml");
  return settings;
}

void refuse_overwriting_inputs(const AssessmentResult& result,
                               const std::filesystem::path& indices_csv) {
  const std::filesystem::path none;
  const std::filesystem::path forces(result.source_name);
  const std::filesystem::path& sections = result.options.sections ? *result.options.sections : none;
  const std::filesystem::path& profile =
      result.options.profile_file ? *result.options.profile_file : none;
  for (const std::filesystem::path& output : {indices_csv, settings_path_for(indices_csv)}) {
    acquisition::refuse_overwriting_inputs(output, {forces, sections, profile});
  }
}

namespace {

void write_outputs(const AssessmentResult& result, const std::filesystem::path& indices_csv,
                   const std::filesystem::path* by_vehicle_csv) {
  refuse_overwriting_inputs(result, indices_csv);
  if (by_vehicle_csv) {
    const std::filesystem::path none;
    const std::filesystem::path& sections =
        result.options.sections ? *result.options.sections : none;
    const std::filesystem::path& profile =
        result.options.profile_file ? *result.options.profile_file : none;
    acquisition::refuse_overwriting_inputs(
        *by_vehicle_csv, {std::filesystem::path(result.source_name), sections, profile});
    for (const std::filesystem::path& other : {indices_csv, settings_path_for(indices_csv)}) {
      if (acquisition::same_file(*by_vehicle_csv, other)) {
        throw_input_error({.file = by_vehicle_csv->string()},
                          fmt::format("expected a per-vehicle summary path other than the "
                                      "output '{}'",
                                      other.string()));
      }
    }
  }
  acquisition::AtomicOutput csv(indices_csv);
  acquisition::AtomicOutput settings(settings_path_for(indices_csv));
  std::optional<acquisition::AtomicOutput> summary;
  if (by_vehicle_csv) summary.emplace(*by_vehicle_csv);
  write_text(csv, indices_csv_text(result));
  write_text(settings, settings_text(result));
  if (summary) write_text(*summary, vehicle_summary_csv(result));
  // The table first: if its rename fails, nothing has changed (an earlier
  // run's files stay intact). If a later rename fails, the new files
  // renamed before it are taken back, so no table is ever left without its
  // settings (or summary), and an earlier run's settings file is never removed.
  csv.commit();
  bool settings_renamed = false;
  try {
    settings.commit();
    settings_renamed = true;
    if (summary) summary->commit();
  } catch (...) {
    std::error_code ignored;
    std::filesystem::remove(csv.target(), ignored);
    if (settings_renamed) std::filesystem::remove(settings.target(), ignored);
    throw;
  }
}

}  // namespace

void write_indices(const AssessmentResult& result, const std::filesystem::path& indices_csv) {
  write_outputs(result, indices_csv, nullptr);
}

void write_indices(const AssessmentResult& result, const std::filesystem::path& indices_csv,
                   const std::filesystem::path& by_vehicle_csv) {
  write_outputs(result, indices_csv, &by_vehicle_csv);
}

}  // namespace railval::assessment
