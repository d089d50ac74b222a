#pragma once
// Track sections for per-section results: CSV `start_m,end_m,kind,radius_m`
// (docs/formats.md), distances on the record's distance_m. A
// sample belongs to a section when start_m <= distance < end_m.

#include <filesystem>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "railval/acquisition/csv_table.hpp"

namespace railval::assessment {

enum class SectionKind { kStraight, kTransition, kCurve };
std::string_view to_string(SectionKind kind);

struct Section {
  double start_m = 0;  // [m] on distance_m, inclusive
  double end_m = 0;    // [m], exclusive
  SectionKind kind = SectionKind::kStraight;
  std::optional<double> radius_m;  // unsigned curve radius [m]; none for straight
  std::string label;  // the `section` column: "S<k>_<kind>[_R<radius>]", k from 1 in file order

  bool contains(double distance_m) const { return distance_m >= start_m && distance_m < end_m; }
};

// Validates and converts a sections table: start < end, kind one of
// straight|transition|curve, radius > 0 required for a curve, empty for a
// straight, optional for a transition; sections must not overlap. Errors
// throw InputError naming the file, row (file line) and column.
std::vector<Section> parse_sections(const acquisition::CsvTable& table);
std::vector<Section> read_sections(const std::filesystem::path& path);

}  // namespace railval::assessment
