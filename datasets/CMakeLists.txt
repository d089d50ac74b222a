# railval::datasets: the seeded synthetic test generator (library, used by the
# railval demo, tests and benchmarks), with the strain field test of a force
# record (strain_from_forces), measurement noise for synthetic identification
# tests, and the railval_make_synthetic and railval_add_noise programs.
# Headers live under generator/include, so the target is defined here rather
# than with railval_add_module (which expects datasets/include).
add_library(railval_datasets generator/src/synthetic_test.cpp generator/src/strain_from_forces.cpp
  generator/src/measurement_noise.cpp)
add_library(railval::datasets ALIAS railval_datasets)
target_include_directories(railval_datasets PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/generator/include)
# calibration: the in-memory load steps are calibration::LoadStep rows.
target_link_libraries(railval_datasets PUBLIC railval::acquisition railval::calibration PRIVATE railval_build_flags)

add_executable(railval_make_synthetic generator/apps/make_synthetic_main.cpp)
target_link_libraries(railval_make_synthetic PRIVATE railval::datasets CLI11::CLI11 railval_build_flags)

add_executable(railval_add_noise generator/apps/add_noise_main.cpp)
target_link_libraries(railval_add_noise PRIVATE railval::datasets CLI11::CLI11 fmt::fmt railval_build_flags)
