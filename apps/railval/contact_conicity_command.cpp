// `railval contact conicity`: equivalent conicity tan(gamma_e) against
// amplitude by EN 15302 Annex B (simulation/contact/equivalent_conicity.hpp),
// of a rolling radius difference function read from a CSV y_mm,delta_r_mm or
// computed from wheel and rail profiles (contact_wheelset_options.hpp).
// Writes amplitude_mm,tan_gamma_e (docs/formats.md).

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "railval/acquisition/atomic_output.hpp"
#include "railval/acquisition/csv_table.hpp"
#include "railval/acquisition/input_error.hpp"
#include "railval/acquisition/number_format.hpp"
#include "railval/cli_ranges.hpp"
#include "railval/contact_commands.hpp"
#include "railval/contact_wheelset_options.hpp"
#include "railval/output_guard.hpp"
#include "railval/simulation/contact/equivalent_conicity.hpp"

namespace railval::app {
namespace {

namespace contact = simulation::contact;

constexpr double kMm = 1e-3;  // m per mm
// Profiles mode: dr is sampled on this grid (mm), fine enough that its linear
// interpolant follows the contact jumps of real profiles to 0.01 mm.
constexpr double kProfileGridMm = 0.01;

struct ConicityCommandOptions {
  std::string delta_r;
  std::string output;
  std::string amplitudes = "1:0.1:7.5";
  // Profiles mode: dr is computed over +-(largest amplitude + margin). The
  // motion spans y_left..y_right with (y_right - y_left) / 2 = amplitude about
  // the centre where dr = 0, which is 0 for a symmetric wheelset; an offset
  // centre or an asymmetric dr moves one turning point further out by the
  // offset plus the asymmetry, and the margin must cover that. 2 mm covers
  // small asymmetries; wheels of different diameter can move the centre much
  // further (1 mm of radius difference on the E1 function moves it by ~3 mm),
  // so raise it when the command reports an amplitude beyond the range.
  double margin_mm = 2.0;
  WheelsetOptions wheelset;
  std::vector<CLI::Option*> wheelset_options;  // those add_wheelset_options registered
};

// y_mm,delta_r_mm with y strictly increasing; errors name file, line, column.
contact::DeltaRFunction read_delta_r_csv(const std::string& path) {
  const acquisition::CsvTable table = acquisition::CsvTable::read(path);
  const std::size_t y_column = table.require_column("y_mm");
  const std::size_t dr_column = table.require_column("delta_r_mm");
  if (table.rows() < 2) {
    throw_input_error(
        {path}, fmt::format("expected at least 2 rows of y_mm,delta_r_mm, got {}", table.rows()));
  }
  std::vector<double> y, dr;
  y.reserve(table.rows());
  dr.reserve(table.rows());
  for (std::size_t row = 0; row < table.rows(); ++row) {
    const double y_mm = table.number(row, y_column);
    const double dr_mm = table.number(row, dr_column);
    if (row > 0 && !(y_mm * kMm > y.back())) {
      throw_input_error({path, table.line_of(row), "y_mm"},
                        fmt::format("expected y_mm strictly increasing, got {} after {}",
                                    table.text(row, y_column), table.text(row - 1, y_column)));
    }
    y.push_back(y_mm * kMm);
    dr.push_back(dr_mm * kMm);
  }
  return contact::DeltaRFunction(std::move(y), std::move(dr));
}

contact::DeltaRFunction delta_r_from_profiles(const ConicityCommandOptions& cli,
                                              double largest_amplitude_mm) {
  const double half_width_mm = largest_amplitude_mm + cli.margin_mm;
  const int n = static_cast<int>(std::ceil(half_width_mm / kProfileGridMm - 1e-9));
  std::vector<double> y_mm;
  y_mm.reserve(2 * static_cast<std::size_t>(n) + 1);
  for (int i = -n; i <= n; ++i) y_mm.push_back(i * kProfileGridMm);
  const std::vector<double> dr_mm = wheelset_delta_r_mm(cli.wheelset, y_mm);
  std::vector<double> y(y_mm.size()), dr(dr_mm.size());
  std::transform(y_mm.begin(), y_mm.end(), y.begin(), [](double v) { return v * kMm; });
  std::transform(dr_mm.begin(), dr_mm.end(), dr.begin(), [](double v) { return v * kMm; });
  return contact::DeltaRFunction(std::move(y), std::move(dr));
}

// The two sources are exclusive; the profiles mode needs all four profiles.
void check_modes(const ConicityCommandOptions& cli) {
  std::string given;
  for (const CLI::Option* option : cli.wheelset_options) {
    if (option->count() > 0) given += (given.empty() ? "" : ", ") + option->get_name();
  }
  if (!cli.delta_r.empty() && !given.empty()) {
    throw_input_error({"command line", 0, "--delta-r"},
                      "expected either --delta-r DR.csv or the wheelset profiles (--wheel-left, "
                      "--wheel-right, --rail-left, --rail-right), not both; got --delta-r and " +
                          given);
  }
  if (!cli.delta_r.empty()) return;
  const WheelsetOptions& w = cli.wheelset;
  std::string missing;
  for (const auto& [name, value] :
       {std::pair<const char*, const std::string&>{"--wheel-left", w.wheel_left},
        {"--wheel-right", w.wheel_right},
        {"--rail-left", w.rail_left},
        {"--rail-right", w.rail_right}}) {
    if (value.empty()) missing += (missing.empty() ? "" : ", ") + std::string(name);
  }
  if (!missing.empty()) {
    throw_input_error(
        {"command line"},
        "expected --delta-r DR.csv or all four wheelset profiles; missing " + missing);
  }
}

void run_conicity(const ConicityCommandOptions& cli) {
  check_modes(cli);
  if (!(cli.margin_mm >= 0.0) || !std::isfinite(cli.margin_mm)) {
    throw_input_error({"command line", 0, "--margin-mm"},
                      fmt::format("expected a finite margin >= 0 mm, got {}", cli.margin_mm));
  }
  std::vector<double> amplitudes_mm = parse_range(cli.amplitudes, "--amplitudes");
  if (!(amplitudes_mm.front() > 0.0)) {
    throw_input_error({"command line", 0, "--amplitudes"},
                      fmt::format("expected amplitudes > 0 mm, got '{}'", cli.amplitudes));
  }
  const std::filesystem::path output(cli.output);
  check_outputs({{"-o", output}}, {cli.delta_r, cli.wheelset.wheel_left, cli.wheelset.wheel_right,
                                   cli.wheelset.rail_left, cli.wheelset.rail_right});

  const std::string source = cli.delta_r.empty() ? "wheelset profiles" : cli.delta_r;
  std::vector<double> tan_gamma_e;
  double centre_mm = 0.0;
  try {
    const contact::DeltaRFunction dr = cli.delta_r.empty()
                                           ? delta_r_from_profiles(cli, amplitudes_mm.back())
                                           : read_delta_r_csv(cli.delta_r);
    std::vector<double> amplitudes(amplitudes_mm.size());
    std::transform(amplitudes_mm.begin(), amplitudes_mm.end(), amplitudes.begin(),
                   [](double a) { return a * kMm; });
    centre_mm = contact::oscillation_centre(dr) / kMm;
    tan_gamma_e = contact::tan_gamma_e(dr, amplitudes);
  } catch (const std::invalid_argument& e) {
    // The library's refusals (range, no centre, unsorted y) are bad input here.
    throw_input_error({source}, e.what());
  }

  std::string text = "amplitude_mm,tan_gamma_e\n";
  for (std::size_t i = 0; i < amplitudes_mm.size(); ++i) {
    text += acquisition::format_double(amplitudes_mm[i]);
    text += ',';
    text += acquisition::format_double(tan_gamma_e[i]);
    text += '\n';
  }
  acquisition::write_file_atomically(output, text);
  const auto [lowest, highest] = std::minmax_element(tan_gamma_e.begin(), tan_gamma_e.end());
  fmt::print(
      "equivalent conicity (EN 15302 Annex B) of {}: centre {:.4g} mm, {} amplitudes {:g} to {:g} "
      "mm, tan(gamma_e) {:.4g} to {:.4g}\nwritten: {}\n",
      source, centre_mm, amplitudes_mm.size(), amplitudes_mm.front(), amplitudes_mm.back(), *lowest,
      *highest, cli.output);
}

}  // namespace

void add_contact_conicity_command(CLI::App& contact) {
  auto cli = std::make_shared<ConicityCommandOptions>();
  CLI::App* sub = contact.add_subcommand(
      "conicity",
      "Equivalent conicity tan(gamma_e) against amplitude (EN 15302 Annex B: wavelength of the "
      "kinematic wheelset oscillation) of a rolling radius difference function, from a CSV or "
      "from wheel and rail profiles; writes CONICITY.csv");
  sub->add_option("--delta-r", cli->delta_r,
                  "rolling radius difference CSV y_mm,delta_r_mm (dr = r_left - r_right at "
                  "wheelset shift y to the left), instead of the profiles")
      ->check(CLI::ExistingFile);
  // Required only without --delta-r, checked in run_conicity.
  cli->wheelset_options = add_wheelset_options(*sub, cli->wheelset, /*profiles_required=*/false);
  sub->add_option("--amplitudes", cli->amplitudes,
                  "amplitudes START:STEP:STOP in mm, half the peak-to-peak lateral motion")
      ->capture_default_str();
  sub->add_option("--margin-mm", cli->margin_mm,
                  "profiles mode: dr is computed over +-(largest amplitude + margin) mm, to cover "
                  "an offset centre or asymmetric motion")
      ->capture_default_str();
  sub->add_option("-o,--output", cli->output, "conicity table CONICITY.csv")->required();
  sub->footer(
      "Examples:\n"
      "  railval contact conicity --delta-r dr.csv --amplitudes 1:0.1:6.8 -o conicity.csv\n"
      "  railval contact conicity --wheel-left RUIC519A.dat --wheel-right RUIC519A.dat \\\n"
      "      --rail-left SUIC519A.dat --rail-right SUIC519A.dat -o conicity.csv\n"
      "Columns: amplitude_mm,tan_gamma_e. Amplitudes the dr range does not cover are refused.");
  sub->callback([cli] { run_conicity(*cli); });
}

}  // namespace railval::app
