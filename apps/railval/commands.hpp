#pragma once
// Each subcommand of the railval program registers itself on the CLI11 app;
// its callback does the work and throws on failure (main() maps the
// exception to a message and a non-zero exit code).

#include <CLI/CLI.hpp>

namespace railval::app {

void add_calibrate_command(CLI::App& app);       // calibrate_command.cpp
void add_convert_command(CLI::App& app);         // convert_command.cpp
void add_assess_command(CLI::App& app);          // assess_command.cpp
void add_demo_command(CLI::App& app);            // demo_command.cpp
void add_contact_command(CLI::App& app);         // contact_command.cpp
void add_simulate_command(CLI::App& app);        // simulate_command.cpp
void add_critical_speed_command(CLI::App& app);  // critical_speed_command.cpp
void add_campaign_command(CLI::App& app);        // campaign_command.cpp
void add_compare_command(CLI::App& app);         // compare_command.cpp
void add_identify_command(CLI::App& app);        // identify_command.cpp

}  // namespace railval::app
