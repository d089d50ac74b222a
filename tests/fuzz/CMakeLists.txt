# libFuzzer targets (configure with clang++ and RAILVAL_FUZZ=ON, preset `fuzz`).
# Each feeds arbitrary bytes to a reader: an InputError is the expected
# outcome for bad input; any other exception, a crash or a sanitizer report
# is a bug. Run e.g. `build/fuzz/tests/fuzz/csv_record_fuzz -max_total_time=60`.

if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "RAILVAL_FUZZ needs clang++ (libFuzzer), got ${CMAKE_CXX_COMPILER_ID}")
endif()

set(RAILVAL_FUZZ_FLAGS -fsanitize=fuzzer,address,undefined -fno-sanitize-recover=undefined
    -fno-omit-frame-pointer)
# The libraries get coverage instrumentation (so libFuzzer sees inside the
# parsers) and the same sanitizers, without libFuzzer's main().
set(RAILVAL_FUZZ_LIBRARY_FLAGS -fsanitize=fuzzer-no-link,address,undefined
    -fno-sanitize-recover=undefined -fno-omit-frame-pointer)

function(railval_add_fuzzer name source)
  cmake_parse_arguments(ARG "" "" "DEPS" ${ARGN})
  add_executable(${name} ${source})
  target_compile_options(${name} PRIVATE ${RAILVAL_FUZZ_FLAGS})
  target_link_options(${name} PRIVATE ${RAILVAL_FUZZ_FLAGS})
  target_link_libraries(${name} PRIVATE ${ARG_DEPS} railval_build_flags)
  foreach(dep ${ARG_DEPS})
    if(TARGET ${dep})
      get_target_property(library ${dep} ALIASED_TARGET)
      if(NOT library)
        set(library ${dep})
      endif()
      target_compile_options(${library} PRIVATE ${RAILVAL_FUZZ_LIBRARY_FLAGS})
    endif()
  endforeach()
endfunction()

railval_add_fuzzer(csv_record_fuzz csv_record_fuzz.cpp DEPS railval::acquisition)
# The memory reader factory is private to acquisition.
target_include_directories(csv_record_fuzz PRIVATE ${PROJECT_SOURCE_DIR}/acquisition/src)
railval_add_fuzzer(csv_table_fuzz csv_table_fuzz.cpp DEPS railval::acquisition)

if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/calibration_toml_fuzz.cpp AND TARGET railval::calibration)
  railval_add_fuzzer(calibration_toml_fuzz calibration_toml_fuzz.cpp DEPS railval::calibration)
endif()
