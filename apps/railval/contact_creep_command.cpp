// `railval contact creep`: creep forces of a table of contact cases by one
// creep law (simulation/contact/creep.hpp); columns in docs/formats.md.

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "railval/acquisition/atomic_output.hpp"
#include "railval/acquisition/csv_table.hpp"
#include "railval/acquisition/input_error.hpp"
#include "railval/acquisition/number_format.hpp"
#include "railval/contact_commands.hpp"
#include "railval/output_guard.hpp"
#include "railval/simulation/contact/creep.hpp"
#include "railval/simulation/contact/kalker_coefficients.hpp"

namespace railval::app {
namespace {

namespace sc = simulation::contact;
using acquisition::CsvTable;

struct CreepCommandOptions {
  std::string cases;
  std::string output;
  std::string model;
  sc::FastsimGrid grid;
};

// One input row in SI, with the Polach parameters.
struct CreepCase {
  sc::CreepPatch patch;
  sc::Creepages creepages;
  sc::PolachParameters polach;
};

// Reads column `name` of row r as a number and checks it; the message names
// file, line and column and says what was expected.
class RowReader {
 public:
  RowReader(const CsvTable& table, std::size_t row) : table_(table), row_(row) {}

  double required(std::string_view name, bool (*ok)(double), std::string_view expected) const {
    return check(name, table_.number(row_, table_.require_column(name)), ok, expected);
  }
  // Absent column or empty field: `fallback`.
  double optional(std::string_view name, double fallback, bool (*ok)(double),
                  std::string_view expected) const {
    const std::optional<std::size_t> column = table_.find_column(name);
    if (!column) return fallback;
    const std::optional<double> value = table_.optional_number(row_, *column);
    return value ? check(name, *value, ok, expected) : fallback;
  }
  [[noreturn]] void fail(std::string_view name, std::string_view what) const {
    throw_input_error({table_.name(), table_.line_of(row_), name}, what);
  }

 private:
  double check(std::string_view name, double value, bool (*ok)(double),
               std::string_view expected) const {
    if (!ok(value)) fail(name, fmt::format("expected {} {}, got {}", name, expected, value));
    return value;
  }
  const CsvTable& table_;
  std::size_t row_;
};

constexpr std::string_view kRequiredColumns[] = {"a_mm", "b_mm", "N_kN", "G_GPa",    "nu",
                                                 "mu",   "xi_x", "xi_y", "phi_per_m"};
constexpr std::string_view kOutputColumns[] = {"Fx_kN", "Fy_kN", "Mz_Nm"};

CreepCase read_case(const CsvTable& table, std::size_t row) {
  const RowReader r(table, row);
  const auto positive = [](double v) { return v > 0.0; };
  const auto non_negative = [](double v) { return v >= 0.0; };
  const auto any = [](double) { return true; };  // finite: CsvTable::number checks
  CreepCase c;
  sc::CreepPatch& p = c.patch;
  p.semi_axis_x = 1e-3 * r.required("a_mm", positive, "> 0");
  p.semi_axis_y = 1e-3 * r.required("b_mm", positive, "> 0");
  p.normal_force = 1e3 * r.required("N_kN", non_negative, ">= 0");
  p.shear_modulus = 1e9 * r.required("G_GPa", positive, "> 0");
  const double nu = r.required(
      "nu", [](double v) { return v >= 0.0 && v <= 0.5; }, "in [0, 0.5]");
  p.friction = r.required("mu", positive, "> 0");
  c.creepages.xi_x = r.required("xi_x", any, "");
  c.creepages.xi_y = r.required("xi_y", any, "");
  c.creepages.spin = r.required("phi_per_m", any, "");
  const double g = p.semi_axis_x / p.semi_axis_y;
  if (!(g >= 1e-12 && g <= 1e12)) {
    r.fail("a_mm", fmt::format("expected a/b in [1e-12, 1e12] (Kalker's table), got {}", g));
  }
  p.kalker = sc::kalker_coefficients(g, nu);

  sc::PolachParameters& polach = c.polach;
  polach.k_a = r.optional(
      "k_a", polach.k_a, [](double v) { return v > 0.0 && v <= 1.0; }, "in (0, 1]");
  polach.k_s = r.optional(
      "k_s", polach.k_s, [](double v) { return v > 0.0; }, "> 0");
  if (polach.k_s > polach.k_a) {
    r.fail("k_s", fmt::format("expected k_s <= k_a = {}, got {}", polach.k_a, polach.k_s));
  }
  polach.friction_ratio_a = r.optional("A", polach.friction_ratio_a, positive, "> 0");
  polach.friction_decay_b = r.optional("B_s_per_m", polach.friction_decay_b, non_negative, ">= 0");
  polach.rolling_speed = r.optional("V_m_per_s", polach.rolling_speed, non_negative, ">= 0");
  if (const std::string bad = polach.validate(); !bad.empty()) r.fail({}, bad);  // checked above
  return c;
}

void run_creep(const CreepCommandOptions& cli) {
  const sc::CreepModel model = sc::parse_creep_model(cli.model);
  check_outputs({{"-o", cli.output}}, {cli.cases});
  const CsvTable table = CsvTable::read(cli.cases);
  for (std::string_view name : kRequiredColumns) table.require_column(name);
  for (std::string_view name : kOutputColumns) {
    if (table.find_column(name)) {
      throw_input_error({table.name(), 0, name},
                        "expected no such input column (the command writes it), got one");
    }
  }
  if (table.rows() == 0) {
    throw_input_error({table.name()}, "expected at least one contact case, got none");
  }

  std::vector<sc::CreepForces> forces;
  forces.reserve(table.rows());
  double max_utilisation = 0.0;  // |F| / (mu N) over loaded cases
  std::vector<bool> refused(table.rows(), false);
  std::size_t refusals = 0;
  for (std::size_t row = 0; row < table.rows(); ++row) {
    const CreepCase c = read_case(table, row);
    forces.push_back(sc::creep_forces(model, c.patch, c.creepages, c.polach, cli.grid));
    // The saturating laws stay within mu N; the linear one overflows for
    // creepages near 1e300: never a non-finite force, the row is left empty.
    if (!std::isfinite(forces.back().fx) || !std::isfinite(forces.back().fy)) {
      refused[row] = true;
      ++refusals;
      continue;
    }
    const double limit = c.patch.friction * c.patch.normal_force;
    if (limit > 0.0) {
      max_utilisation =
          std::max(max_utilisation, std::hypot(forces.back().fx, forces.back().fy) / limit);
    }
  }
  // Mz only where the law defines it (none of the current ones does).
  const bool with_mz =
      std::any_of(forces.begin(), forces.end(), [](const sc::CreepForces& f) { return f.has_mz; });

  std::string text;
  for (std::size_t c = 0; c < table.columns().size(); ++c) {
    text += table.columns()[c];
    text += ',';
  }
  text += with_mz ? "Fx_kN,Fy_kN,Mz_Nm\n" : "Fx_kN,Fy_kN\n";
  for (std::size_t row = 0; row < table.rows(); ++row) {
    for (std::size_t c = 0; c < table.columns().size(); ++c) {
      text += table.text(row, c);  // inputs as given
      text += ',';
    }
    const sc::CreepForces& f = forces[row];
    if (refused[row]) {
      text += with_mz ? ",,\n" : ",\n";
      continue;
    }
    text += acquisition::format_double(1e-3 * f.fx + 0.0);  // + 0.0: -0 written as 0
    text += ',';
    text += acquisition::format_double(1e-3 * f.fy + 0.0);
    if (with_mz) {
      text += ',';
      if (f.has_mz) text += acquisition::format_double(f.mz);
    }
    text += '\n';
  }

  acquisition::write_file_atomically(cli.output, text);
  fmt::print("{} contact cases, creep law {}: largest |F|/(mu N) {:.4g}", table.rows(),
             sc::creep_model_name(model), max_utilisation);
  if (refusals > 0) {
    fmt::print(
        "; {} refused, their forces left empty (not finite: the linear law does not "
        "saturate, use she, polach or fastsim)",
        refusals);
  }
  fmt::print("; wrote {}\n", cli.output);
}

}  // namespace

void add_contact_creep_command(CLI::App& contact) {
  auto cli = std::make_shared<CreepCommandOptions>();
  CLI::App* sub = contact.add_subcommand(
      "creep",
      "Creep forces Fx, Fy on the wheel of elliptical contact patches by Kalker's linear "
      "theory, Shen-Hedrick-Elkins, Polach or FASTSIM");
  sub->add_option("CASES.csv", cli->cases,
                  "cases: a_mm,b_mm,N_kN,G_GPa,nu,mu,xi_x,xi_y,phi_per_m"
                  "[,k_a,k_s,A,B_s_per_m,V_m_per_s]")
      ->required();
  sub->add_option("-o,--output", cli->output, "CSV to write: the input columns, Fx_kN, Fy_kN")
      ->required();
  sub->add_option("--model", cli->model, "creep law: kalker, she, polach or fastsim")
      ->required()
      ->check(CLI::IsMember({"kalker", "she", "polach", "fastsim"}));
  sub->add_option("--fastsim-nx", cli->grid.nx, "FASTSIM elements along x per strip")
      ->check(CLI::Range(1, sc::kFastsimMaxElements))
      ->capture_default_str();
  sub->add_option("--fastsim-ny", cli->grid.ny, "FASTSIM lateral strips")
      ->check(CLI::Range(1, sc::kFastsimMaxElements))
      ->capture_default_str();
  sub->footer(
      "a is the semi-axis along the rolling direction, b the lateral one; xi_x, xi_y the\n"
      "creepages (wheel relative to rail over the rolling speed), phi the spin in 1/m.\n"
      "Forces are on the wheel and oppose the creepage. Polach's 2005 columns are optional\n"
      "(empty = 1999 model: k_a = k_s = 1, A = 1, B = 0). Kalker's C11, C22, C23 from a/b, nu.\n\n"
      "Example:\n"
      "  railval contact creep cases.csv --model polach -o forces.csv\n");
  sub->callback([cli] { run_creep(*cli); });
}

}  // namespace railval::app
