#include "railval/reports/campaign_report.hpp"

#include <fmt/format.h>

#include <cmath>

namespace railval::reports {
namespace {

std::string number(double v) { return std::isfinite(v) ? fmt::format("{:.4g}", v) : "-"; }

const char* state_text(validation::RunOutcome::State s) {
  switch (s) {
    case validation::RunOutcome::State::kKept:
      return "kept";
    case validation::RunOutcome::State::kDone:
      return "done";
    default:
      return "fail";
  }
}

}  // namespace

std::vector<PositionPoint> position_points(const std::vector<validation::PositionRow>& rows) {
  std::vector<PositionPoint> points;
  points.reserve(rows.size());
  for (const validation::PositionRow& r : rows)
    points.push_back({r.group, r.mode, r.line, r.speed_kmh, r.position, r.vehicle, r.index,
                      r.value, r.limit, r.verdict, r.index == "axle_lateral_force" ? "kN" : "1"});
  return points;
}

HtmlReport campaign_report(const validation::Campaign& c, const validation::CampaignSummary& s,
                           const validation::CampaignOptions& o) {
  HtmlReport report(c.title);
  std::vector<std::pair<std::string, std::string>> settings = {
      {"campaign file", c.file.string()},
      {"runs", fmt::format("{} ({} done, {} kept, {} failed)", s.runs, s.done, s.kept, s.failed)},
      {"groups", std::to_string(c.groups.size())},
      {"modes", std::to_string(c.modes.size())},
      {"lines", std::to_string(c.lines.size())},
      {"standard", c.assess.standard},
      {"profile file", c.assess.profile_file ? c.assess.profile_file->string() : "-"},
      {"sections", c.sections_file ? c.sections_file->string() : "one per segment of each line"},
      {"vehicle library", o.library_dir.string()},
      {"coupler library", o.couplers_dir.string()},
      {"execution", s.execution.brief()},
  };
  for (const validation::CampaignGroup& g : c.groups)
    settings.emplace_back("group " + g.name, g.formation);
  for (const validation::CampaignLine& l : c.lines)
    settings.emplace_back("line " + l.name, l.case_file.string());
  report.add_settings(std::move(settings));
  report.add_positions(position_points(s.positions));

  Table runs{"Runs", {"run", "state", "wall [s]", "rank", "message"}, {}, 1};
  for (const validation::RunOutcome& r : s.outcomes)
    runs.rows.push_back({r.id, state_text(r.state), fmt::format("{:.1f}", r.wall_s),
                         std::to_string(r.rank), r.message});
  report.add_table(std::move(runs));

  Table failing{"Positions that fail their limit",
                {"group", "mode", "speed [km/h]", "line", "vehicle", "position", "index", "value",
                 "limit", "verdict"},
                {},
                9};
  for (const validation::PositionRow& r : s.positions)
    if (r.verdict == "fail")
      failing.rows.push_back({r.group, r.mode, number(r.speed_kmh), r.line, r.vehicle,
                              std::to_string(r.position), r.index, number(r.value),
                              r.limit ? number(*r.limit) : "-", r.verdict});
  report.add_table(std::move(failing));
  return report;
}

}  // namespace railval::reports
