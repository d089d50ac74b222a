# End-to-end checks of the railval program: exit codes, messages, and that a
# failed command leaves no output file behind; and its range parsing.
railval_add_test(apps_tests SOURCES cli_test.cpp cli_ranges_test.cpp
  contact_creep_cli_test.cpp contact_conicity_cli_test.cpp contact_delta_r_cli_test.cpp
  simulate_cli_test.cpp interrupt_cli_test.cpp protected_inputs_cli_test.cpp output_paths_cli_test.cpp simulate_train_cli_test.cpp critical_speed_cli_test.cpp assess_train_cli_test.cpp
  DEPS railval_cli_support railval::simulation fmt::fmt
  LONG "*LimitCycleCriticalSpeed*:*DisturbanceCriticalSpeed*:*Long:*ProfilesModeEqualsItsDeltaRThroughTheCsv:*ShortRunIsAssessedLikeAFieldRecord:*MissingFoldersAreCreatedByEveryCommand:*CheckStepPrintsAVerdictAndExitsByIt")
add_dependencies(apps_tests railval)
find_package(nlohmann_json REQUIRED)
target_link_libraries(apps_tests PRIVATE nlohmann_json::nlohmann_json)
target_include_directories(apps_tests PRIVATE ${PROJECT_SOURCE_DIR}/tests/support)  # headless_browser.hpp
target_compile_definitions(apps_tests PRIVATE
  RAILVAL_EXE="$<TARGET_FILE:railval>"
  RAILVAL_SAMPLE_DIR="${PROJECT_SOURCE_DIR}/datasets/sample"
  RAILVAL_PROFILES_DIR="${PROJECT_SOURCE_DIR}/datasets/profiles"
  RAILVAL_EN15302_DIR="${PROJECT_SOURCE_DIR}/datasets/en15302"
  RAILVAL_CASES_DIR="${PROJECT_SOURCE_DIR}/datasets/cases")

# `railval campaign` end to end (campaign_cli_test.cpp): its own executable
# so that its tests can carry three labels: the campaign runs (seconds each
# in release, minutes under the sanitizers) `long`, the one under mpirun
# `mpi` (the sanitizer test preset leaves out both; OpenMPI's allocations
# held at exit read as leaks), the rest (bad input, plan: no runs) none.
find_package(MPI REQUIRED COMPONENTS CXX)
find_package(nlohmann_json REQUIRED)
add_executable(campaign_cli_tests campaign_cli_test.cpp)
target_link_libraries(campaign_cli_tests PRIVATE fmt::fmt nlohmann_json::nlohmann_json
  GTest::gtest GTest::gtest_main railval_build_flags)
target_include_directories(campaign_cli_tests PRIVATE ${PROJECT_SOURCE_DIR}/tests/support)
add_dependencies(campaign_cli_tests railval)
target_compile_definitions(campaign_cli_tests PRIVATE
  RAILVAL_EXE="$<TARGET_FILE:railval>" RAILVAL_MPIEXEC="${MPIEXEC_EXECUTABLE}"
  RAILVAL_CAMPAIGNS_DIR="${PROJECT_SOURCE_DIR}/datasets/campaigns")
set(campaign_long "*.Long*")
set(campaign_mpi "*.Mpi*")
# `extended` (both presets leave it out): the full seed 002 formation study.
set(campaign_extended "*.Extended*")
set(campaign_env "RAILVAL_TEST_TMP=${CMAKE_CURRENT_BINARY_DIR}/tmp")
gtest_discover_tests(campaign_cli_tests DISCOVERY_MODE PRE_TEST
  TEST_FILTER "-${campaign_long}:${campaign_mpi}:${campaign_extended}"
  PROPERTIES ENVIRONMENT "${campaign_env}")
gtest_discover_tests(campaign_cli_tests DISCOVERY_MODE PRE_TEST TEST_FILTER "${campaign_extended}"
  PROPERTIES ENVIRONMENT "${campaign_env}" LABELS extended TIMEOUT 1800)
gtest_discover_tests(campaign_cli_tests DISCOVERY_MODE PRE_TEST TEST_FILTER "${campaign_long}"
  PROPERTIES ENVIRONMENT "${campaign_env}" LABELS long TIMEOUT 900)
gtest_discover_tests(campaign_cli_tests DISCOVERY_MODE PRE_TEST TEST_FILTER "${campaign_mpi}"
  PROPERTIES ENVIRONMENT "${campaign_env}" LABELS mpi TIMEOUT 300)

# `railval identify` end to end (identify_cli_test.cpp): its own executable
# for the labels: the fits `long` (tens of seconds each in release, many
# minutes under the sanitizers), the one under mpirun `mpi`, the rest (bad
# setups, the no-simulation identifiability check) none.
add_executable(identify_cli_tests identify_cli_test.cpp)
target_link_libraries(identify_cli_tests PRIVATE railval::datasets railval::acquisition fmt::fmt
  nlohmann_json::nlohmann_json tomlplusplus::tomlplusplus GTest::gtest GTest::gtest_main
  railval_build_flags)
target_include_directories(identify_cli_tests PRIVATE ${PROJECT_SOURCE_DIR}/tests/support)
add_dependencies(identify_cli_tests railval)
target_compile_definitions(identify_cli_tests PRIVATE
  RAILVAL_EXE="$<TARGET_FILE:railval>" RAILVAL_MPIEXEC="${MPIEXEC_EXECUTABLE}"
  RAILVAL_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
gtest_discover_tests(identify_cli_tests DISCOVERY_MODE PRE_TEST
  TEST_FILTER "-${campaign_long}:${campaign_mpi}" PROPERTIES ENVIRONMENT "${campaign_env}")
gtest_discover_tests(identify_cli_tests DISCOVERY_MODE PRE_TEST TEST_FILTER "${campaign_long}"
  PROPERTIES ENVIRONMENT "${campaign_env}" LABELS long TIMEOUT 900)
gtest_discover_tests(identify_cli_tests DISCOVERY_MODE PRE_TEST TEST_FILTER "${campaign_mpi}"
  PROPERTIES ENVIRONMENT "${campaign_env}" LABELS mpi TIMEOUT 300)
