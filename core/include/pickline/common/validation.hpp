#pragma once
//! \file Validation results shared by every core parameter struct.

#include <string>

namespace pickline {

//! Outcome of a `validate()` call. `ok()` is true when `field` is empty.
struct Validation {
  std::string field;    //!< Name of the offending field (as in the struct / CLI / JSON), empty if valid.
  std::string message;  //!< Full sentence naming the field and its allowed range, empty if valid.

  [[nodiscard]] bool ok() const noexcept { return field.empty(); }
  [[nodiscard]] static Validation valid() { return {}; }
  [[nodiscard]] static Validation invalid(std::string field_name, std::string text) {
    return {std::move(field_name), std::move(text)};
  }
};

//! `v` with `prefix` put before its field and its message (for nested structs: "level." + ...).
[[nodiscard]] Validation with_prefix(const char* prefix, Validation v);

//! Checks that `value` is finite and lies in [lo, hi] (bounds inclusive); `unit` is for the message.
//! Returns an invalid result with the message "<field> must be in [lo, hi] <unit>, got <value>".
[[nodiscard]] Validation check_range(const char* field, double value, double lo, double hi,
                                     const char* unit);

//! Like check_range but the lower bound is exclusive: value in (lo, hi].
[[nodiscard]] Validation check_range_open_low(const char* field, double value, double lo, double hi,
                                              const char* unit);

}  // namespace pickline
