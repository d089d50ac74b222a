include(GoogleTest)

# railval_add_test(<name> SOURCES ... DEPS ... [LONG <gtest filter>]
# [EXTENDED <gtest filter>]): one GoogleTest executable, its tests discovered
# at ctest time (no test binary runs during the build). Tests matching LONG
# (a GoogleTest filter such as "*CriticalSpeed*:TrainRun.*") get the ctest
# label `long`: minutes of simulated time that the sanitizer run leaves out
# by that label. Tests matching EXTENDED get the label `extended` (one
# label: gtest_discover_tests splits a list): further points of a validation
# already checked at others (minutes each), which both test presets leave
# out; `ctest --test-dir build/release -L extended` runs them.
function(railval_add_test name)
  cmake_parse_arguments(ARG "" "LONG;EXTENDED" "SOURCES;DEPS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE ${ARG_DEPS} GTest::gtest GTest::gtest_main railval_build_flags)
  set(environment "RAILVAL_TEST_TMP=${CMAKE_CURRENT_BINARY_DIR}/tmp")
  set(excluded "${ARG_LONG}")
  if(ARG_EXTENDED)
    set(excluded "${excluded}:${ARG_EXTENDED}")
    gtest_discover_tests(${name} DISCOVERY_MODE PRE_TEST TEST_FILTER "${ARG_EXTENDED}"
      PROPERTIES ENVIRONMENT "${environment}" LABELS extended)
  endif()
  if(ARG_LONG)
    set(long_filter "${ARG_LONG}")
    if(ARG_EXTENDED)
      set(long_filter "${ARG_LONG}-${ARG_EXTENDED}")
    endif()
    gtest_discover_tests(${name} DISCOVERY_MODE PRE_TEST TEST_FILTER "-${excluded}"
      PROPERTIES ENVIRONMENT "${environment}")
    gtest_discover_tests(${name} DISCOVERY_MODE PRE_TEST TEST_FILTER "${long_filter}"
      PROPERTIES ENVIRONMENT "${environment}" LABELS long)
  else()
    gtest_discover_tests(${name} DISCOVERY_MODE PRE_TEST PROPERTIES ENVIRONMENT "${environment}")
  endif()
endfunction()

# Counts operator new calls for the no-allocation checks (linked as an object
# library so its replacement operator new is always part of the test binary).
add_library(railval_test_allocation_counter OBJECT support/allocation_counter.cpp)
target_include_directories(railval_test_allocation_counter PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/support)
target_link_libraries(railval_test_allocation_counter PRIVATE railval_build_flags)

foreach(suite acquisition calibration assessment datasets simulation validation reports apps)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${suite}/CMakeLists.txt)
    add_subdirectory(${suite})
  endif()
endforeach()
