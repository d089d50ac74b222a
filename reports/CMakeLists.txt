# reports: self-contained interactive HTML reports (Vega-Lite), the Vega
# bundles in reports/vendor embedded into the library at build time.
find_package(nlohmann_json REQUIRED)

set(railval_reports_bundles vega vega-lite vega-embed)
set(railval_reports_generated)
foreach(bundle ${railval_reports_bundles})
  string(REPLACE "-" "_" symbol "${bundle}_js")
  set(input ${CMAKE_CURRENT_SOURCE_DIR}/vendor/${bundle}.min.js)
  set(output ${CMAKE_CURRENT_BINARY_DIR}/generated/${symbol}.cpp)
  add_custom_command(OUTPUT ${output}
    COMMAND ${CMAKE_COMMAND} -E make_directory ${CMAKE_CURRENT_BINARY_DIR}/generated
    COMMAND ${CMAKE_COMMAND} -DINPUT=${input} -DOUTPUT=${output} -DSYMBOL=${symbol}
            -P ${CMAKE_CURRENT_SOURCE_DIR}/cmake/embed_text.cmake
    DEPENDS ${input} ${CMAKE_CURRENT_SOURCE_DIR}/cmake/embed_text.cmake
    COMMENT "Embedding reports/vendor/${bundle}.min.js"
    VERBATIM)
  list(APPEND railval_reports_generated ${output})
endforeach()

railval_add_module(reports
  SOURCES
    src/campaign_report.cpp
    src/comparison_report.cpp
    src/decimation.cpp
    src/html_escape.cpp
    src/html_report.cpp
    src/identification_report.cpp
    src/vega_specs.cpp
    ${railval_reports_generated}
  DEPS railval::acquisition railval::validation nlohmann_json::nlohmann_json fmt::fmt)
target_include_directories(railval_reports PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
