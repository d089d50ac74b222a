#include "railval/assessment/assess.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <span>

#include "assessment_engine.hpp"
#include "railval/acquisition/input_error.hpp"
#include "railval/acquisition/progress.hpp"
#include "railval/acquisition/record_io.hpp"
#include "railval/assessment/record_assessment.hpp"

// Public API of the assessment on a whole record or a file: both feed a
// RecordAssessment (record_assessment.cpp) in blocks of options.block_rows rows.

namespace railval::assessment {

using acquisition::Record;
using acquisition::RecordHeader;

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
  if (const std::string problem = detail::validate_before_record(options); !problem.empty()) {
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
  while (reader->read(block) > 0) {
    engine.push(block);
    progress.update(reader->progress());
  }
  progress.finish();
  return engine.finish();
}

}  // namespace railval::assessment
