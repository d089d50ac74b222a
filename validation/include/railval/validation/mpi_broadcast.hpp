#pragma once
// Decisions the root makes once and every rank then follows (the runs a
// campaign still has to do): sent from rank 0 to all ranks of an active
// MpiSession; without MPI the value is returned as it is.

#include <cstddef>
#include <vector>

#include "railval/validation/task_executor.hpp"

namespace railval::validation {

// Every rank calls it; the root's `values` come back on all of them.
std::vector<std::size_t> broadcast_from_root(const MpiSession& mpi,
                                             std::vector<std::size_t> values);

}  // namespace railval::validation
