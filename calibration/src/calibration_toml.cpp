#include "railval/calibration/calibration_toml.hpp"

#include <fmt/format.h>
#include <toml++/toml.h>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <fstream>
#include <initializer_list>
#include <limits>
#include <set>
#include <sstream>
#include <tuple>

#include "railval/acquisition/atomic_output.hpp"
#include "railval/acquisition/channel_names.hpp"
#include "railval/acquisition/input_error.hpp"
#include "railval/acquisition/input_files.hpp"
#include "railval/acquisition/toml_text.hpp"
#include "railval/calibration/load_steps.hpp"

namespace railval::calibration {
namespace {

// ---------------------------------------------------------------- writing

// ---------------------------------------------------------------- reading

using acquisition::toml_float;
using acquisition::toml_string;
using acquisition::toml_type_name;

// Reads values of one TOML table, naming keys as "<prefix><key>" in errors.
class TableReader {
 public:
  TableReader(const toml::table& table, const std::string& file, std::string prefix)
      : table_(table), file_(file), prefix_(std::move(prefix)) {}

  std::int64_t line() const { return static_cast<std::int64_t>(table_.source().begin.line); }
  std::string key(std::string_view k) const { return prefix_ + std::string(k); }

  [[noreturn]] void fail(std::string_view k, const toml::node* node, std::string_view what) const {
    const std::int64_t row =
        node != nullptr ? static_cast<std::int64_t>(node->source().begin.line) : line();
    const std::string name = key(k);
    throw_input_error({file_, row, name}, what);
  }

  const toml::node& require(std::string_view k, std::string_view expected) const {
    const toml::node* node = table_.get(k);
    if (node == nullptr) fail(k, nullptr, fmt::format("missing key: expected {}", expected));
    return *node;
  }

  std::string string(std::string_view k) const {
    const toml::node& node = require(k, "a string");
    const auto* s = node.as_string();
    if (s == nullptr)
      fail(k, &node, fmt::format("expected a string, got {}", toml_type_name(node)));
    return s->get();
  }

  double number(std::string_view k) const { return number_of(k, require(k, "a finite number")); }

  std::optional<double> optional_number(std::string_view k) const {
    const toml::node* node = table_.get(k);
    if (node == nullptr) return std::nullopt;
    return number_of(k, *node);
  }

  std::int64_t integer(std::string_view k, std::int64_t lo, std::int64_t hi) const {
    const std::string expected = fmt::format("an integer in [{}, {}]", lo, hi);
    const toml::node& node = require(k, expected);
    const auto* i = node.as_integer();
    if (i == nullptr)
      fail(k, &node, fmt::format("expected {}, got {}", expected, toml_type_name(node)));
    const std::int64_t v = i->get();
    if (v < lo || v > hi) fail(k, &node, fmt::format("expected {}, got {}", expected, v));
    return v;
  }

  const toml::table& table(std::string_view k) const {
    const toml::node& node = require(k, "a table");
    const auto* t = node.as_table();
    if (t == nullptr) fail(k, &node, fmt::format("expected a table, got {}", toml_type_name(node)));
    return *t;
  }

  // Refuses keys outside `known` (typos would otherwise be silently ignored).
  void only(std::initializer_list<std::string_view> known) const {
    for (const auto& [k, node] : table_) {
      if (std::find(known.begin(), known.end(), k.str()) == known.end()) {
        std::string list;
        for (const auto name : known) list += (list.empty() ? "" : ", ") + std::string(name);
        fail(k.str(), &node, fmt::format("unknown key: expected one of {}", list));
      }
    }
  }

 private:
  double number_of(std::string_view k, const toml::node& node) const {
    double v = 0.0;
    if (const auto* f = node.as_floating_point()) {
      v = f->get();
    } else if (const auto* i = node.as_integer()) {
      v = static_cast<double>(i->get());
    } else {
      fail(k, &node, fmt::format("expected a finite number, got {}", toml_type_name(node)));
    }
    if (!std::isfinite(v)) fail(k, &node, fmt::format("expected a finite number, got {}", v));
    return v;
  }

  const toml::table& table_;
  const std::string& file_;
  std::string prefix_;
};

// "W12.L" -> (12, 'L').
bool parse_wheel_id(std::string_view id, int& wheelset, char& side) {
  if (id.size() < 4 || id[0] != 'W') return false;
  const auto dot = id.find('.');
  if (dot == std::string_view::npos || dot + 2 != id.size()) return false;
  if (id[1] < '0' || id[1] > '9') return false;
  const auto [ptr, ec] = std::from_chars(id.data() + 1, id.data() + dot, wheelset);
  if (ec != std::errc() || ptr != id.data() + dot || wheelset < 1) return false;
  side = id[dot + 1];
  return side == 'L' || side == 'R';
}

bool is_iso8601_utc(std::string_view s) {
  // YYYY-MM-DDTHH:MM:SSZ
  constexpr std::string_view form = "dddd-dd-ddTdd:dd:ddZ";
  if (s.size() != form.size()) return false;
  for (std::size_t i = 0; i < s.size(); ++i) {
    if (form[i] == 'd' ? (s[i] < '0' || s[i] > '9') : s[i] != form[i]) return false;
  }
  return true;
}

WheelCalibration read_matrix(const toml::table& t, const std::string& file, std::size_t index,
                             const Calibration& cal) {
  const std::string prefix = fmt::format("matrix[{}].", index + 1);
  const TableReader r(t, file, prefix);
  r.only({"wheel", "group", "angle_deg", "Kp", "Epq", "Eqp", "Kq", "eps_P0", "eps_Q0", "fit"});
  WheelCalibration m;
  const std::string wheel = r.string("wheel");
  if (!parse_wheel_id(wheel, m.wheelset, m.side)) {
    r.fail("wheel", t.get("wheel"), "expected a wheel id like W1.L or W2.R, got '" + wheel + "'");
  }
  m.group = r.string("group");
  if (!m.group.empty() && !is_valid_group_name(m.group)) {
    r.fail("group", t.get("group"),
           "expected \"\" or a group name of letters, digits, '_' or '-', got '" + m.group + "'");
  }
  m.angle_deg = r.optional_number("angle_deg");
  if (m.angle_deg && !(*m.angle_deg >= 0.0 && *m.angle_deg < 360.0)) {
    r.fail("angle_deg", t.get("angle_deg"),
           fmt::format("expected an angle in [0, 360) deg, got {}", *m.angle_deg));
  }
  m.Kp = r.number("Kp");
  m.Epq = r.number("Epq");
  m.Eqp = r.number("Eqp");
  m.Kq = r.number("Kq");
  m.eps_P0 = r.number("eps_P0");
  m.eps_Q0 = r.number("eps_Q0");

  const toml::table& ft = r.table("fit");
  const TableReader f(ft, file, prefix + "fit.");
  f.only({"steps", "P_full_scale_kN", "Q_full_scale_kN", "rms_eps_P", "rms_eps_Q",
          "max_error_P_pct_fs", "max_error_Q_pct_fs", "condition", "crosstalk_PQ", "crosstalk_QP"});
  m.fit.steps = static_cast<int>(f.integer("steps", 1, std::numeric_limits<int>::max()));
  const auto positive = [&](std::string_view k) {
    const double v = f.number(k);
    if (!(v > 0.0)) f.fail(k, ft.get(k), fmt::format("expected a number > 0, got {}", v));
    return v;
  };
  const auto non_negative = [&](std::string_view k) {
    const double v = f.number(k);
    if (!(v >= 0.0)) f.fail(k, ft.get(k), fmt::format("expected a number >= 0, got {}", v));
    return v;
  };
  m.fit.P_full_scale_kN = positive("P_full_scale_kN");
  m.fit.Q_full_scale_kN = positive("Q_full_scale_kN");
  m.fit.rms_eps_P = non_negative("rms_eps_P");
  m.fit.rms_eps_Q = non_negative("rms_eps_Q");
  m.fit.max_error_P_pct_fs = non_negative("max_error_P_pct_fs");
  m.fit.max_error_Q_pct_fs = non_negative("max_error_Q_pct_fs");
  m.fit.condition = non_negative("condition");
  m.fit.crosstalk_PQ = f.number("crosstalk_PQ");
  m.fit.crosstalk_QP = f.number("crosstalk_QP");

  // The matrix must be usable as the file itself says it was accepted.
  Eigen::Matrix2d inverse;
  double condition = 0.0;
  const std::string why = checked_inverse(m, cal.options.max_condition, inverse, condition);
  if (!why.empty()) {
    throw_input_error({file, r.line(), fmt::format("matrix[{}]", index + 1)},
                      fmt::format("{}: expected an invertible S [Kp Epq; Eqp Kq] within "
                                  "fit_options.max_condition, got {}",
                                  m.label(), why));
  }
  return m;
}

Calibration calibration_from_table(const toml::table& root, const std::string& file) {
  const TableReader r(root, file, "");
  r.only({"schema", "schema_version", "strain_unit", "source_file", "created_utc", "units",
          "fit_options", "matrix"});
  const std::string schema = r.string("schema");
  if (schema != kCalibrationSchema) {
    r.fail("schema", root.get("schema"),
           fmt::format("expected \"{}\", got \"{}\"", kCalibrationSchema, schema));
  }
  const toml::node& version = r.require("schema_version", "an integer");
  if (!version.is_integer() || version.as_integer()->get() != kCalibrationSchemaVersion) {
    r.fail("schema_version", &version,
           fmt::format("expected {} (the only version this program reads), got {}",
                       kCalibrationSchemaVersion,
                       version.is_integer() ? std::to_string(version.as_integer()->get())
                                            : std::string(toml_type_name(version))));
  }
  Calibration cal;
  cal.strain_unit = r.string("strain_unit");
  if (!acquisition::is_strain_unit(cal.strain_unit)) {
    r.fail("strain_unit", root.get("strain_unit"),
           "expected \"ue\" or \"mV/V\", got \"" + cal.strain_unit + "\"");
  }
  cal.source_file = r.string("source_file");
  cal.created_utc = r.string("created_utc");
  if (!is_iso8601_utc(cal.created_utc)) {
    r.fail("created_utc", root.get("created_utc"),
           "expected a UTC time like \"2026-12-14T03:30:00Z\", got \"" + cal.created_utc + "\"");
  }

  const toml::table& units = r.table("units");
  const TableReader u(units, file, "units.");
  u.only({"sensitivity", "offset", "force"});
  const auto expect_unit = [&](std::string_view k, const std::string& expected) {
    const std::string got = u.string(k);
    if (got != expected) {
      u.fail(k, units.get(k),
             "expected \"" + expected + "\" (from strain_unit), got \"" + got + "\"");
    }
  };
  expect_unit("sensitivity", cal.strain_unit + "/kN");
  expect_unit("offset", cal.strain_unit);
  expect_unit("force", "kN");

  const toml::table& ot = r.table("fit_options");
  const TableReader o(ot, file, "fit_options.");
  o.only({"min_steps", "max_condition", "max_design_condition"});
  cal.options.strain_unit = cal.strain_unit;
  cal.options.min_steps =
      static_cast<int>(o.integer("min_steps", 4, std::numeric_limits<int>::max()));
  cal.options.max_condition = o.number("max_condition");
  cal.options.max_design_condition = o.number("max_design_condition");
  if (const std::string bad = cal.options.validate(); !bad.empty()) {
    throw_input_error({file, o.line(), "fit_options"}, bad);
  }

  const toml::node& mnode = r.require("matrix", "one [[matrix]] table per wheel matrix");
  const toml::array* arr = mnode.as_array();
  if (arr == nullptr || arr->empty()) {
    r.fail("matrix", &mnode,
           fmt::format("expected one or more [[matrix]] tables, got {}",
                       arr == nullptr ? toml_type_name(mnode) : "an empty array"));
  }
  std::set<std::tuple<int, char, std::string, bool, double>> seen;
  std::set<std::tuple<int, char, std::string, bool>> angle_kind;
  for (std::size_t i = 0; i < arr->size(); ++i) {
    const toml::node& element = *arr->get(i);
    const auto* t = element.as_table();
    const std::string key = fmt::format("matrix[{}]", i + 1);
    if (t == nullptr) {
      throw_input_error(
          {file, static_cast<std::int64_t>(element.source().begin.line), key},
          fmt::format("expected a [[matrix]] table, got {}", toml_type_name(element)));
    }
    WheelCalibration m = read_matrix(*t, file, i, cal);
    const bool has_angle = m.angle_deg.has_value();
    if (!seen.emplace(m.wheelset, m.side, m.group, has_angle, m.angle_deg.value_or(0.0)).second) {
      throw_input_error(
          {file, static_cast<std::int64_t>(t->source().begin.line), key},
          "expected one matrix per wheel, group and angle, got a second " + m.label());
    }
    angle_kind.emplace(m.wheelset, m.side, m.group, has_angle);
    if (angle_kind.count({m.wheelset, m.side, m.group, !has_angle}) != 0) {
      throw_input_error({file, static_cast<std::int64_t>(t->source().begin.line), key},
                        "expected all matrices of " + m.id() +
                            (m.group.empty() ? "" : " group " + m.group) +
                            " with angle_deg or all without, got both");
    }
    cal.matrices.push_back(std::move(m));
  }
  std::sort(cal.matrices.begin(), cal.matrices.end(),
            [](const WheelCalibration& a, const WheelCalibration& b) {
              return std::make_tuple(a.wheelset, a.side, a.group, a.angle_deg.has_value(),
                                     a.angle_deg.value_or(0.0)) <
                     std::make_tuple(b.wheelset, b.side, b.group, b.angle_deg.has_value(),
                                     b.angle_deg.value_or(0.0));
            });
  return cal;
}

}  // namespace

std::string format_calibration_toml(const Calibration& cal) {
  const std::string& u = cal.strain_unit;
  std::string s;
  s += "# railval static calibration of instrumented wheelsets (docs/formats.md)\n";
  s += "# eps = S F + eps0, S = [Kp Epq; Eqp Kq], F = [P Q] in kN; F = S^-1 (eps - eps0)\n";
  s += fmt::format("schema = {}\n", toml_string(kCalibrationSchema));
  s += fmt::format("schema_version = {}\n", kCalibrationSchemaVersion);
  s += fmt::format("strain_unit = {}\n", toml_string(u));
  s += fmt::format("source_file = {}\n", toml_string(cal.source_file));
  s += fmt::format("created_utc = {}\n\n", toml_string(cal.created_utc));
  s += "[units]\n";
  s += fmt::format("sensitivity = {}  # Kp, Epq, Eqp, Kq\n", toml_string(u + "/kN"));
  s += fmt::format("offset = {}  # eps_P0, eps_Q0, fit.rms_eps_P, fit.rms_eps_Q\n", toml_string(u));
  s += "force = \"kN\"  # fit.P_full_scale_kN, fit.Q_full_scale_kN\n\n";
  s += "[fit_options]\n";
  s += fmt::format("min_steps = {}\n", cal.options.min_steps);
  s += fmt::format("max_condition = {}\n", toml_float(cal.options.max_condition));
  s += fmt::format("max_design_condition = {}\n", toml_float(cal.options.max_design_condition));
  for (const WheelCalibration& m : cal.matrices) {
    s += "\n[[matrix]]\n";
    s += fmt::format("wheel = {}\n", toml_string(m.id()));
    s += fmt::format("group = {}\n", toml_string(m.group));
    if (m.angle_deg) s += fmt::format("angle_deg = {}\n", toml_float(*m.angle_deg));
    s += fmt::format("Kp = {}\n", toml_float(m.Kp));
    s += fmt::format("Epq = {}\n", toml_float(m.Epq));
    s += fmt::format("Eqp = {}\n", toml_float(m.Eqp));
    s += fmt::format("Kq = {}\n", toml_float(m.Kq));
    s += fmt::format("eps_P0 = {}\n", toml_float(m.eps_P0));
    s += fmt::format("eps_Q0 = {}\n", toml_float(m.eps_Q0));
    s += "[matrix.fit]\n";
    s += fmt::format("steps = {}\n", m.fit.steps);
    s += fmt::format("P_full_scale_kN = {}\n", toml_float(m.fit.P_full_scale_kN));
    s += fmt::format("Q_full_scale_kN = {}\n", toml_float(m.fit.Q_full_scale_kN));
    s += fmt::format("rms_eps_P = {}\n", toml_float(m.fit.rms_eps_P));
    s += fmt::format("rms_eps_Q = {}\n", toml_float(m.fit.rms_eps_Q));
    s += fmt::format("max_error_P_pct_fs = {}\n", toml_float(m.fit.max_error_P_pct_fs));
    s += fmt::format("max_error_Q_pct_fs = {}\n", toml_float(m.fit.max_error_Q_pct_fs));
    s += fmt::format("condition = {}\n", toml_float(m.fit.condition));
    s += fmt::format("crosstalk_PQ = {}\n", toml_float(m.fit.crosstalk_PQ));
    s += fmt::format("crosstalk_QP = {}\n", toml_float(m.fit.crosstalk_QP));
  }
  return s;
}

void write_calibration_toml(const Calibration& calibration, const std::filesystem::path& path) {
  const std::string text = format_calibration_toml(calibration);
  acquisition::AtomicOutput output(path);
  {
    std::ofstream file(output.temporary(), std::ios::binary);
    file.write(text.data(), static_cast<std::streamsize>(text.size()));
    file.close();
    if (!file) throw std::runtime_error("cannot write " + output.temporary().string());
  }
  output.commit();
}

Calibration read_calibration_toml(const std::filesystem::path& path) {
  return parse_calibration_toml(acquisition::read_input_text(path, "calibration file"),
                                path.string());
}

Calibration parse_calibration_toml(std::string_view text, const std::string& name) {
  toml::table root;
  try {
    root = toml::parse(text, std::string_view(name));
  } catch (const toml::parse_error& e) {
    throw_input_error({name, static_cast<std::int64_t>(e.source().begin.line), {}},
                      fmt::format("expected TOML, got a syntax error: {}", e.description()));
  }
  return calibration_from_table(root, name);
}

}  // namespace railval::calibration
