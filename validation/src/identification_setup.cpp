#include "railval/validation/identification_setup.hpp"

#include <fmt/format.h>

#include <cmath>
#include <limits>
#include <set>

#include "railval/acquisition/input_error.hpp"
#include "railval/acquisition/toml_reader.hpp"
#include "railval/validation/campaign.hpp"

namespace railval::validation {
namespace {

namespace fs = std::filesystem;
using acquisition::TomlBound;
using acquisition::TomlTableReader;

std::vector<std::string> strings(const TomlTableReader& t, std::string_view k, std::string_view what) {
  const toml::array* list = t.raw().get(k) ? t.raw().get(k)->as_array() : nullptr;
  if (list == nullptr || list->empty()) t.fail(k, nullptr, fmt::format("expected an array of {}", what));
  std::vector<std::string> out;
  for (const toml::node& n : *list) {
    if (!n.is_string()) t.fail(k, &n, fmt::format("expected {} (strings)", what));
    out.push_back(n.as_string()->get());
  }
  return out;
}

std::pair<double, double> window(const TomlTableReader& t, std::string_view k, std::string_view unit) {
  const std::vector<double> w = t.numbers(k, unit);
  if (w.size() != 2 || !(w[0] < w[1]))
    t.fail(k, nullptr, fmt::format("expected [FROM, TO] with FROM < TO in {}", unit));
  return {w[0], w[1]};
}

int whole(const TomlTableReader& t, std::string_view k, double v, double min) {
  if (v != std::round(v) || v < min || v > 1e9)
    t.fail(k, nullptr, fmt::format("expected a whole number >= {}, got {}", min, v));
  return static_cast<int>(v);
}

// sigma = ..., or weight = w (sigma = 1/w).
double sigma_of(const TomlTableReader& t, std::string_view sigma_key, std::string_view unit) {
  if (t.has(sigma_key) && t.has("weight"))
    t.fail("weight", nullptr, fmt::format("expected {} or weight, not both", sigma_key));
  if (t.has("weight")) return 1.0 / t.number("weight", fmt::format("1/{}", unit), TomlBound::kPositive);
  return t.optional_number(sigma_key, unit, TomlBound::kPositive).value_or(1.0);
}

FittedParameterSpec read_parameter(const TomlTableReader& t) {
  t.only({"path", "vehicles", "start", "lower", "upper", "scale", "relative_step"});
  FittedParameterSpec p;
  p.line = t.line_of("path");
  p.path = t.string("path");
  if (t.has("vehicles")) p.vehicles = strings(t, "vehicles", "vehicle type names");
  p.start = t.optional_number("start", "the key's unit");
  p.lower = t.number("lower", "the key's unit");
  p.upper = t.number("upper", "the key's unit");
  p.scale = t.optional_number("scale", "the key's unit", TomlBound::kPositive);
  p.relative_step = t.optional_number("relative_step", "", TomlBound::kPositive).value_or(p.relative_step);
  if (p.relative_step > 0.5)
    t.fail("relative_step", nullptr,
           fmt::format("expected a finite-difference step of at most 0.5 of the scale, got {}",
                       p.relative_step));
  return p;
}

ResidualSpec read_residual(const TomlTableReader& t) {
  ResidualSpec r;
  r.line = t.line_of("kind");
  const std::string kind = t.string("kind");
  if (kind == "time_history") {
    t.only({"kind", "tests", "channels", "abscissa", "window", "step", "lowpass_Hz", "remove_mean",
            "sigma", "weight", "max_shift"});
    TimeHistoryBlock b;
    b.channels = strings(t, "channels", "channel names");
    if (t.has("abscissa")) b.abscissa = t.string("abscissa");
    const std::string unit = b.abscissa == "distance_m" ? "m" : "s";
    if (t.has("window")) std::tie(b.from, b.to) = window(t, "window", unit);
    b.step = t.optional_number("step", unit, TomlBound::kPositive).value_or(b.step);
    b.lowpass_Hz = t.optional_number("lowpass_Hz", "Hz", TomlBound::kNonNegative).value_or(0.0);
    if (t.has("remove_mean")) b.remove_mean = t.boolean("remove_mean");
    b.sigma = sigma_of(t, "sigma", "the channels' unit");
    b.max_shift = t.optional_number("max_shift", unit, TomlBound::kNonNegative).value_or(0.0);
    r.block = std::move(b);
  } else if (kind == "spectrum") {
    t.only({"kind", "tests", "channel", "bands_Hz", "window_s", "resolution_Hz", "sigma_dB", "weight"});
    SpectrumBlock b;
    b.channel = t.string("channel");
    b.bands_Hz = t.number_pairs("bands_Hz", "f_low_Hz, f_high_Hz");
    for (const auto& [lo, hi] : b.bands_Hz)
      if (!(lo >= 0 && lo < hi))
        t.fail("bands_Hz", nullptr, fmt::format("expected bands [f_low, f_high] with 0 <= f_low < "
                                                "f_high, got [{}, {}]", lo, hi));
    if (t.has("window_s")) std::tie(b.from_s, b.to_s) = window(t, "window_s", "s");
    b.welch.resolution_Hz =
        t.optional_number("resolution_Hz", "Hz", TomlBound::kPositive).value_or(b.welch.resolution_Hz);
    b.sigma_dB = sigma_of(t, "sigma_dB", "dB");
    r.block = std::move(b);
  } else if (kind == "index") {
    t.only({"kind", "tests", "index", "section", "item", "statistic", "sigma", "weight"});
    IndexBlock b;
    b.index = t.string("index");
    if (t.has("section")) b.section = t.string("section");
    if (t.has("item")) b.item = t.string("item");
    if (t.has("statistic")) b.statistic = t.string("statistic");
    b.sigma = sigma_of(t, "sigma", "the index's unit");
    r.block = std::move(b);
  } else {
    t.fail("kind", nullptr,
           fmt::format("expected time_history, spectrum or index, got '{}'", kind));
  }
  if (t.has("tests")) r.tests = strings(t, "tests", "test names");
  return r;
}

void read_solver(const TomlTableReader& t, FitOptions& o) {
  t.only({"max_iterations", "difference", "loss", "loss_scale", "starts", "refine", "seed",
          "derivative_free_iterations", "identifiability_threshold", "function_tolerance",
          "gradient_tolerance", "parameter_tolerance"});
  if (t.has("max_iterations")) o.max_iterations = whole(t, "max_iterations", t.number("max_iterations", ""), 1);
  if (t.has("starts")) o.starts = whole(t, "starts", t.number("starts", ""), 1);
  if (t.has("refine")) o.refine = whole(t, "refine", t.number("refine", ""), 1);
  if (t.has("seed")) o.seed = static_cast<std::uint64_t>(whole(t, "seed", t.number("seed", ""), 0));
  if (t.has("derivative_free_iterations"))
    o.derivative_free_iterations =
        whole(t, "derivative_free_iterations", t.number("derivative_free_iterations", ""), 0);
  if (t.has("difference")) {
    const std::string d = t.string("difference");
    if (d == "forward") o.difference = FitOptions::Difference::kForward;
    else if (d == "central") o.difference = FitOptions::Difference::kCentral;
    else t.fail("difference", nullptr, fmt::format("expected forward or central, got '{}'", d));
  }
  if (t.has("loss")) {
    const std::string l = t.string("loss");
    if (l == "none") o.loss = FitOptions::Loss::kNone;
    else if (l == "huber") o.loss = FitOptions::Loss::kHuber;
    else if (l == "soft_l1") o.loss = FitOptions::Loss::kSoftLOne;
    else if (l == "cauchy") o.loss = FitOptions::Loss::kCauchy;
    else t.fail("loss", nullptr, fmt::format("expected none, huber, soft_l1 or cauchy, got '{}'", l));
  }
  for (const auto& [key, target] :
       {std::pair{"loss_scale", &o.loss_scale}, std::pair{"identifiability_threshold", &o.identifiability_threshold},
        std::pair{"function_tolerance", &o.function_tolerance},
        std::pair{"gradient_tolerance", &o.gradient_tolerance},
        std::pair{"parameter_tolerance", &o.parameter_tolerance}})
    *target = t.optional_number(key, "", TomlBound::kPositive).value_or(*target);
  if (const std::string problem = o.validate(); !problem.empty()) t.fail("", nullptr, problem);
}

}  // namespace

IdentificationSetup read_identification_setup(const fs::path& file) {
  const toml::table document = acquisition::parse_toml_file(file, "identification setup");
  const TomlTableReader top(document, file.string(), "");
  top.only({"title", "library", "parameter", "run", "residual", "scalar", "solver", "assessment"});
  const fs::path folder = file.parent_path();
  IdentificationSetup s;
  s.file = file;
  if (top.has("title")) s.title = top.string("title");
  if (top.has("library")) {
    s.library_dir = folder / top.string("library");
    if (!fs::is_directory(*s.library_dir))
      top.fail("library", nullptr, fmt::format("expected a vehicle library folder, got {}",
                                               s.library_dir->string()));
  }
  if (!top.has("parameter")) top.fail("parameter", nullptr, "expected at least one [[parameter]]");
  for (const TomlTableReader& t : top.table_array("parameter")) s.parameters.push_back(read_parameter(t));
  if (s.parameters.empty()) top.fail("parameter", nullptr, "expected at least one [[parameter]]");
  std::set<std::string> test_names;
  const auto tables = [&](const TomlTableReader& t, std::string_view key) {
    return t.has(key) ? t.table_array(key) : std::vector<TomlTableReader>{};
  };
  for (const TomlTableReader& t : tables(top, "run")) {
    t.only({"name", "case", "campaign", "campaign_run", "test"});
    IdentificationRun run;
    run.line = t.line_of("name");
    run.name = t.string("name");
    if (t.has("case") == t.has("campaign"))
      t.fail("case", nullptr, "expected either case = \"CASE.toml\" or campaign = \"CAMPAIGN.toml\" "
                              "with campaign_run = \"ID\"");
    if (t.has("case")) {
      run.case_file = folder / t.string("case");
      if (!fs::is_regular_file(run.case_file))
        t.fail("case", nullptr, fmt::format("no such case: {}", run.case_file.string()));
    } else {
      run.campaign_file = folder / t.string("campaign");
      if (!fs::is_regular_file(run.campaign_file))
        t.fail("campaign", nullptr, fmt::format("no such campaign: {}", run.campaign_file.string()));
      run.campaign_run = t.string("campaign_run");
    }
    for (const TomlTableReader& u : tables(t, "test")) {
      u.only({"name", "record", "calibration", "zero_from_s", "position"});
      IdentificationTest test;
      test.line = u.line_of("record");
      test.name = u.has("name") ? u.string("name") : fmt::format("{}/{}", run.name, run.tests.size() + 1);
      if (!test_names.insert(test.name).second)
        u.fail("name", nullptr, fmt::format("expected a test name not used before, got '{}'", test.name));
      test.record = folder / u.string("record");
      if (!fs::is_regular_file(test.record))
        u.fail("record", nullptr, fmt::format("no such test record: {}", test.record.string()));
      if (u.has("calibration")) {
        test.calibration = folder / u.string("calibration");
        if (!fs::is_regular_file(*test.calibration))
          u.fail("calibration", nullptr, fmt::format("no such calibration: {}", test.calibration->string()));
      }
      if (u.has("zero_from_s")) test.zero_from_s = window(u, "zero_from_s", "s");
      if (u.has("position"))
        test.position = whole(u, "position", u.number("position", ""), 0);
      run.tests.push_back(std::move(test));
    }
    s.runs.push_back(std::move(run));
  }
  for (const TomlTableReader& t : tables(top, "residual")) {
    ResidualSpec r = read_residual(t);
    for (const std::string& name : r.tests)
      if (!test_names.contains(name))
        t.fail("tests", nullptr, fmt::format("expected names of [[run.test]] tables, got '{}'", name));
    s.residuals.push_back(std::move(r));
  }
  for (const TomlTableReader& t : tables(top, "scalar")) {
    t.only({"quantity", "vehicle", "measured", "sigma"});
    ScalarTarget target;
    target.line = t.line_of("quantity");
    target.quantity = t.string("quantity");
    if (target.quantity != "static_axle_load_kN" && target.quantity != "linear_critical_speed_kmh")
      t.fail("quantity", nullptr,
             fmt::format("expected static_axle_load_kN or linear_critical_speed_kmh, got '{}'",
                         target.quantity));
    if (t.has("vehicle")) target.vehicle = t.string("vehicle");
    const std::string unit = target.quantity == "static_axle_load_kN" ? "kN" : "km/h";
    target.measured = t.number("measured", unit, TomlBound::kPositive);
    target.sigma = t.number("sigma", unit, TomlBound::kPositive);
    s.scalars.push_back(std::move(target));
  }
  bool any_test = false;
  for (const IdentificationRun& r : s.runs) any_test = any_test || !r.tests.empty();
  if (any_test && s.residuals.empty())
    top.fail("residual", nullptr, "expected [[residual]] blocks for the test records");
  if (!any_test && s.scalars.empty())
    top.fail("run", nullptr, "expected [[run]] tables with [[run.test]] records, or [[scalar]] targets");
  if (const auto t = top.optional_table("solver")) read_solver(*t, s.solver);
  if (const auto t = top.optional_table("assessment"))
    read_assessment_settings(*t, folder, s.assess, s.sections_file);
  return s;
}

}  // namespace railval::validation
