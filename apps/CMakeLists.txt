# The railval command-line program: argument parsing and wiring only; the
# work is done by the module libraries. The subcommands are one library
# (railval_commands) that the program and the CLI tests link, so nothing is
# compiled twice.
add_library(railval_cli_support STATIC railval/cli_ranges.cpp railval/output_guard.cpp)
target_include_directories(railval_cli_support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(railval_cli_support PUBLIC railval::acquisition PRIVATE railval_build_flags)

add_library(railval_commands STATIC
  railval/calibrate_command.cpp
  railval/convert_command.cpp
  railval/assess_command.cpp
  railval/demo_command.cpp
  railval/contact_command.cpp
  railval/contact_delta_r_command.cpp
  railval/contact_conicity_command.cpp
  railval/contact_creep_command.cpp
  railval/contact_wheelset_options.cpp
  railval/simulate_command.cpp
  railval/critical_speed_command.cpp
  railval/campaign_command.cpp
  railval/compare_command.cpp
  railval/identify_command.cpp)
target_link_libraries(railval_commands PUBLIC railval_cli_support CLI11::CLI11
  PRIVATE railval::calibration railval::assessment railval::datasets railval::simulation
  railval::validation railval::reports
  railval_build_flags)
# Where the commands find the bundled data when run from the build tree.
target_compile_definitions(railval_commands PRIVATE RAILVAL_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

add_executable(railval railval/main.cpp)
target_link_libraries(railval PRIVATE railval_commands railval_build_flags)
