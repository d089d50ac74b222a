# End-to-end checks of the railval program: exit codes, messages, and that a
# failed command leaves no output file behind; and its range parsing.
railval_add_test(apps_tests SOURCES cli_test.cpp cli_ranges_test.cpp
  contact_creep_cli_test.cpp contact_conicity_cli_test.cpp contact_delta_r_cli_test.cpp
  simulate_cli_test.cpp interrupt_cli_test.cpp protected_inputs_cli_test.cpp output_paths_cli_test.cpp simulate_train_cli_test.cpp critical_speed_cli_test.cpp assess_train_cli_test.cpp
  DEPS railval_cli_support railval::simulation fmt::fmt
  LONG "*LimitCycleCriticalSpeed*:*DisturbanceCriticalSpeed*:*Long:*ProfilesModeEqualsItsDeltaRThroughTheCsv")
add_dependencies(apps_tests railval)
target_compile_definitions(apps_tests PRIVATE
  RAILVAL_EXE="$<TARGET_FILE:railval>"
  RAILVAL_SAMPLE_DIR="${PROJECT_SOURCE_DIR}/datasets/sample"
  RAILVAL_PROFILES_DIR="${PROJECT_SOURCE_DIR}/datasets/profiles"
  RAILVAL_EN15302_DIR="${PROJECT_SOURCE_DIR}/datasets/en15302"
  RAILVAL_CASES_DIR="${PROJECT_SOURCE_DIR}/datasets/cases")
