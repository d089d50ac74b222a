# Static calibration of instrumented wheelsets and strain -> force conversion.
railval_add_module(calibration
  SOURCES
    src/calibration.cpp
    src/calibration_toml.cpp
    src/convert.cpp
    src/strain_converter.cpp
    src/fit.cpp
    src/load_steps.cpp
  DEPS railval::acquisition Eigen3::Eigen tomlplusplus::tomlplusplus fmt::fmt)

# Short example: fit a synthetic calibration and print its summary. Not in the
# fuzz build, whose instrumented libraries link only into fuzzer executables.
if(NOT RAILVAL_FUZZ)
  add_executable(calibration_example examples/fit_example.cpp)
  target_link_libraries(calibration_example PRIVATE railval::calibration railval_build_flags)
endif()
