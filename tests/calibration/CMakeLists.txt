railval_add_test(calibration_tests
  SOURCES
    calibration_test.cpp
    calibration_toml_test.cpp
    convert_test.cpp
    fit_test.cpp
    load_steps_test.cpp
    strain_converter_test.cpp
  DEPS railval::calibration railval::acquisition railval_test_allocation_counter)
# The in-memory conversion is checked against the file conversion of the bundled sample.
target_compile_definitions(calibration_tests PRIVATE RAILVAL_SOURCE_DIR="${CMAKE_CURRENT_SOURCE_DIR}/../..")

# The calibrate and convert subcommands, from the app's command library.
railval_add_test(calibration_cli_tests
  SOURCES cli_commands_test.cpp
  DEPS railval::calibration railval_commands)
