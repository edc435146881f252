#pragma once
// Input and output of pickline-cli with every failure reported:
//  - files are written atomically (pickline::write_file_atomic: temporary + fsync + rename), so a
//    failed write (disk full) leaves the old file, never a fragment;
//  - standard output is flushed and checked: `profile ... > /dev/full` exits 1 with an error line;
//  - JSON and CSV output never carry a non-finite number (nlohmann would print null): a NaN or inf
//    where a number is promised is an internal error (exit 1) naming the value, not silent output;
//  - input files are read with a size bound (limits::kMaxInputBytes) and a clear message for a
//    directory, a missing file, a read error.
#include <nlohmann/json.hpp>

#include <cstddef>
#include <string>
#include <string_view>

namespace pickline::cli {

//! Writes `text` to `path` atomically, or to standard output when `path` is empty. A file that
//! cannot be created (missing or read-only directory, a directory) is a UsageError naming
//! `option_name`; a failed write is a CommandFailure (the old file is kept).
void write_output(const std::string& text, const std::string& path, const std::string& option_name);

//! Writes `text` to standard output and flushes it; a failed write is a CommandFailure
//! ("standard output: No space left on device").
void write_stdout(std::string_view text);

//! Flushes standard output; returns the error text when it failed (or had failed earlier).
[[nodiscard]] std::string flush_stdout_error();

//! Reads a whole file of at most `max_bytes`. UsageError "<option>: ..." for a missing file, a
//! directory, a file larger than the limit, a read error.
[[nodiscard]] std::string read_input_file(const std::string& path, const std::string& option, std::size_t max_bytes);

//! `j.dump(indent)` after checking that every number is finite; CommandFailure naming the JSON
//! pointer of the first NaN / inf otherwise.
[[nodiscard]] std::string checked_dump(const nlohmann::json& j, int indent = -1);
[[nodiscard]] std::string checked_dump(const nlohmann::ordered_json& j, int indent = -1);

//! A finite number as CSV/text (shortest round-trip form); CommandFailure naming `what` for NaN/inf.
[[nodiscard]] std::string finite_text(double value, std::string_view what);

//! Like finite_text with a format (e.g. "{:.9g}").
[[nodiscard]] std::string finite_text(double value, std::string_view what, int significant_digits);

}  // namespace pickline::cli
