#pragma once
// Exact text <-> double conversion used by every CSV reader and writer.
// Writing uses the shortest representation that reads back to the same
// double (std::to_chars); reading uses fast_float (correctly rounded), so a
// CSV round trip is bit-exact.

#include <string>
#include <string_view>

namespace railval::acquisition {

// Largest text format_double() produces ("-1.2345678901234567e-308").
inline constexpr std::size_t kMaxDoubleChars = 32;

// Writes the shortest round-trip form of v into out (>= kMaxDoubleChars);
// returns the number of characters written. NaN/Inf are written as "nan"/"inf".
std::size_t format_double(double v, char* out);
std::string format_double(double v);

// Parses the whole of text (no surrounding spaces allowed except ASCII blanks,
// which are trimmed) as a finite or non-finite double. Returns false when text
// is empty or not entirely a number.
bool parse_double(std::string_view text, double& value);

}  // namespace railval::acquisition
