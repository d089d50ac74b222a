# validation: campaigns (the task executor: a thread pool, OpenMPI across
# machines), theory-vs-test comparison.
find_package(MPI REQUIRED COMPONENTS CXX)

railval_add_module(validation
  SOURCES
    src/mpi_executor.cpp
    src/task_executor.cpp
  DEPS railval::acquisition fmt::fmt Threads::Threads MPI::MPI_CXX)
