#pragma once
// Small CSV tables with a header row (calibration load steps, sections,
// overrides): fields kept as text, looked up by column name, numbers parsed
// exactly on request with errors naming file, row and column. Lines starting
// with '#' before the header and blank lines are skipped. Read with fccp's
// LineReader. For long numeric records use record_io.hpp instead.

#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace railval::acquisition {

namespace detail {
class LineInput;  // line source (line_input.hpp)
}

class CsvTable {
 public:
  // Reads the whole file; throws InputError for a missing/empty file, an
  // empty or duplicate header name, or a row with the wrong number of fields.
  static CsvTable read(const std::filesystem::path& path);
  // Same from memory (fuzzing, tests); `name` is used in messages.
  static CsvTable parse(std::string_view text, std::string name);

  const std::string& name() const { return name_; }
  const std::vector<std::string>& columns() const { return columns_; }
  std::size_t rows() const { return fields_.size(); }
  std::int64_t line_of(std::size_t row) const { return lines_[row]; }  // 1-based file line

  std::optional<std::size_t> find_column(std::string_view column) const;
  // Throws InputError "missing column X" naming the file.
  std::size_t require_column(std::string_view column) const;

  const std::string& text(std::size_t row, std::size_t column) const {
    return fields_[row][column];
  }
  // Finite number; throws InputError naming file, line and column for empty,
  // non-numeric, NaN or Inf fields.
  double number(std::size_t row, std::size_t column) const;
  // As number(), but an empty field gives nullopt.
  std::optional<double> optional_number(std::size_t row, std::size_t column) const;

 private:
  // Shared by read() and parse(): header, rows and checks from any line source.
  static CsvTable from_lines(detail::LineInput& input);

  std::string name_;
  std::vector<std::string> columns_;
  std::vector<std::vector<std::string>> fields_;
  std::vector<std::int64_t> lines_;
};

// A text as one CSV field for writing: quoted (RFC 4180, quotes doubled)
// when it holds a comma, quote or line break, else as it is.
std::string csv_field(std::string_view text);

}  // namespace railval::acquisition
