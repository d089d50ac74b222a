railval_add_module(acquisition
  SOURCES
    src/atomic_output.cpp
    src/channel_names.cpp
    src/csv_record_io.cpp
    src/csv_table.cpp
    src/hdf5_record_io.cpp
    src/input_error.cpp
    src/number_format.cpp
    src/progress.cpp
    src/record.cpp
    src/record_io.cpp
  DEPS fmt::fmt Threads::Threads)
target_include_directories(railval_acquisition PRIVATE ${FCCP_INCLUDE_DIR} ${FAST_FLOAT_INCLUDE_DIR}
  ${HDF5_C_INCLUDE_DIRS} ${HDF5_INCLUDE_DIRS})
target_link_libraries(railval_acquisition PRIVATE ${HDF5_C_LIBRARIES})
