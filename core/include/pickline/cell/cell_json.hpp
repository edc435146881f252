#pragma once
//! \file Loading and saving a cell as JSON (the edge: algorithms never see JSON). Schema and
//! ranges: docs/cell-format.md. Errors name the JSON pointer of the offending value
//! (Validation::field, e.g. "/robot/link_lengths/0") and the allowed range (Validation::message).
//! Never throws for bad input.

#include <filesystem>
#include <string>
#include <string_view>

#include "pickline/cell/cell.hpp"
#include "pickline/common/validation.hpp"

namespace pickline::cell {

//! Result of parsing or loading a cell.
struct CellLoadResult {
  Cell cell;         //!< the loaded cell when ok(); the default cell otherwise
  Validation error;  //!< JSON pointer + message when not ok

  [[nodiscard]] bool ok() const noexcept { return error.ok(); }
};

//! Parses a cell from JSON text and validates it (Cell::validate()). Unknown members are errors
//! (they are usually typos), missing members are errors too: a cell file is complete.
[[nodiscard]] CellLoadResult parse_cell_json(std::string_view text);

//! Reads and parses a file. A missing or unreadable file is an error with an empty field.
[[nodiscard]] CellLoadResult load_cell_file(const std::filesystem::path& path);

//! Canonical JSON text of a cell (2-space indent, fixed member order, shortest round-trip numbers,
//! trailing newline). parse_cell_json(to_json_text(c)).cell == c, and for a canonical text t,
//! to_json_text(parse_cell_json(t).cell) == t.
[[nodiscard]] std::string to_json_text(const Cell& cell);

//! Writes to_json_text(cell) to a file. The cell is validated first; invalid cells are not written.
[[nodiscard]] Validation save_cell_file(const Cell& cell, const std::filesystem::path& path);

//! The built-in default cell as canonical JSON text (equals resources/default_cell.json).
[[nodiscard]] std::string default_cell_json();

}  // namespace pickline::cell
