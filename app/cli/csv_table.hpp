#pragma once
// Minimal RFC 4180 CSV reading/writing for the batch commands (profile-batch, predict-batch).
// Fields may be quoted ("a,b" and "" for a quote); rows end in \n or \r\n.

#include <cstddef>
#include <istream>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace pickline::cli {

struct CsvTable {
  std::vector<std::string> header;
  std::vector<std::vector<std::string>> rows;

  //! Index of a column by exact (trimmed) name, or nullopt.
  [[nodiscard]] std::optional<std::size_t> column(std::string_view name) const;
};

//! Reads the whole stream; the first non-empty line is the header. Throws UsageError on a
//! malformed file (unterminated quote) naming `source`.
CsvTable read_csv(std::istream& in, const std::string& source);

//! Reads a file (UsageError "--in: cannot open FILE" when it cannot be opened).
CsvTable read_csv_file(const std::string& path, const std::string& option_name);

//! Appends `field` to `line`, quoted when it contains a comma, quote or newline.
void append_csv_field(std::string& line, std::string_view field);

//! Writes `text` to `path`, or to standard output when `path` is empty. A file that cannot be
//! opened is a UsageError naming `option_name`; a failed write is a CommandFailure.
void write_output(const std::string& text, const std::string& path, const std::string& option_name);

//! Parses a whole field as a finite or non-finite double ("nan", "inf" accepted so that
//! validation, not parsing, rejects them). Returns nullopt when the text is not a number.
std::optional<double> parse_double(std::string_view text);

}  // namespace pickline::cli
