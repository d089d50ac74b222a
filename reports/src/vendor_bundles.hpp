#pragma once
// The vendored Vega bundles (reports/vendor/*.min.js), compiled into the
// library by reports/cmake/embed_text.cmake.

#include <cstddef>
#include <string_view>

namespace railval::reports::vendor {

extern const char vega_js_data[];
extern const std::size_t vega_js_size;
extern const char vega_lite_js_data[];
extern const std::size_t vega_lite_js_size;
extern const char vega_embed_js_data[];
extern const std::size_t vega_embed_js_size;

inline std::string_view vega_js() { return {vega_js_data, vega_js_size}; }
inline std::string_view vega_lite_js() { return {vega_lite_js_data, vega_lite_js_size}; }
inline std::string_view vega_embed_js() { return {vega_embed_js_data, vega_embed_js_size}; }

}  // namespace railval::reports::vendor
