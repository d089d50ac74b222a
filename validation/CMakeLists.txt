railval_add_module(validation
  SOURCES
    src/sample_statistics.cpp
    src/signal_metrics.cpp
    src/spectrum.cpp
  DEPS railval::assessment railval::simulation railval::calibration Eigen3::Eigen fmt::fmt)
