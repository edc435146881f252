#pragma once
//! \file Validation results shared by every core parameter struct: one error vocabulary
//! (docs/errors.md).
//!
//! An error names its field one way:
//!   - `field`: the cell file's JSON pointer for a cell value ("/motion/max_velocity", also when
//!     the value came from a command-line flag), otherwise the member path of the struct that was
//!     validated ("limits.level.max_velocity", "stream.rate");
//!   - `label`: the name a user knows ("F (level max velocity)");
//!   - `unit`, `range`: the unit and the allowed range ("mm/s", "[1e-06, 1e+07]");
//!   - `value`: the value given, formatted faithfully (format_value: "-50", "1e-320", never "-0");
//!   - `option`: the command-line flag the value came from ("--vmax"), set with with_option().
//! The one-line `message` is built from these parts:
//!   "[<option> (<field>): | <field>: ]<label> must be <rule>, got <value>"
//! e.g. "--vmax (/motion/max_velocity): F (level max velocity) must be a finite number in
//! [1e-06, 1e+07] mm/s, got -50". Text echoed from the input is escaped (escape_text): a message
//! is always one line of bounded length.

#include <string>
#include <string_view>

namespace pickline {

//! How a field is named in messages: its identifier, the label a user knows, and its unit.
struct FieldName {
  std::string_view field;  //!< JSON pointer ("/motion/max_velocity") or member path ("distance")
  std::string_view label;  //!< e.g. "F (level max velocity)"; empty: the field alone names it
  std::string_view unit;   //!< e.g. "mm/s"; empty for unit-less values
};

//! An allowed interval of a number, each bound inclusive or exclusive.
struct Range {
  double lo{0.0};         //!< lower bound
  double hi{0.0};         //!< upper bound
  bool lo_open{false};    //!< true: lo itself is not allowed
  bool hi_open{false};    //!< true: hi itself is not allowed
  //! True when `value` is finite and inside the interval (false for NaN).
  [[nodiscard]] bool contains(double value) const noexcept;
  //! "[lo, hi]", "(lo, hi]", ... with the bounds formatted by {:g}.
  [[nodiscard]] std::string text() const;
};

//! Outcome of a `validate()` call. `ok()` is true when `field` is empty.
struct Validation {
  std::string field;    //!< The offending field (see the file comment), empty if valid.
  std::string message;  //!< One line naming the field, its allowed range and the value given.
  std::string label;    //!< Name a user knows, e.g. "F (level max velocity)"; may be empty.
  std::string unit;     //!< Unit of value and range, e.g. "mm/s"; may be empty.
  std::string range;    //!< Allowed range, e.g. "(0, 5000]"; empty when the rule is no interval.
  std::string value;    //!< The value given (format_value / escape_text); may be empty.
  std::string option;   //!< Command-line flag the value came from, e.g. "--vmax"; may be empty.
  std::string rule;     //!< The requirement after "must be" (empty for a free-text message).

  [[nodiscard]] bool ok() const noexcept { return field.empty(); }
  [[nodiscard]] static Validation valid() { return {}; }
  //! A free-text error: `text` is the whole message.
  [[nodiscard]] static Validation invalid(std::string field_name, std::string text) {
    Validation v;
    v.field = std::move(field_name);
    v.message = std::move(text);
    return v;
  }
  //! A structured error "<field>: <label> must be <rule>, got <value>" (message built from it).
  [[nodiscard]] static Validation invalid(const FieldName& name, std::string value_text, std::string rule_text,
                                          std::string range_text = {});
  //! Rebuilds `message` from the parts (no-op for a free-text error without a rule).
  void render();
};

//! `v` with `prefix` put before its field (and its message), for nested structs: "level." + ...
[[nodiscard]] Validation with_prefix(const char* prefix, Validation v);

//! `v` naming the command-line flag the value came from: "--vmax (/motion/max_velocity): ...".
//! A free-text message gets "<option>: " put in front.
[[nodiscard]] Validation with_option(Validation v, std::string_view option);

//! Checks that `value` is finite and inside `range`. The message names the field, its label,
//! the range with the unit and the value: "<field>: <label> must be a finite number in <range>
//! <unit>, got <value>".
[[nodiscard]] Validation check_range(const FieldName& name, double value, const Range& range);

//! Checks that `value` is finite and lies in [lo, hi] (bounds inclusive); `unit` is for the message.
//! Returns an invalid result with the message "<field> must be a finite number in [lo, hi] <unit>,
//! got <value>".
[[nodiscard]] Validation check_range(const char* field, double value, double lo, double hi, const char* unit);

//! Like check_range but the lower bound is exclusive: value in (lo, hi].
[[nodiscard]] Validation check_range_open_low(const char* field, double value, double lo, double hi,
                                              const char* unit);

//! A number as the user gave it: the shortest text that reads back to the same double ("-50",
//! "0.1", "1e-320"), "NaN", "inf", "-inf"; -0 is written "0".
[[nodiscard]] std::string format_value(double value);

//! Text from the input made safe for a one-line message: control characters escaped ("\n",
//! "\t", "\x01"), and cut after `max_chars` characters with "..." (default 80).
[[nodiscard]] std::string escape_text(std::string_view text, std::size_t max_chars = 80);

}  // namespace pickline
