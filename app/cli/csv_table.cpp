#include "csv_table.hpp"

#include <charconv>
#include <cstdio>
#include <fstream>
#include <iterator>
#include <sstream>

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

CsvTable read_csv(std::istream& in, const std::string& source) {
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  CsvTable table;
  std::vector<std::string> row;
  std::string field;
  bool in_quotes = false;
  bool row_has_content = false;
  auto end_row = [&] {
    row.push_back(std::move(field));
    field.clear();
    if (row_has_content || row.size() > 1) {
      if (table.header.empty()) table.header = std::move(row);
      else table.rows.push_back(std::move(row));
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
        field.push_back(c);
      }
      continue;
    }
    switch (c) {
      case '"': in_quotes = true; row_has_content = true; break;
      case ',': row.push_back(std::move(field)); field.clear(); row_has_content = true; break;
      case '\r': break;
      case '\n': end_row(); break;
      default: field.push_back(c); row_has_content = true; break;
    }
  }
  if (in_quotes) throw UsageError{source + ": unterminated quoted field"};
  if (row_has_content || !field.empty()) end_row();
  if (table.header.empty()) throw UsageError{source + ": the file is empty (a header row is required)"};
  return table;
}

CsvTable read_csv_file(const std::string& path, const std::string& option_name) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw UsageError{option_name + ": cannot open '" + path + "'"};
  return read_csv(in, option_name + " '" + path + "'");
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

void write_output(const std::string& text, const std::string& path, const std::string& option_name) {
  if (path.empty()) {
    if (std::fwrite(text.data(), 1, text.size(), stdout) != text.size())
      throw CommandFailure{option_name + ": failed writing standard output"};
    return;
  }
  std::FILE* f = std::fopen(path.c_str(), "wb");
  if (!f) throw UsageError{option_name + ": cannot write '" + path + "'"};
  const bool ok = std::fwrite(text.data(), 1, text.size(), f) == text.size();
  if (std::fclose(f) != 0 || !ok) throw CommandFailure{option_name + ": failed writing '" + path + "'"};
}

std::optional<double> parse_double(std::string_view text) {
  text = trim(text);
  if (text.empty()) return std::nullopt;
  if (text.front() == '+') text.remove_prefix(1);
  double value = 0.0;
  const auto* first = text.data();
  const auto* last = text.data() + text.size();
  auto [ptr, ec] = std::from_chars(first, last, value);
  if (ec == std::errc::result_out_of_range) {
    return std::nullopt;
  }
  if (ec != std::errc() || ptr != last) return std::nullopt;
  return value;
}

}  // namespace pickline::cli
