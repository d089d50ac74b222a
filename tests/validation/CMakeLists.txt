# validation: one *_test.cpp per source file of validation/src.
railval_add_test(validation_tests
  SOURCES
    campaign_test.cpp
    case_step_check_test.cpp
    case_step_convergence_test.cpp
    compare_manifest_test.cpp
    comparison_test.cpp
    fit_solver_test.cpp
    fitted_vehicles_test.cpp
    formation_table_test.cpp
    identification_setup_test.cpp
    latin_hypercube_test.cpp
    positions_test.cpp
    residual_blocks_test.cpp
    sample_statistics_test.cpp
    signal_metrics_test.cpp
    spectrum_test.cpp
    task_executor_test.cpp
  DEPS railval::validation
  # The step check on a real case simulates ~17 s-equivalents of a car at
  # 1e-4 s (3 s release, minutes under the sanitizers).
  # The step study of the peak indices: every step and RK4 over each
  # library vehicle's curve entry (minutes); its default-step checks long.
  EXTENDED "*CaseStepStudy.*"
  LONG "CaseStepCheck.MainRunWindowEqualsARunOfTheWindowAndAVerdictIsGiven:*CaseStepAtDefault.*")
target_compile_definitions(validation_tests PRIVATE RAILVAL_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

# The executor across processes: a probe program that the MPI suite runs
# plainly and under mpirun (MPIEXEC_EXECUTABLE, found by FindMPI), comparing
# the root's files. Its own executable so that its tests carry the label
# `mpi`, which the sanitizer test preset leaves out (OpenMPI's allocations
# still held at exit read as leaks; see validation/docs_execution.md).
find_package(MPI REQUIRED COMPONENTS CXX)
if(NOT MPIEXEC_EXECUTABLE)
  message(FATAL_ERROR "mpirun not found (MPIEXEC_EXECUTABLE): install openmpi-bin")
endif()
add_executable(mpi_executor_probe mpi_executor_probe.cpp)
target_link_libraries(mpi_executor_probe PRIVATE railval::validation fmt::fmt railval_build_flags)

add_executable(validation_mpi_tests mpi_executor_test.cpp)
target_link_libraries(validation_mpi_tests PRIVATE fmt::fmt GTest::gtest GTest::gtest_main
  railval_build_flags)
target_compile_definitions(validation_mpi_tests PRIVATE
  RAILVAL_MPI_PROBE="$<TARGET_FILE:mpi_executor_probe>" RAILVAL_MPIEXEC="${MPIEXEC_EXECUTABLE}")
add_dependencies(validation_mpi_tests mpi_executor_probe)
gtest_discover_tests(validation_mpi_tests DISCOVERY_MODE PRE_TEST
  PROPERTIES ENVIRONMENT "RAILVAL_TEST_TMP=${CMAKE_CURRENT_BINARY_DIR}/tmp" LABELS mpi TIMEOUT 300)
