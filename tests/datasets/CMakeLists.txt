railval_add_test(datasets_tests
  SOURCES synthetic_test_test.cpp strain_from_forces_test.cpp
  DEPS railval::datasets railval::calibration railval::acquisition Eigen3::Eigen)
# The bundled sample is checked against a fresh run of its documented command.
target_compile_definitions(datasets_tests PRIVATE RAILVAL_SOURCE_DIR="${CMAKE_CURRENT_SOURCE_DIR}/../..")
