// railval convert: strain record -> wheel-rail force record with a calibration.
#include <iostream>
#include <optional>
#include <string>

#include "railval/calibration/calibration_toml.hpp"
#include "railval/calibration/convert.hpp"
#include "railval/cli_ranges.hpp"
#include "railval/commands.hpp"
#include "railval/output_guard.hpp"

namespace railval::app {

void add_convert_command(CLI::App& app) {
  struct Args {
    std::string input;
    std::string calibration;
    std::string output;
    std::string zero_from;
    std::string strain_unit;
    bool keep_strain = false;
    std::size_t block_rows = 8192;
  };
  auto args = std::make_shared<Args>();
  CLI::App* cmd = app.add_subcommand(
      "convert", "Convert the strain channels of a record into wheel-rail forces P and Q");
  cmd->add_option("RECORD", args->input, "strain record, .csv or .h5/.hdf5")->required();
  cmd->add_option("--calibration", args->calibration, "calibration TOML from `railval calibrate`")
      ->required();
  cmd->add_option("-o,--output", args->output, "force record to write, .csv or .h5/.hdf5")
      ->required();
  cmd->add_option("--zero-from", args->zero_from,
                  "T0:T1 [s]: re-zero each bridge on the mean over this unloaded stretch");
  cmd->add_option("--strain-unit", args->strain_unit,
                  "strain unit of a CSV record (default: its '# strain_unit' line, else ue)")
      ->check(CLI::IsMember({"ue", "mV/V"}));
  cmd->add_flag("--keep-strain", args->keep_strain, "also write the strain channels");
  cmd->add_option("--block-rows", args->block_rows, "rows per streamed block")
      ->check(CLI::Range(std::size_t{1}, std::size_t{1} << 24))
      ->capture_default_str();
  cmd->footer(
      "Reads W<n>.<L|R>.eps_P/eps_Q (group channels .eps_P.<g>, angle channel W<n>.angle_deg),\n"
      "writes W<n>.<L|R>.P_kN/Q_kN after the other channels; see docs/formats.md.\n\n"
      "Example:\n"
      "  railval convert run42.h5 --calibration cal.toml -o run42_forces.h5 --zero-from 0:5\n");
  cmd->callback([args] {
    calibration::ConvertOptions options;
    if (!args->zero_from.empty()) {
      const Interval interval = parse_interval(args->zero_from, "--zero-from");
      options.zero_from_s = std::pair{interval.begin, interval.end};
    }
    if (!args->strain_unit.empty()) options.strain_unit = args->strain_unit;
    options.keep_strain = args->keep_strain;
    options.block_rows = args->block_rows;
    check_outputs({{"-o", args->output}}, {args->input, args->calibration});
    const calibration::Calibration cal = calibration::read_calibration_toml(args->calibration);
    const calibration::ConvertSummary summary =
        calibration::convert_record(args->input, cal, options, args->output);
    std::cout << summary.brief() << "wrote " << args->output << "\n";
  });
}

}  // namespace railval::app
