railval_add_module(acquisition
  SOURCES
    src/atomic_output.cpp
    src/channel_names.cpp
    src/csv_record_io.cpp
    src/csv_table.cpp
    src/hdf5_record_io.cpp
    src/input_error.cpp
    src/input_files.cpp
    src/line_input.cpp
    src/memory_record_writer.cpp
    src/number_format.cpp
    src/progress.cpp
    src/record.cpp
    src/record_io.cpp
    src/toml_reader.cpp
    src/toml_text.cpp
  DEPS fmt::fmt Threads::Threads tomlplusplus::tomlplusplus)
target_include_directories(railval_acquisition PRIVATE ${FCCP_INCLUDE_DIR} ${FAST_FLOAT_INCLUDE_DIR}
  ${HDF5_C_INCLUDE_DIRS} ${HDF5_INCLUDE_DIRS})
target_link_libraries(railval_acquisition PRIVATE ${HDF5_C_LIBRARIES})
# GCC 12 at -O3 reports a false -Wrestrict inside std::string concatenation
# (GCC bug 105651) in channel_names.cpp; silence it for that file only.
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
  set_source_files_properties(src/channel_names.cpp PROPERTIES COMPILE_OPTIONS -Wno-restrict)
endif()

# Short example: write a record to HDF5 in blocks and read it back.
if(NOT RAILVAL_FUZZ)
  add_executable(acquisition_example examples/record_example.cpp)
  target_link_libraries(acquisition_example PRIVATE railval::acquisition railval_build_flags)
endif()
