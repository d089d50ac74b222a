#include "railval/assessment/sections.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <numeric>

#include "railval/acquisition/input_error.hpp"
#include "railval/acquisition/number_format.hpp"

namespace railval::assessment {

std::string_view to_string(SectionKind kind) {
  switch (kind) {
    case SectionKind::kStraight:
      return "straight";
    case SectionKind::kTransition:
      return "transition";
    case SectionKind::kCurve:
      return "curve";
  }
  return "?";
}

std::vector<Section> parse_sections(const acquisition::CsvTable& table) {
  const std::string& file = table.name();
  const std::size_t c_start = table.require_column("start_m");
  const std::size_t c_end = table.require_column("end_m");
  const std::size_t c_kind = table.require_column("kind");
  const std::size_t c_radius = table.require_column("radius_m");
  if (table.rows() == 0)
    throw_input_error({.file = file}, "expected at least one section, got none");
  std::vector<Section> sections;
  for (std::size_t r = 0; r < table.rows(); ++r) {
    const std::int64_t line = table.line_of(r);
    Section s;
    s.start_m = table.number(r, c_start);
    s.end_m = table.number(r, c_end);
    if (!(s.start_m < s.end_m)) {
      throw_input_error({.file = file, .row = line, .channel = "end_m"},
                        fmt::format("expected end_m > start_m = {}, got {}", s.start_m, s.end_m));
    }
    const std::string& kind = table.text(r, c_kind);
    if (kind == "straight") {
      s.kind = SectionKind::kStraight;
    } else if (kind == "transition") {
      s.kind = SectionKind::kTransition;
    } else if (kind == "curve") {
      s.kind = SectionKind::kCurve;
    } else {
      throw_input_error({.file = file, .row = line, .channel = "kind"},
                        fmt::format("expected straight, transition or curve, got '{}'", kind));
    }
    s.radius_m = table.optional_number(r, c_radius);
    if (s.kind == SectionKind::kCurve && !s.radius_m) {
      throw_input_error({.file = file, .row = line, .channel = "radius_m"},
                        "expected the radius of a curve, got an empty field");
    }
    if (s.kind == SectionKind::kStraight && s.radius_m) {
      throw_input_error(
          {.file = file, .row = line, .channel = "radius_m"},
          fmt::format("expected an empty radius for a straight, got {}", *s.radius_m));
    }
    if (s.radius_m && !(*s.radius_m > 0)) {
      throw_input_error({.file = file, .row = line, .channel = "radius_m"},
                        fmt::format("expected an unsigned radius > 0, got {}", *s.radius_m));
    }
    s.label = fmt::format("S{}_{}", r + 1, to_string(s.kind));
    if (s.radius_m) s.label += "_R" + acquisition::format_double(*s.radius_m);
    sections.push_back(std::move(s));
  }
  // Overlap check in distance order; report the later row of the pair.
  std::vector<std::size_t> order(sections.size());
  std::iota(order.begin(), order.end(), 0);
  std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
    return sections[a].start_m < sections[b].start_m;
  });
  for (std::size_t k = 1; k < order.size(); ++k) {
    const Section& prev = sections[order[k - 1]];
    const Section& cur = sections[order[k]];
    if (cur.start_m < prev.end_m) {
      const std::size_t row = std::max(order[k - 1], order[k]);
      throw_input_error({.file = file, .row = table.line_of(row), .channel = "start_m"},
                        fmt::format("section [{}, {}) m overlaps section [{}, {}) m (file line {})",
                                    sections[row].start_m, sections[row].end_m,
                                    sections[row == order[k] ? order[k - 1] : order[k]].start_m,
                                    sections[row == order[k] ? order[k - 1] : order[k]].end_m,
                                    table.line_of(row == order[k] ? order[k - 1] : order[k])));
    }
  }
  return sections;
}

std::vector<Section> read_sections(const std::filesystem::path& path) {
  return parse_sections(acquisition::CsvTable::read(path));
}

}  // namespace railval::assessment
