#include "railval/validation/identification_result.hpp"

#include <fmt/format.h>
#include <toml++/toml.h>

#include <sstream>

namespace railval::validation {
namespace {

toml::array numbers(const std::vector<double>& v) {
  toml::array a;
  for (double x : v) a.push_back(x);
  return a;
}

std::string at_bound(const ParameterEstimate& e) {
  return e.at_lower ? "lower" : e.at_upper ? "upper" : "no";
}

}  // namespace

bool converged(const FitSummary& f) { return f.usable && f.termination.rfind("CONVERGENCE", 0) == 0; }

std::string identification_result_toml(const Identification& id,
                                       const IdentificationOutcome& o) {
  const FitSummary& f = o.fit;
  toml::table top;
  top.insert("setup", id.setup().file.string());
  if (!id.setup().title.empty()) top.insert("title", id.setup().title);

  toml::table fit;
  fit.insert("usable", f.usable);
  fit.insert("converged", converged(f));
  fit.insert("termination", f.termination);
  fit.insert("initial_cost", f.initial_cost);
  fit.insert("final_cost", f.final_cost);
  fit.insert("residuals", static_cast<std::int64_t>(f.residuals));
  fit.insert("residual_variance", f.residual_variance);
  fit.insert("iterations", f.iterations);
  fit.insert("evaluations", static_cast<std::int64_t>(f.evaluations));
  fit.insert("batches", static_cast<std::int64_t>(f.batches));
  fit.insert("wall_s", f.wall_s);
  fit.insert("covariance", f.covariance_ok ? std::string("ok") : f.covariance_message);
  top.insert("fit", std::move(fit));

  toml::array parameters;
  for (std::size_t k = 0; k < f.parameters.size(); ++k) {
    const ParameterEstimate& e = f.parameters[k];
    toml::table p;
    p.insert("path", id.fitted().specs()[k].path);
    toml::array vehicles;
    for (const std::string& v : id.fitted().vehicles_of(k)) vehicles.push_back(v);
    p.insert("vehicles", std::move(vehicles));
    p.insert("unit", id.fitted().unit(k));
    p.insert("start", e.start);
    p.insert("estimate", e.estimate);
    p.insert("standard_error", e.standard_error);
    p.insert("lower", e.lower);
    p.insert("upper", e.upper);
    p.insert("at_bound", at_bound(e));
    parameters.push_back(std::move(p));
  }
  top.insert("parameter", std::move(parameters));

  toml::table correlation;
  toml::array names, matrix;
  for (const ParameterEstimate& e : f.parameters) names.push_back(e.name);
  for (Eigen::Index i = 0; i < f.correlation.rows(); ++i) {
    std::vector<double> row(static_cast<std::size_t>(f.correlation.cols()));
    for (Eigen::Index j = 0; j < f.correlation.cols(); ++j)
      row[static_cast<std::size_t>(j)] = f.correlation(i, j);
    matrix.push_back(numbers(row));
  }
  correlation.insert("parameters", std::move(names));
  correlation.insert("matrix", std::move(matrix));
  top.insert("correlation", std::move(correlation));

  toml::array warnings;
  for (const NonIdentifiable& n : f.non_identifiable) {
    toml::table w;
    w.insert("text", fmt::format("not identifiable from these data: {}", n.text));
    w.insert("singular_value_ratio", n.singular_value_ratio);
    w.insert("combination", numbers(n.combination));
    warnings.push_back(std::move(w));
  }
  top.insert("warning", std::move(warnings));

  toml::array starts;
  for (const StartResult& s : f.starts) {
    toml::table t;
    t.insert("start", numbers(s.start));
    t.insert("estimate", numbers(s.estimate));
    t.insert("initial_cost", s.initial_cost);
    t.insert("final_cost", s.final_cost);
    t.insert("iterations", s.iterations);
    t.insert("termination", s.termination);
    starts.push_back(std::move(t));
  }
  top.insert("start", std::move(starts));

  toml::array groups;
  for (std::size_t g = 0; g < id.groups().size(); ++g) {
    const ResidualGroup& r = id.groups()[g];
    toml::table t;
    t.insert("test", r.test);
    t.insert("block", r.block);
    t.insert("kind", r.kind);
    t.insert("residuals", static_cast<std::int64_t>(r.count));
    if (g < o.group_cost_before.size()) t.insert("cost_before", o.group_cost_before[g]);
    if (g < o.group_cost_after.size()) t.insert("cost_after", o.group_cost_after[g]);
    groups.push_back(std::move(t));
  }
  top.insert("residual_group", std::move(groups));

  std::ostringstream out;
  out << "# railval identify: the fitted parameters (docs/formats.md \"Identification result\").\n"
         "# Standard errors are from the covariance at the optimum scaled by the residual\n"
         "# variance; costs are 0.5 * sum of squared (robust-loss) residuals.\n"
      << toml::toml_formatter(top, toml::toml_formatter::default_flags &
                                       ~toml::format_flags::allow_literal_strings)
      << "\n";
  return out.str();
}

std::string estimates_text(const Identification& id, const FitSummary& f) {
  std::string out;
  for (std::size_t k = 0; k < f.parameters.size(); ++k) {
    const ParameterEstimate& e = f.parameters[k];
    const std::string& unit = id.fitted().unit(k);
    out += fmt::format("  {:<52} {:>12.6g} +- {:<10.3g}{} (start {:.6g}, [{:.6g}, {:.6g}]){}\n",
                       e.name, e.estimate, e.standard_error, unit.empty() ? "" : " " + unit,
                       e.start, e.lower, e.upper,
                       e.at_lower ? "  AT LOWER BOUND" : e.at_upper ? "  AT UPPER BOUND" : "");
  }
  for (const NonIdentifiable& n : f.non_identifiable)
    out += fmt::format("  warning: not identifiable from these data: {}\n", n.text);
  return out;
}

}  // namespace railval::validation
