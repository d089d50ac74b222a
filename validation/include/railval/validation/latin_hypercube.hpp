#pragma once
// Latin-hypercube sample of a box (McKay, Beckman & Conover 1979,
// Technometrics 21:239–245): n points in d dimensions; each dimension's range
// is split into n equal strata and every stratum of every dimension holds
// exactly one point, placed uniformly at random inside its stratum. The
// multi-start of the parameter fit draws its start points this way, so n
// starts cover every parameter's range evenly even when n is small.
//
// Generator: std::mt19937_64 seeded with `seed` (its output sequence is fixed
// by the C++ standard). The standard's distributions are not (their algorithm
// is the library's choice), so the draws are made here: a uniform double in
// [0, 1) is the top 53 bits of one output times 2^-53, and the stratum
// permutation of each dimension is a Fisher–Yates shuffle (Knuth TAOCP vol. 2,
// 3.4.2, algorithm P) whose index in [0, i] is one output modulo i + 1 (a
// bias below (i + 1) / 2^64, irrelevant here). Per dimension in order: the
// shuffle, then the n offsets within the strata. Same n, box and seed: the
// same points on every platform.

#include <cstddef>
#include <cstdint>
#include <vector>

namespace railval::validation {

// n points, each with lower.size() coordinates, point k's coordinate j in
// [lower[j], upper[j]). Throws std::invalid_argument when n is 0, the two
// bounds differ in size or are empty, or a bound is not finite or
// lower[j] >= upper[j] ("dimension 2: expected finite lower < upper, got
// [1, 1]").
std::vector<std::vector<double>> latin_hypercube(std::size_t n, const std::vector<double>& lower,
                                                 const std::vector<double>& upper,
                                                 std::uint64_t seed);

}  // namespace railval::validation
