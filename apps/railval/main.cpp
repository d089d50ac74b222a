// railval: railway on-track test processing and train-dynamics validation.
// Parses the command line and maps failures to exit codes:
//   0 success, 1 failed (numerical outcome or internal error), 2 bad input or usage.

#include <fmt/format.h>

#include <CLI/CLI.hpp>
#include <cstdio>
#include <exception>

#include "railval/acquisition/atomic_output.hpp"
#include "railval/acquisition/input_error.hpp"
#include "railval/acquisition/input_files.hpp"
#include "railval/commands.hpp"

int main(int argc, char** argv) {
  // Ctrl-C / SIGTERM: no unfinished output left behind.
  railval::acquisition::install_interrupt_cleanup();
  // Every file read is noted, so that no output replaces one.
  railval::acquisition::note_input_files();
  CLI::App app{
      "railval: strain-gauge wheelset records -> calibrated wheel-rail forces -> safety and "
      "ride indices (GB/T 5599, EN 14363)"};
  app.require_subcommand(1);
  app.footer(
      "Typical session:\n"
      "  railval calibrate steps.csv -o cal.toml\n"
      "  railval convert record.csv --calibration cal.toml -o forces.h5\n"
      "  railval assess forces.h5 --standard gb5599-1985 --static-axle-load-kN 63.2 -o "
      "indices.csv\n"
      "  railval demo            (all three on the bundled synthetic data)");
  railval::app::add_calibrate_command(app);
  railval::app::add_convert_command(app);
  railval::app::add_assess_command(app);
  railval::app::add_demo_command(app);
  railval::app::add_contact_command(app);
  railval::app::add_simulate_command(app);
  railval::app::add_critical_speed_command(app);
  railval::app::add_campaign_command(app);
  railval::app::add_compare_command(app);
  railval::app::add_identify_command(app);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? 0 : 2;
  } catch (const railval::InputError& e) {
    fmt::print(stderr, "railval: error: {}\n", e.what());
    return 2;
  } catch (const std::exception& e) {
    fmt::print(stderr, "railval: failed: {}\n", e.what());
    return 1;
  }
  return 0;
}
