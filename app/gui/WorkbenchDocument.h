#pragma once
//! \file The workbench document: the cell JSON (pickline::cell, docs/cell-format.md) plus the
//! workbench's own state in one top-level member `"workbench"`: E and D [mm, cell frame] and the
//! level move (L, v_s, v_e [mm, mm/s]). A file without the member is a plain cell: E, D and the
//! level move take their defaults. The cell's members are read and written by the core alone;
//! the member is appended after them (the core's canonical text is kept byte for byte) and taken
//! out before the core parses the rest (docs/gui.md, "Files").

#include <QByteArray>
#include <QString>
#include <optional>

#include "pickline/cell/cell_json.hpp"
#include "pickline/common/validation.hpp"
#include "pickline/pick/prediction_input.hpp"

namespace pickline::gui {

//! What the document keeps besides the cell.
struct WorkbenchState {
  pick::Point2 effector;        //!< E [mm], cell frame
  pick::Point2 workpiece;       //!< D [mm], cell frame
  double distance{300.0};       //!< L of the level move [mm]
  double start_velocity{0.0};   //!< v_s [mm/s]
  double end_velocity{0.0};     //!< v_e [mm/s]
  bool operator==(const WorkbenchState&) const = default;
};

//! A parsed document.
struct DocumentLoad {
  cell::CellLoadResult cell;            //!< the cell (its error names the JSON pointer)
  std::optional<WorkbenchState> state;  //!< the "workbench" member when present and valid
  Validation error;                     //!< a malformed "workbench" member ("/workbench/effector/x")

  [[nodiscard]] bool ok() const noexcept { return cell.ok() && error.ok(); }
};

//! Parses a document's text. The "workbench" member, when present, must be an object with the
//! members effector {x, y}, workpiece {x, y}, level_move {distance, start_velocity, end_velocity},
//! each a finite number in [-1e6, 1e6]; anything else is an error naming its pointer.
[[nodiscard]] DocumentLoad parseDocument(const QByteArray& text);

//! The document's text: cell::to_json_text(cell) with the "workbench" member appended.
[[nodiscard]] QByteArray documentText(const cell::Cell& cell, const WorkbenchState& state);

}  // namespace pickline::gui
