# cmake -DINPUT=<file.js> -DOUTPUT=<file.cpp> -DSYMBOL=<name> -P embed_text.cmake
# Writes a C++ source that holds INPUT's bytes as one raw string literal,
# railval::reports::vendor::<SYMBOL>_data / <SYMBOL>_size (see
# src/vendor_bundles.hpp). g++ has no practical limit on a literal's length
# and compiles a 500 kB raw string in well under a second (a char array
# initialiser of the same size takes far longer).
foreach(var INPUT OUTPUT SYMBOL)
  if(NOT DEFINED ${var})
    message(FATAL_ERROR "embed_text.cmake: expected -D${var}=..., got none")
  endif()
endforeach()
file(READ "${INPUT}" text)
set(delimiter "railval_js")
string(FIND "${text}" ")${delimiter}\"" found)
if(NOT found EQUAL -1)
  message(FATAL_ERROR "${INPUT}: byte ${found}: expected no ')${delimiter}\"' (the raw string's end), got one")
endif()
string(FIND "${text}" "</script" found)
if(NOT found EQUAL -1)
  message(FATAL_ERROR "${INPUT}: byte ${found}: expected no '</script' (it would end the report's inline script), got one")
endif()
file(WRITE "${OUTPUT}.tmp"
  "// Generated from ${INPUT} by reports/cmake/embed_text.cmake; do not edit.\n"
  "#include <cstddef>\n\n"
  "namespace railval::reports::vendor {\n"
  "extern const char ${SYMBOL}_data[];\n"
  "extern const std::size_t ${SYMBOL}_size;\n"
  "const char ${SYMBOL}_data[] = R\"${delimiter}(")
file(APPEND "${OUTPUT}.tmp" "${text}")
file(APPEND "${OUTPUT}.tmp"
  ")${delimiter}\";\n"
  "const std::size_t ${SYMBOL}_size = sizeof(${SYMBOL}_data) - 1;\n"
  "}  // namespace railval::reports::vendor\n")
file(RENAME "${OUTPUT}.tmp" "${OUTPUT}")
