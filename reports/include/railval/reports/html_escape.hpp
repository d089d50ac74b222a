#pragma once
// Escaping for the two places user text goes into a report page: HTML text
// and attributes, and JSON inside a <script> element.

#include <nlohmann/json.hpp>
#include <string>
#include <string_view>

namespace railval::reports {

// & < > " ' as character references: safe in text and in quoted attributes.
std::string html_escape(std::string_view text);

// A number for chart data: null for NaN and ±inf (JSON has no NaN; nlohmann
// would also write null, but the data should say so explicitly), else the
// value rounded to `significant_digits` (1..17) so the page stays small.
nlohmann::json json_number(double value, int significant_digits = 17);

// j.dump() made safe inside <script>: every '<', '>' and '&' (which JSON can
// only hold inside strings) as \u003c, \u003e, \u0026, and U+2028/U+2029 as
// \u2028/\u2029, so no "</script>" or "<!--" can appear. Invalid UTF-8 in a
// string is replaced (U+FFFD) instead of throwing.
std::string json_for_script(const nlohmann::json& j);

}  // namespace railval::reports
