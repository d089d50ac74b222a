// libFuzzer target: arbitrary bytes as a CsvTable; every field is read as
// text and as a number. InputError is the expected outcome; anything else
// escaping aborts.

#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <string>

#include "line_reader_buffer.hpp"
#include "railval/acquisition/csv_table.hpp"
#include "railval/acquisition/input_error.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using railval::acquisition::CsvTable;
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    const CsvTable table = CsvTable::parse(text, "fuzz.csv");
    for (std::size_t r = 0; r < table.rows(); ++r) {
      if (table.line_of(r) < 1) std::abort();
      for (std::size_t c = 0; c < table.columns().size(); ++c) {
        (void)table.text(r, c).size();
        try {
          if (const auto v = table.optional_number(r, c); v && !std::isfinite(*v)) std::abort();
        } catch (const railval::InputError&) {
        }
      }
    }
    if (!table.columns().empty()) (void)table.require_column(table.columns().front());
  } catch (const railval::InputError&) {
  }
  return 0;
}
