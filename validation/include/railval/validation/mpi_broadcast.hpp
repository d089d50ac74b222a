#pragma once
// Decisions the root makes and every rank then follows (the runs a
// campaign still has to do, an identification's trial points): sent from rank 0 to all ranks of an active
// MpiSession; without MPI the value is returned as it is.

#include <cstddef>
#include <vector>

#include "railval/validation/task_executor.hpp"

namespace railval::validation {

// Every rank calls it; the root's `values` come back on all of them.
std::vector<std::size_t> broadcast_from_root(const MpiSession& mpi,
                                             std::vector<std::size_t> values);
// The same for numbers (an identification's trial points, bit for bit).
std::vector<double> broadcast_from_root(const MpiSession& mpi, std::vector<double> values);

}  // namespace railval::validation
