#include "railval/validation/mpi_broadcast.hpp"

#include <mpi.h>

#include <cstdint>

namespace railval::validation {

std::vector<std::size_t> broadcast_from_root(const MpiSession& mpi,
                                             std::vector<std::size_t> values) {
  if (!mpi.active() || mpi.size() == 1) return values;
  std::uint64_t count = values.size();
  MPI_Bcast(&count, 1, MPI_UINT64_T, 0, MPI_COMM_WORLD);
  std::vector<std::uint64_t> wire(values.begin(), values.end());
  wire.resize(count);
  if (count > 0) MPI_Bcast(wire.data(), static_cast<int>(count), MPI_UINT64_T, 0, MPI_COMM_WORLD);
  return {wire.begin(), wire.end()};
}

std::vector<double> broadcast_from_root(const MpiSession& mpi, std::vector<double> values) {
  if (!mpi.active() || mpi.size() == 1) return values;
  std::uint64_t count = values.size();
  MPI_Bcast(&count, 1, MPI_UINT64_T, 0, MPI_COMM_WORLD);
  values.resize(count);
  if (count > 0) MPI_Bcast(values.data(), static_cast<int>(count), MPI_DOUBLE, 0, MPI_COMM_WORLD);
  return values;
}

}  // namespace railval::validation
