railval_add_module(assessment
  SOURCES
    src/assess.cpp
    src/assessment_engine.cpp
    src/filters.cpp
    src/indices_output.cpp
    src/percentile.cpp
    src/record_assessment.cpp
    src/safety_indices.cpp
    src/sections.cpp
    src/sliding_window.cpp
    src/sperling.cpp
    src/standard_profile.cpp
  DEPS railval::acquisition Eigen3::Eigen tomlplusplus::tomlplusplus fmt::fmt)
