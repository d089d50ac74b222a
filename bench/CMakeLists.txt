# Throughput benchmarks (docs/performance.md). Not run by ctest: speed is
# measured by programs that print ratios against a baseline of the same run.
add_executable(convert_throughput convert_throughput.cpp)
target_link_libraries(convert_throughput PRIVATE railval::datasets railval::calibration
  railval::acquisition railval_build_flags)
