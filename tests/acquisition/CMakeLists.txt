# acquisition: one *_test.cpp per source file of acquisition/src (the private
# headers in acquisition/src are included for the memory reader and LineInput).
railval_add_test(acquisition_tests
  SOURCES
    atomic_output_test.cpp
    channel_names_test.cpp
    csv_record_io_test.cpp
    csv_table_test.cpp
    hdf5_record_io_test.cpp
    input_error_test.cpp
    input_files_test.cpp
    line_input_test.cpp
    number_format_test.cpp
    progress_test.cpp
    record_io_test.cpp
    record_test.cpp
    toml_reader_test.cpp
    toml_text_test.cpp
  DEPS railval::acquisition)
target_include_directories(acquisition_tests PRIVATE
  ${CMAKE_CURRENT_SOURCE_DIR}/../../acquisition/src ${HDF5_C_INCLUDE_DIRS} ${HDF5_INCLUDE_DIRS})
# The HDF5 tests write foreign and damaged files with plain HDF5 calls.
target_link_libraries(acquisition_tests PRIVATE ${HDF5_C_LIBRARIES})
