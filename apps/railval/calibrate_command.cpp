// railval calibrate: fit the static calibration of instrumented wheelsets.
#include <fmt/format.h>

#include <iostream>
#include <stdexcept>
#include <string>

#include "railval/acquisition/input_error.hpp"
#include "railval/calibration/calibration_toml.hpp"
#include "railval/calibration/fit.hpp"
#include "railval/calibration/load_steps.hpp"
#include "railval/commands.hpp"
#include "railval/output_guard.hpp"

namespace railval::app {

void add_calibrate_command(CLI::App& app) {
  struct Args {
    std::string steps;
    std::string output;
    calibration::FitOptions options;
  };
  auto args = std::make_shared<Args>();
  CLI::App* cmd = app.add_subcommand(
      "calibrate",
      "Fit the strain -> force matrix of each instrumented wheel from static load steps");
  cmd->add_option("STEPS.csv", args->steps,
                  "load steps: wheelset,wheel,P_kN,Q_kN,eps_P,eps_Q[,angle_deg][,bridge_group]")
      ->required();
  cmd->add_option("-o,--output", args->output, "calibration TOML to write")->required();
  cmd->add_option("--strain-unit", args->options.strain_unit, "unit of eps_P/eps_Q in STEPS.csv")
      ->check(CLI::IsMember({"ue", "mV/V"}))
      ->capture_default_str();
  cmd->add_option("--max-condition", args->options.max_condition,
                  "largest accepted scale-free condition number of S")
      ->capture_default_str();
  cmd->add_option(
         "--max-design-condition", args->options.max_design_condition,
         "largest accepted condition number of the scaled load programme [P/P_fs Q/Q_fs 1]")
      ->capture_default_str();
  cmd->add_option("--min-steps", args->options.min_steps, "fewest load steps per matrix (>= 4)")
      ->capture_default_str();
  cmd->footer(
      "Model: eps = S F + eps0, S = [Kp Epq; Eqp Kq] per wheel (and bridge group / angle);\n"
      "see docs/formats.md. Nothing is written when a matrix is refused.\n\n"
      "Example:\n"
      "  railval calibrate steps.csv -o cal.toml --strain-unit ue --max-condition 10\n");
  cmd->callback([args] {
    if (const std::string bad = args->options.validate(); !bad.empty()) {
      throw_input_error({"command line", 0, {}}, bad);
    }
    check_outputs({{"-o", args->output}}, {args->steps});
    const auto steps = calibration::read_load_steps(args->steps);
    calibration::Calibration cal;
    const calibration::FitSummary summary =
        calibration::fit_calibration(steps, args->options, cal, args->steps);
    if (!summary.ok) throw std::runtime_error(args->steps + ": " + summary.message);
    calibration::write_calibration_toml(cal, args->output);
    std::cout << summary.brief()
              << fmt::format("wrote {} ({} matrices, strain unit {})\n", args->output,
                             cal.matrices.size(), cal.strain_unit);
  });
}

}  // namespace railval::app
