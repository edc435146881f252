#include "csv_table.hpp"

#include <fmt/format.h>

#include <map>

#include "cli_limits.hpp"
#include "command_registry.hpp"

namespace pickline::cli {

namespace {
std::string_view trim(std::string_view s) {
  while (!s.empty() && (s.front() == ' ' || s.front() == '\t')) s.remove_prefix(1);
  while (!s.empty() && (s.back() == ' ' || s.back() == '\t' || s.back() == '\r')) s.remove_suffix(1);
  return s;
}
}  // namespace

std::optional<std::size_t> CsvTable::column(std::string_view name) const {
  for (std::size_t i = 0; i < header.size(); ++i)
    if (trim(header[i]) == name) return i;
  return std::nullopt;
}

CsvTable read_csv(std::string_view text, const std::string& source) {
  // A UTF-8 byte order mark (spreadsheets write one) is not part of the first column's name.
  if (text.substr(0, 3) == "\xEF\xBB\xBF") text.remove_prefix(3);
  CsvTable table;
  std::vector<std::string> row;
  std::string field;
  bool in_quotes = false;
  bool row_has_content = false;
  std::size_t line = 1;        // current line
  std::size_t row_line = 1;    // line on which the current row started
  auto end_row = [&] {
    row.push_back(std::move(field));
    field.clear();
    if (row_has_content || row.size() > 1) {
      if (table.header.empty()) {
        if (row.size() > limits::kMaxCsvColumns)
          throw UsageError{fmt::format("{}: the header has {} columns, more than the limit of {}", source, row.size(),
                                       limits::kMaxCsvColumns)};
        table.header = std::move(row);
      } else {
        if (row.size() != table.header.size())
          throw UsageError{fmt::format("{}: line {} (data row {}) has {} fields, the header has {} (every row must "
                                       "have one field per column)",
                                       source, row_line, table.rows.size() + 1, row.size(), table.header.size())};
        if (table.rows.size() == limits::kMaxCsvRows)
          throw UsageError{fmt::format("{}: more than {} data rows (the documented limit)", source,
                                       limits::kMaxCsvRows)};
        table.rows.push_back(std::move(row));
        table.row_lines.push_back(row_line);
      }
    }
    row.clear();
    row_has_content = false;
  };
  const std::size_t n = text.size();
  for (std::size_t i = 0; i < n; ++i) {
    const char c = text[i];
    if (in_quotes) {
      if (c == '"') {
        if (i + 1 < n && text[i + 1] == '"') {
          field.push_back('"');
          ++i;
        } else {
          in_quotes = false;
        }
      } else {
        if (c == '\n') ++line;
        field.push_back(c);
      }
      continue;
    }
    switch (c) {
      case '"': in_quotes = true; row_has_content = true; break;
      case ',': row.push_back(std::move(field)); field.clear(); row_has_content = true; break;
      case '\r': break;
      case '\n':
        end_row();
        ++line;
        row_line = line;
        break;
      default: field.push_back(c); row_has_content = true; break;
    }
  }
  if (in_quotes) throw UsageError{fmt::format("{}: line {}: unterminated quoted field", source, row_line)};
  if (row_has_content || !field.empty()) end_row();
  if (table.header.empty()) throw UsageError{source + ": the file is empty (a header row is required)"};
  std::map<std::string_view, std::size_t> seen;
  for (std::size_t i = 0; i < table.header.size(); ++i) {
    const std::string_view name = trim(table.header[i]);
    if (name.empty()) continue;  // unnamed columns are passed through
    const auto [it, fresh] = seen.emplace(name, i);
    if (!fresh)
      throw UsageError{fmt::format("{}: column {} appears twice in the header (columns {} and {})", source,
                                   quote_value(name), it->second + 1, i + 1)};
  }
  return table;
}

CsvTable read_csv_file(const std::string& path, const std::string& option_name) {
  const std::string text = read_input_file(path, option_name, limits::kMaxInputBytes);
  return read_csv(text, option_name + " " + quote_value(path));
}

void refuse_output_columns(const CsvTable& table, const std::vector<std::string_view>& appended,
                           const std::string& source) {
  for (std::string_view name : appended)
    if (table.column(name))
      throw UsageError{fmt::format("{}: the input has a column {}, which this command appends to its output "
                                   "(rename or remove that column)",
                                   source, quote_value(name))};
}

void append_csv_field(std::string& line, std::string_view field) {
  if (field.find_first_of(",\"\n\r") == std::string_view::npos) {
    line.append(field);
    return;
  }
  line.push_back('"');
  for (char c : field) {
    if (c == '"') line.push_back('"');
    line.push_back(c);
  }
  line.push_back('"');
}

RealParse csv_real(std::string_view field) { return parse_real(trim(field)); }

std::optional<double> parse_double(std::string_view text) { return csv_real(text).value; }

}  // namespace pickline::cli
