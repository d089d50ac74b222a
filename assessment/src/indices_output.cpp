// INDICES.csv and INDICES.settings.toml (docs/formats.md).
#include <fmt/format.h>

#include <cmath>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include "railval/acquisition/atomic_output.hpp"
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
      {"static_axle_load_kN", o.static_axle_load_kN},
      {"vehicle_class", std::string(to_string(o.vehicle_class))},
      {"sections_file", o.sections ? o.sections->string() : std::string()},
      {"sample_rate_hz", result.sample_rate_hz},
      {"samples", static_cast<std::int64_t>(result.samples)},
      {"running_direction", result.running_direction},
      {"time_step_tolerance", o.time_step_tolerance},
  };
  if (result.axle_lateral_limit_kN)
    run.insert("axle_lateral_limit_kN", *result.axle_lateral_limit_kN);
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

void write_indices(const AssessmentResult& result, const std::filesystem::path& indices_csv) {
  refuse_overwriting_inputs(result, indices_csv);
  acquisition::AtomicOutput csv(indices_csv);
  acquisition::AtomicOutput settings(settings_path_for(indices_csv));
  write_text(csv, indices_csv_text(result));
  write_text(settings, settings_text(result));
  // The table first: if its rename fails, nothing has changed (an earlier
  // run's pair stays intact). If the settings rename then fails, the new
  // table is taken back, so no table is ever left without its settings, and
  // an earlier run's settings file is never removed.
  csv.commit();
  try {
    settings.commit();
  } catch (...) {
    std::error_code ignored;
    std::filesystem::remove(csv.target(), ignored);
    throw;
  }
}

}  // namespace railval::assessment
