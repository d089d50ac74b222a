#pragma once
// Private: the field-level number parser shared by parse_double() and the CSV
// record reader's row loop, so both accept exactly the same text. Header-only
// so the row loop inlines it (the bare parse speed is the benchmark target).

#include <fast_float/fast_float.h>

#include <system_error>

namespace railval::acquisition::detail {

inline bool is_blank(char c) { return c == ' ' || c == '\t'; }

// Parses one number from the field starting at `p` and ending at the next ','
// or at `end`. ASCII blanks around the number are allowed; a leading '+' is
// accepted (some loggers write "+1.5E+00"). Returns the position of the ','
// or `end` that closes the field, or nullptr when the field is not exactly
// one number (empty, text, trailing junk). NaN and Inf parse successfully;
// callers decide whether to accept them.
inline const char* parse_number_field(const char* p, const char* end, double& value) {
  while (p != end && is_blank(*p)) ++p;
  if (p != end && *p == '+' && end - p > 1 && p[1] != '-' && p[1] != '+') ++p;
  const auto result = fast_float::from_chars(p, end, value);
  if (result.ec != std::errc()) return nullptr;
  const char* q = result.ptr;
  while (q != end && is_blank(*q)) ++q;
  if (q != end && *q != ',') return nullptr;
  return q;
}

}  // namespace railval::acquisition::detail
