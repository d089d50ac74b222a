# validation: campaigns (run on the task executor: a thread pool, OpenMPI
# across machines), theory-vs-test comparison and its signal metrics, and
# parameter identification (Ceres Solver).
find_package(MPI REQUIRED COMPONENTS CXX)
find_package(Ceres 2.1 REQUIRED)

railval_add_module(validation
  SOURCES
    src/campaign.cpp
    src/campaign_runner.cpp
    src/case_step_check.cpp
    src/compare_manifest.cpp
    src/comparison.cpp
    src/fit_solver.cpp
    src/fitted_vehicles.cpp
    src/identification.cpp
    src/identification_result.cpp
    src/identification_setup.cpp
    src/latin_hypercube.cpp
    src/mpi_broadcast.cpp
    src/mpi_executor.cpp
    src/formation_table.cpp
    src/positions.cpp
    src/record_window.cpp
    src/residual_blocks.cpp
    src/run_stamp.cpp
    src/sample_statistics.cpp
    src/signal_metrics.cpp
    src/spectrum.cpp
    src/task_executor.cpp
    src/test_record.cpp
    src/vehicle_record.cpp
  DEPS railval::assessment railval::simulation railval::calibration railval::acquisition
    tomlplusplus::tomlplusplus Eigen3::Eigen fmt::fmt Threads::Threads MPI::MPI_CXX)
# Ceres only inside fit_solver.cpp (its header does not include Ceres).
target_link_libraries(railval_validation PRIVATE Ceres::ceres)
