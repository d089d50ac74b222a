#pragma once
// Percentiles of a sample set by linear interpolation between order
// statistics (Hyndman & Fan type 7, the numpy/Excel PERCENTILE default):
// with the n valid values sorted x(0) <= ... <= x(n-1), the p-th percentile is
// x(k) + f (x(k+1) - x(k)) where h = (n - 1) p / 100, k = floor(h), f = h - k.
// NaN values are ignored.

#include <cstddef>
#include <optional>
#include <span>

namespace railval::assessment {

// p in [0, 100]; nullopt when there is no valid value.
std::optional<double> percentile(std::span<const double> values, double p);

// Where a percentile is reached: the first index (in the given order) whose
// value is at or beyond `level` (>= level when upper, <= level otherwise).
// nullopt when no value qualifies (cannot happen for a percentile of values).
std::optional<std::size_t> first_at_or_beyond(std::span<const double> values, double level,
                                              bool upper);

}  // namespace railval::assessment
