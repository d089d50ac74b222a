railval_add_test(simulation_tests
  SOURCES
    elliptic_integrals_test.cpp
    hertz_test.cpp
    kalker_coefficients_test.cpp
    profile_test.cpp
    profile_io_test.cpp
  DEPS railval::simulation)
target_compile_definitions(simulation_tests PRIVATE
  RAILVAL_PROFILES_DIR="${PROJECT_SOURCE_DIR}/datasets/profiles")
