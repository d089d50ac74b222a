# Warning and sanitizer flags shared by every railval target.
add_library(railval_build_flags INTERFACE)
target_compile_options(railval_build_flags INTERFACE -Wall -Wextra -Wpedantic)
if(RAILVAL_WERROR)
  target_compile_options(railval_build_flags INTERFACE -Werror)
endif()
if(RAILVAL_SANITIZE)
  target_compile_options(railval_build_flags INTERFACE
    -fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  target_link_options(railval_build_flags INTERFACE -fsanitize=address,undefined)
endif()

# railval_add_module(<name> SOURCES ... DEPS ...): one library per module,
# public headers under <name>/include/railval/<name>/.
function(railval_add_module name)
  cmake_parse_arguments(ARG "" "" "SOURCES;DEPS" ${ARGN})
  add_library(railval_${name} ${ARG_SOURCES})
  add_library(railval::${name} ALIAS railval_${name})
  target_include_directories(railval_${name} PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
  target_link_libraries(railval_${name} PUBLIC ${ARG_DEPS} PRIVATE railval_build_flags)
endfunction()
