#pragma once
// Statistics of one figure (an index, a maximum, a metric) over repeated test
// runs of the same condition: count, mean, sample standard deviation, extremes.
// Welford's update (Welford 1962, Technometrics 4:419–420; Knuth TAOCP vol. 2,
// 4.2.2) keeps the variance accurate when the spread is small against the mean,
// where the textbook sum of squares cancels.

#include <cstddef>
#include <span>
#include <string>

namespace railval::validation {

struct SampleStatistics {
  std::size_t count = 0;        // values used
  std::size_t missing = 0;      // NaN values passed (a figure not formed in a run), not used
  double mean = 0.0;            // NaN when count is 0
  double std_dev = 0.0;         // sample standard deviation (divisor n - 1); NaN when count < 2
  double min = 0.0, max = 0.0;  // NaN when count is 0

  // One line: "n 5 mean 12.3 s 0.45 [11.8, 12.9]" (plus "2 missing").
  std::string brief() const;
};

class RunningStatistics {
 public:
  // NaN counts as missing; an infinite value throws std::invalid_argument
  // ("expected a finite value or NaN (missing), got inf").
  void add(double value);
  std::size_t count() const { return count_; }
  SampleStatistics summary() const;

 private:
  std::size_t count_ = 0, missing_ = 0;
  double mean_ = 0.0, m2_ = 0.0;  // running mean and sum of squared deviations
  double min_ = 0.0, max_ = 0.0;
};

// The statistics of `values` (as RunningStatistics::add on each).
SampleStatistics sample_statistics(std::span<const double> values);

}  // namespace railval::validation
