#pragma once
// RFC 4180 CSV reading/writing for the batch commands (profile-batch, predict-batch).
// Fields may be quoted ("a,b" and "" for a quote); rows end in \n or \r\n; a UTF-8 byte order
// mark before the header is skipped; empty lines are skipped. The file is refused (UsageError
// naming the source) when a row has more or fewer fields than the header, when a column name
// appears twice, when a quote is not closed, or beyond limits::kMaxCsvRows / kMaxCsvColumns.
#include <cstddef>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "cli_output.hpp"
#include "option_values.hpp"

namespace pickline::cli {

struct CsvTable {
  std::vector<std::string> header;
  std::vector<std::vector<std::string>> rows;  //!< every row has header.size() fields
  std::vector<std::size_t> row_lines;          //!< line (1-based) on which each row starts

  //! Index of a column by exact (trimmed) name, or nullopt.
  [[nodiscard]] std::optional<std::size_t> column(std::string_view name) const;
};

//! Parses CSV text; the first non-empty line is the header. Throws UsageError naming `source`.
CsvTable read_csv(std::string_view text, const std::string& source);

//! Reads and parses a file (read_input_file with limits::kMaxInputBytes, then read_csv).
CsvTable read_csv_file(const std::string& path, const std::string& option_name);

//! UsageError when the input has a column that the command appends (its output would have the
//! column twice): e.g. profile-batch's "duration".
void refuse_output_columns(const CsvTable& table, const std::vector<std::string_view>& appended,
                           const std::string& source);

//! Appends `field` to `line`, quoted when it contains a comma, quote or newline.
void append_csv_field(std::string& line, std::string_view field);

//! A numeric CSV field: spaces and tabs around it are ignored, then parse_real() (strict
//! decimal, finite; see option_values.hpp).
[[nodiscard]] RealParse csv_real(std::string_view field);

//! csv_real(field).value.
[[nodiscard]] std::optional<double> parse_double(std::string_view text);

}  // namespace pickline::cli
