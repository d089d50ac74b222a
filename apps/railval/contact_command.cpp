// `railval contact`: wheel-rail contact geometry, equivalent conicity and
// creep forces on their own, for checking profiles and models apart from a
// vehicle.

#include "railval/commands.hpp"
#include "railval/contact_commands.hpp"

namespace railval::app {

void add_contact_command(CLI::App& app) {
  CLI::App* contact = app.add_subcommand(
      "contact",
      "Wheel-rail contact on its own: rolling radius difference, equivalent conicity (EN 15302), "
      "creep forces");
  contact->require_subcommand(1);
  contact->footer(
      "Each has --help with its columns and an example:\n"
      "  railval contact delta-r --wheel-left W.dat --wheel-right W.dat --rail-left S.dat \\\n"
      "      --rail-right S.dat --rail-inclination 0 -o dr.csv\n"
      "  railval contact conicity --delta-r dr.csv --amplitudes 1:0.1:6 -o conicity.csv\n"
      "  railval contact creep cases.csv --model fastsim -o forces.csv\n");
  add_contact_delta_r_command(*contact);
  add_contact_conicity_command(*contact);
  add_contact_creep_command(*contact);
}

}  // namespace railval::app
