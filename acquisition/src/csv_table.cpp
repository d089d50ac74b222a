#include "railval/acquisition/csv_table.hpp"

#include <fmt/format.h>

#include <cmath>

#include "railval/acquisition/input_error.hpp"
#include "railval/acquisition/line_input.hpp"
#include "railval/acquisition/number_format.hpp"

namespace railval::acquisition {
namespace {

using detail::has_control_char;
using detail::quote_text;
using detail::trim_blanks;

// Splits a line at ',' into trimmed fields (no quoting: railval tables hold
// names and numbers only).
void split_fields(std::string_view line, std::vector<std::string>& out) {
  out.clear();
  while (true) {
    const auto comma = line.find(',');
    out.emplace_back(trim_blanks(line.substr(0, comma)));
    if (comma == std::string_view::npos) break;
    line.remove_prefix(comma + 1);
  }
}

bool is_blank_line(std::string_view line) { return trim_blanks(line).empty(); }

}  // namespace

CsvTable CsvTable::read(const std::filesystem::path& path) {
  return from_lines(*detail::LineInput::open(path));
}

CsvTable CsvTable::parse(std::string_view text, std::string name) {
  return from_lines(*detail::LineInput::from_memory(text, std::move(name)));
}

CsvTable CsvTable::from_lines(detail::LineInput& lines) {
  CsvTable table;
  table.name_ = lines.name();
  std::string_view line;
  bool have_header = false;
  std::vector<std::string> fields;
  while (lines.next(line)) {
    const std::int64_t line_number = lines.line_number();
    if (is_blank_line(line)) continue;
    if (!have_header && trim_blanks(line).front() == '#') continue;
    if (has_control_char(line)) {
      throw_input_error(
          {table.name_, line_number},
          fmt::format("expected text, got a control character in {}", quote_text(line)));
    }
    split_fields(line, fields);
    if (!have_header) {
      for (std::size_t c = 0; c < fields.size(); ++c) {
        if (fields[c].empty()) {
          throw_input_error(
              {table.name_, line_number},
              fmt::format("expected a column name in column {}, got an empty field", c + 1));
        }
        for (std::size_t k = 0; k < c; ++k) {
          if (fields[k] == fields[c]) {
            throw_input_error({table.name_, line_number, fields[c]},
                              fmt::format("expected unique column names, got a duplicate of "
                                          "column {} in column {}",
                                          k + 1, c + 1));
          }
        }
      }
      table.columns_ = fields;
      have_header = true;
      continue;
    }
    if (fields.size() != table.columns_.size()) {
      const std::string_view channel = fields.size() < table.columns_.size()
                                           ? std::string_view(table.columns_[fields.size()])
                                           : std::string_view(table.columns_.back());
      throw_input_error(
          {table.name_, line_number, channel},
          fmt::format("expected {} fields, got {}", table.columns_.size(), fields.size()));
    }
    table.fields_.push_back(fields);
    table.lines_.push_back(line_number);
  }
  if (!have_header) {
    throw_input_error({table.name_}, "expected a header line of column names, got an empty file");
  }
  return table;
}

std::optional<std::size_t> CsvTable::find_column(std::string_view column) const {
  for (std::size_t c = 0; c < columns_.size(); ++c) {
    if (columns_[c] == column) return c;
  }
  return std::nullopt;
}

std::size_t CsvTable::require_column(std::string_view column) const {
  const auto c = find_column(column);
  if (!c) {
    throw_input_error({name_, 0, column},
                      fmt::format("expected a column '{}', got none (columns: {})", column,
                                  fmt::join(columns_, ",")));
  }
  return *c;
}

std::optional<double> CsvTable::optional_number(std::size_t row, std::size_t column) const {
  if (fields_[row][column].empty()) return std::nullopt;
  return number(row, column);
}

double CsvTable::number(std::size_t row, std::size_t column) const {
  const std::string& field = fields_[row][column];
  const InputLocation where{name_, lines_[row], columns_[column]};
  if (field.empty()) throw_input_error(where, "expected a number, got an empty field");
  double value = 0.0;
  if (!parse_double(field, value)) {
    throw_input_error(where, fmt::format("expected a number, got {}", quote_text(field)));
  }
  if (!std::isfinite(value)) {
    throw_input_error(where, fmt::format("expected a finite number, got {}", quote_text(field)));
  }
  return value;
}

std::string csv_field(std::string_view text) {
  if (text.find_first_of(",\"\r\n") == std::string_view::npos) return std::string(text);
  std::string out = "\"";
  for (const char c : text) out += c == '"' ? std::string("\"\"") : std::string(1, c);
  return out + "\"";
}

}  // namespace railval::acquisition
