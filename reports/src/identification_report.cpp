#include "railval/reports/identification_report.hpp"

#include <fmt/format.h>

#include <set>
#include <variant>

namespace railval::reports {
namespace {

namespace va = validation;

// The time-history channels a test is fitted on, with their abscissa.
std::vector<std::pair<std::string, std::string>> fitted_channels(
    const va::IdentificationSetup& setup, const std::string& test) {
  std::vector<std::pair<std::string, std::string>> out;
  std::set<std::string> seen;
  for (const va::ResidualSpec& r : setup.residuals) {
    if (!r.tests.empty() && std::find(r.tests.begin(), r.tests.end(), test) == r.tests.end())
      continue;
    if (const auto* b = std::get_if<va::TimeHistoryBlock>(&r.block))
      for (const std::string& c : b->channels)
        if (seen.insert(c).second) out.emplace_back(c, b->abscissa);
  }
  return out;
}

Series series_of(const acquisition::Record& record, const std::string& channel,
                 const std::string& abscissa, const std::string& name, const std::string& source) {
  Series s;
  s.channel = name;
  s.source = source;
  s.x_unit.assign(1, abscissa == "distance_m" ? 'm' : 's');  // (not operator=: GCC 12 -Wrestrict, bug 105651)
  const auto& header = record.header;
  if (const auto c = header.find(channel)) s.y_unit = header.channels[*c].unit;
  if (header.has(abscissa) && header.has(channel)) {
    s.x = record.column(abscissa);
    s.y = record.column(channel);
  }
  return s;
}

}  // namespace

HtmlReport identification_report(const std::string& title, const va::Identification& id,
                                 const va::IdentificationOutcome& o,
                                 const std::vector<va::TheoryBesideTest>& before,
                                 const std::vector<va::TheoryBesideTest>& after,
                                 std::vector<std::pair<std::string, std::string>> settings) {
  HtmlReport report(title);
  const va::FitSummary& f = o.fit;
  settings.emplace_back("termination", f.termination);
  settings.emplace_back("cost", fmt::format("{:.6g} -> {:.6g}", f.initial_cost, f.final_cost));
  settings.emplace_back("iterations / evaluations",
                        fmt::format("{} / {} in {:.1f} s", f.iterations, f.evaluations, f.wall_s));
  settings.emplace_back("residuals", fmt::format("{} (variance s^2 = {:.4g})", f.residuals,
                                                 f.residual_variance));
  report.add_settings(std::move(settings));

  Table estimates{"Estimates (standard errors scaled by the residual variance)",
                  {"parameter", "unit", "start", "estimate", "standard error", "lower", "upper",
                   "at bound"},
                  {},
                  7};
  for (std::size_t k = 0; k < f.parameters.size(); ++k) {
    const va::ParameterEstimate& e = f.parameters[k];
    estimates.rows.push_back({e.name, id.fitted().unit(k), fmt::format("{:.6g}", e.start),
                              fmt::format("{:.6g}", e.estimate),
                              fmt::format("{:.3g}", e.standard_error), fmt::format("{:.6g}", e.lower),
                              fmt::format("{:.6g}", e.upper),
                              e.at_lower ? "fail: lower" : e.at_upper ? "fail: upper" : "ok"});
  }
  report.add_table(std::move(estimates));

  Table correlation{"Correlation of the estimates", {"parameter"}, {}, std::nullopt};
  for (const va::ParameterEstimate& e : f.parameters) correlation.columns.push_back(e.name);
  for (Eigen::Index i = 0; i < f.correlation.rows(); ++i) {
    std::vector<std::string> row{f.parameters[static_cast<std::size_t>(i)].name};
    for (Eigen::Index j = 0; j < f.correlation.cols(); ++j)
      row.push_back(fmt::format("{:+.3f}", f.correlation(i, j)));
    correlation.rows.push_back(std::move(row));
  }
  report.add_table(std::move(correlation));

  if (!f.non_identifiable.empty()) {
    Table warnings{"Not identifiable from these data", {"combination", "singular value ratio", "verdict"}, {}, 2};
    for (const va::NonIdentifiable& n : f.non_identifiable)
      warnings.rows.push_back({n.text, fmt::format("{:.3g}", n.singular_value_ratio), "warn"});
    report.add_table(std::move(warnings));
  }

  Table groups{"Cost per residual group (0.5 sum r^2)",
               {"test", "block", "kind", "residuals", "before", "after"}, {}, std::nullopt};
  for (std::size_t g = 0; g < id.groups().size(); ++g) {
    const va::ResidualGroup& r = id.groups()[g];
    groups.rows.push_back({r.test, r.block, r.kind, std::to_string(r.count),
                           g < o.group_cost_before.size() ? fmt::format("{:.4g}", o.group_cost_before[g]) : "",
                           g < o.group_cost_after.size() ? fmt::format("{:.4g}", o.group_cost_after[g]) : ""});
  }
  report.add_table(std::move(groups));

  for (std::size_t t = 0; t < before.size() && t < after.size(); ++t) {
    std::vector<Series> series;
    for (const auto& [channel, abscissa] : fitted_channels(id.setup(), before[t].test)) {
      series.push_back(series_of(*before[t].test_record, channel, abscissa, channel, "test"));
      series.push_back(series_of(before[t].theory, channel, abscissa, channel, "theory at the start"));
      series.push_back(series_of(after[t].theory, channel, abscissa, channel, "theory at the estimate"));
    }
    if (!series.empty())
      report.add_time_histories(
          fmt::format("Test {} (run {}, vehicle {}): test and theory before and after", before[t].test,
                      before[t].run, before[t].position),
          std::move(series));
  }
  return report;
}

}  // namespace railval::reports
