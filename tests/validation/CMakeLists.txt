railval_add_test(validation_tests
  SOURCES
    sample_statistics_test.cpp
    signal_metrics_test.cpp
    spectrum_test.cpp
  DEPS railval::validation)
