#pragma once
// The one number parser of pickline-cli: every numeric option value and every numeric CSV field
// goes through parse_real() / parse_unsigned(), so that every command accepts and refuses the
// same texts (README, "CLI contract", "Numbers").
//
// Accepted: plain decimal numbers, optional sign, optional fraction and exponent ("12", "-0.5",
// "+3", "1.5e3", ".5"). Refused, with a reason naming the value:
//   empty text, spaces or other characters around or inside the number, "nan", "inf",
//   hexadecimal ("0x10"), a leading zero ("010": octal in C, so ambiguous), a value beyond the
//   range of a double ("1e400") or too small to be represented normally ("1e-320"),
//   trailing characters ("5abc"), a line break inside. "-0" reads as 0.
// Integers (counts, seeds) are digits only: no sign, no fraction, no exponent, no leading zero.
#include <CLI/CLI.hpp>

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace pickline::cli {

//! A real number, or the reason why `text` is not one (a phrase such as "is empty").
struct RealParse {
  std::optional<double> value;  //!< the number (finite, normal or 0; -0 read as 0)
  std::string problem;          //!< why not, when value is empty
};

//! Strict decimal real number (see the file comment).
[[nodiscard]] RealParse parse_real(std::string_view text);

//! An unsigned integer, or the reason why `text` is not one.
struct UnsignedParse {
  std::optional<std::uint64_t> value;  //!< the number
  std::string problem;                 //!< why not, when value is empty
};

//! Strict decimal unsigned integer: digits only, no leading zero, at most 2^64 - 1.
[[nodiscard]] UnsignedParse parse_unsigned(std::string_view text);

//! `text` as it appears in a message: in single quotes, control characters escaped (\n, \t,
//! \xNN) so the one-line error stays one line, cut after 48 characters.
[[nodiscard]] std::string quote_value(std::string_view text);

//! A real option value; UsageError "<option>: <quoted text> <problem>" otherwise.
[[nodiscard]] double real_option(std::string_view option, std::string_view text);

//! A real option value in [lo, hi]; UsageError naming the option and the range otherwise.
[[nodiscard]] double real_option(std::string_view option, std::string_view text, double lo, double hi,
                                 std::string_view unit);

//! An integer option value in [lo, hi]; UsageError naming the option and the range otherwise.
[[nodiscard]] std::uint64_t integer_option(std::string_view option, std::string_view text, std::uint64_t lo,
                                           std::uint64_t hi);

//! A comma-separated list of reals ("400,450,500"; each as real_option), at most max_values.
[[nodiscard]] std::vector<double> real_list_option(std::string_view option, std::string_view text,
                                                   std::size_t max_values);

//! "X,Y" as two reals (each as real_option); UsageError naming the option otherwise.
struct XY {
  double x{0.0};
  double y{0.0};
};
[[nodiscard]] XY point_option(std::string_view option, std::string_view text);

//! A file or directory name option: "" when absent, the name when given; UsageError naming the
//! option when it was given empty ("--out ''" is a mistake, not a request for standard output).
[[nodiscard]] std::string path_option(std::string_view option, const std::optional<std::string>& text);

//! Registers `name VALUE` on `cmd`, keeping the text exactly as typed in `target` (nullopt when
//! the option is absent). Given twice, the option is a usage error. The text is converted by the
//! functions above, never by CLI11 (whose conversions accept octal, hex and empty values).
CLI::Option* add_text_option(CLI::App* cmd, const std::string& name, std::optional<std::string>& target,
                             const std::string& description);

}  // namespace pickline::cli
