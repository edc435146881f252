#pragma once
//! \file The one table of the cell file's values: JSON pointer, label, unit, allowed range and
//! accessor of every member. The JSON reader and writer (cell_json.cpp) walk it, Cell::validate()
//! checks its ranges, and error messages take their label and unit from it.
//!
//! Adding a member to the cell = one member in cell.hpp plus one row in kCellFields
//! (core/src/cell/cell_fields.cpp), with `since` = the format version that introduced it
//! (older files are read without it: the member keeps its default). A member under a new object
//! needs nothing else; a new optional object or list needs one row in the group table too.
//! docs/cell-format.md lists every row (a test holds the two together).

#include <cstddef>
#include <span>
#include <string>
#include <string_view>

#include "pickline/cell/cell.hpp"
#include "pickline/common/validation.hpp"

namespace pickline::cell {

//! What a cell field holds.
enum class FieldKind {
  Number,   //!< a finite double
  Integer,  //!< an integer (the format version)
  Text,     //!< a string; `range` bounds its length in characters
  Choice,   //!< one of `choices` (an enum, by index; a one-name list is a constant)
};

//! One value of the cell file.
struct CellField {
  std::string_view pointer;  //!< JSON pointer; "*" stands for a list index ("/output/place_points/*/x")
  std::string_view label;    //!< name a user knows, e.g. "F (level max velocity)"
  std::string_view unit;     //!< e.g. "mm/s"; empty for unit-less values
  FieldKind kind{FieldKind::Number};  //!< what the value is
  Range range;               //!< allowed values (Number, Integer) or length (Text); rules across
                             //!< members are in Cell::validate()
  std::span<const std::string_view> choices;  //!< names of a Choice, in enum order
  int since{1};              //!< format version that introduced the member
  //! Number / Integer / Choice (the enum's index) of list item `index` (0 outside lists).
  double (*get)(const Cell&, std::size_t index){nullptr};
  void (*set)(Cell&, std::size_t index, double value){nullptr};
  //! Text.
  std::string (*get_text)(const Cell&){nullptr};
  void (*set_text)(Cell&, std::string value){nullptr};
};

//! A member that holds fields: an object that may be null, or a list of objects.
struct CellGroup {
  enum class Kind {
    Optional,  //!< null or an object; null = absent (e.g. vertical limits = the level limits)
    List,      //!< an array of objects; its fields' pointers use "*" for the index
  };
  std::string_view pointer;  //!< "/heights/vertical_limits", "/output/place_points"
  std::string_view label;    //!< name a user knows
  Kind kind{Kind::Optional};  //!< optional object or list
  std::size_t min_items{0};  //!< List: fewest items
  std::size_t max_items{0};  //!< List: most items
  int since{1};              //!< format version that introduced the member
  //! Optional: 1 when present, 0 when absent; List: the number of items.
  std::size_t (*size)(const Cell&){nullptr};
  //! Optional: 0 makes it absent, 1 present (values then set by its fields); List: resizes.
  void (*resize)(Cell&, std::size_t){nullptr};
};

//! A pointer renamed by a format version (read: the old name is migrated to the new one).
struct CellRename {
  int version{0};                //!< the version that introduced the new name
  std::string_view old_pointer;  //!< e.g. "/heights/lift_height"
  std::string_view new_pointer;  //!< e.g. "/heights/up_height"
};

//! Every field, in file order.
[[nodiscard]] std::span<const CellField> cell_fields() noexcept;
//! The optional objects and lists.
[[nodiscard]] std::span<const CellGroup> cell_groups() noexcept;
//! Renames between versions, oldest first.
[[nodiscard]] std::span<const CellRename> cell_renames() noexcept;

//! The field at a concrete pointer ("/output/place_points/3/x" is row ".../*/x" with index 3);
//! nullptr if no field has that pointer. `index` receives the list index (0 outside lists).
[[nodiscard]] const CellField* find_cell_field(std::string_view pointer, std::size_t* index = nullptr) noexcept;
//! The group with that pointer, nullptr if none.
[[nodiscard]] const CellGroup* find_cell_group(std::string_view pointer) noexcept;

//! The field's pointer for list item `index` ("*" replaced).
[[nodiscard]] std::string field_pointer(const CellField& field, std::size_t index = 0);

//! Checks the field's value in `cell` against its range (Number, Integer, Text length).
[[nodiscard]] Validation check_field(const Cell& cell, const CellField& field, std::size_t index = 0);

//! A structured error about a field: "<pointer>: <label> must be <rule>, got <value>", where the
//! value is the field's present value in `cell`.
[[nodiscard]] Validation field_error(const Cell& cell, const CellField& field, std::size_t index,
                                     std::string rule);

}  // namespace pickline::cell
