// `railval contact delta-r`: rolling radius difference and contact points of
// a rigid wheelset on a track against its lateral shift (docs/formats.md).

#include <fmt/format.h>

#include <memory>
#include <string>

#include "railval/acquisition/atomic_output.hpp"
#include "railval/acquisition/number_format.hpp"
#include "railval/cli_ranges.hpp"
#include "railval/contact_commands.hpp"
#include "railval/contact_wheelset_options.hpp"
#include "railval/output_guard.hpp"

namespace railval::app {
namespace {

namespace sc = simulation::contact;
constexpr double kMm = 1e-3;

struct DeltaRCommandOptions {
  WheelsetOptions wheelset;
  std::string y_mm = "-8:0.1:8";
  std::string output;
};

void append_wheel(std::string& row, const sc::WheelContact& w) {
  using acquisition::format_double;
  row += fmt::format(",{},{},{},{},{},{}", format_double(w.contact.wheel_y / kMm),
                     format_double(w.contact.rail_y / kMm), format_double(w.contact.contact_angle),
                     format_double(w.contact.rolling_radius / kMm), w.on_flange ? 1 : 0,
                     w.two_point ? 1 : 0);
}

void run_delta_r(const DeltaRCommandOptions& cli) {
  const std::vector<double> y_mm = parse_range(cli.y_mm, "--y-mm");
  const WheelsetOptions& w = cli.wheelset;
  check_outputs({{"-o", cli.output}}, {w.wheel_left, w.wheel_right, w.rail_left, w.rail_right});
  const WheelsetProfiles profiles(w);
  const sc::WheelsetGeometry geometry(profiles.setup);
  std::string text =
      "y_mm,delta_r_mm,roll_mrad,"
      "left_wheel_y_mm,left_rail_y_mm,left_contact_angle_rad,left_rolling_radius_mm,"
      "left_flange,left_two_point,"
      "right_wheel_y_mm,right_rail_y_mm,right_contact_angle_rad,right_rolling_radius_mm,"
      "right_flange,right_two_point\n";
  double dr_min = 0.0, dr_max = 0.0;
  for (const double y : y_mm) {
    const sc::WheelsetContact c = geometry.solve(y * kMm);
    const double dr_mm = c.delta_r() / kMm;
    dr_min = std::min(dr_min, dr_mm);
    dr_max = std::max(dr_max, dr_mm);
    std::string row =
        fmt::format("{},{},{}", acquisition::format_double(y), acquisition::format_double(dr_mm),
                    acquisition::format_double(c.roll * 1e3));
    append_wheel(row, c.left);
    append_wheel(row, c.right);
    text += row;
    text += '\n';
  }
  acquisition::write_file_atomically(cli.output, text);
  fmt::print("{} shifts from {} to {} mm: delta_r from {:.4g} to {:.4g} mm\nwritten: {}\n",
             y_mm.size(), y_mm.front(), y_mm.back(), dr_min, dr_max, cli.output);
}

}  // namespace

void add_contact_delta_r_command(CLI::App& contact) {
  auto cli = std::make_shared<DeltaRCommandOptions>();
  CLI::App* sub = contact.add_subcommand(
      "delta-r",
      "Rolling radius difference dr = r_left - r_right of a rigid wheelset against its lateral "
      "shift y (to the left), with both wheels' contact points and angles; writes DR.csv");
  add_wheelset_options(*sub, cli->wheelset);
  sub->add_option("--y-mm", cli->y_mm, "lateral shifts START:STEP:STOP in mm")
      ->capture_default_str();
  sub->add_option("-o,--output", cli->output, "output DR.csv")->required();
  sub->footer(
      "Example (EN 15302 case E1: wheel A on rail A, the rail file drawn inclined):\n"
      "  railval contact delta-r --wheel-left datasets/profiles/RUIC519A.dat \\\n"
      "      --wheel-right datasets/profiles/RUIC519A.dat --rail-left "
      "datasets/profiles/SUIC519A.dat \\\n"
      "      --rail-right datasets/profiles/SUIC519A.dat --rail-inclination 0 -o dr.csv\n"
      "Columns: y_mm,delta_r_mm,roll_mrad, then per wheel (left_, right_): wheel_y_mm and\n"
      "rail_y_mm (contact in each profile's own frame), contact_angle_rad (> 0 toward the "
      "flange),\n"
      "rolling_radius_mm, flange (1: flange-zone contact), two_point (1: both zones touch).");
  sub->callback([cli] { run_delta_r(*cli); });
}

}  // namespace railval::app
