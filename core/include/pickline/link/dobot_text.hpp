#pragma once
//! \file The text layer of the Dobot TCP/IP protocol (4-axis M1 Pro / MG400; spec
//! Dobot-Arm/TCP-IP-Protocol-4AXis README-EN.md, section 2), both directions:
//!   request  `Name(p1,p2,...)`               (client -> dashboard port 29999 / motion port 30003)
//!   reply    `ErrorID,{v1,...},Name(p1,...);` (controller -> client)
//! The command name is case-insensitive. A request ends at its closing parenthesis, a reply at
//! the ';' after the echoed request; braces {} and brackets [] may nest inside (parameter groups,
//! GetErrorID's lists). Whitespace, CR, LF and ';' between requests are skipped (clients differ).
//! Numbers are written in fixed notation with at most 6 decimals (never exponents).
//! Framing decisions and limits: docs/link-protocols.md, "Dobot".

#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "pickline/link/codec_types.hpp"

namespace pickline::link {

//! Default upper bound of one request (name and parameters) [bytes].
inline constexpr std::size_t kDobotMaxRequest = 1024;
//! Default upper bound of one reply [bytes] (GetErrorID lists can be long).
inline constexpr std::size_t kDobotMaxReply = 4096;

//! A request as text fields: the name and the parameters between the parentheses, split at the
//! top-level commas and trimmed (a group such as `{0,50,1,0}` or a keyword `SpeedL=50` is one
//! parameter). `text` is the request as received (for the echo), empty for a request built here.
struct DobotRequest {
  std::string name;                 //!< command name as written, e.g. "MovL"
  std::vector<std::string> params;  //!< parameters in order, e.g. {"-500", "100", "SpeedL=60"}
  std::string text;                 //!< the raw request text (decoder output only)
  bool operator==(const DobotRequest&) const = default;
};

//! A reply: the error id, the return values between the braces, and the echoed request.
struct DobotReply {
  int error_id{0};     //!< ErrorID: 0 = received; negative = error (see dobot_status.hpp)
  std::string values;  //!< text between the braces, e.g. "-473.0,-141.0,469.0,-180.0" ("" = {})
  std::string echo;    //!< the request as echoed by the controller, e.g. "GetPose()"
  bool operator==(const DobotReply&) const = default;
};

//! `Name(p1,p2)` for `request` (its text member is ignored).
[[nodiscard]] std::string encode_request(const DobotRequest& request);
//! `ErrorID,{values},echo;`.
[[nodiscard]] std::string encode_reply(const DobotReply& reply);

//! Parses one complete request text such as "MovL(1,2,3,4)" (no surrounding bytes).
[[nodiscard]] Parsed<DobotRequest> parse_request(std::string_view text);
//! Parses one complete reply text such as "0,{},EnableRobot();" (the ';' included).
[[nodiscard]] Parsed<DobotReply> parse_reply(std::string_view text);

//! Splits `text` at top-level commas (outside {}, [], ()), trimming blanks around each part.
//! "" gives an empty list. Unbalanced brackets give nullopt.
[[nodiscard]] std::optional<std::vector<std::string_view>> split_top_level(std::string_view text);

//! Formats a number as the protocol writes it: fixed notation, at most 6 decimals, trailing
//! zeros removed ("100", "-0.5", "0.000001"); non-finite values are written as "nan" (no
//! controller accepts them: callers validate first).
[[nodiscard]] std::string format_number(double value);
//! `values` formatted and joined with ','.
[[nodiscard]] std::string format_numbers(const std::vector<double>& values);

//! Parses a decimal number (optional sign, digits, optional fraction, optional exponent); the
//! whole text must be used. nullopt otherwise (also for "nan", "inf" and empty text).
[[nodiscard]] std::optional<double> parse_number(std::string_view text);
//! Parses a decimal integer (optional sign); the whole text must be used and fit an int.
[[nodiscard]] std::optional<int> parse_int(std::string_view text);

//! Splits a byte stream into requests (server side: the simulator's dashboard and motion ports).
class DobotRequestDecoder {
 public:
  //! `max_request` bounds one request [bytes]; at least 16.
  explicit DobotRequestDecoder(std::size_t max_request = kDobotMaxRequest);
  //! Consumes `bytes`: complete requests and faults are appended to `out`. A request longer than
  //! the bound, or one whose name is not a word, is dropped up to its ')' (or the next line end)
  //! with a fault whose excerpt shows its start.
  void feed(std::string_view bytes, DecodeBatch<DobotRequest>& out);
  //! Bytes held back waiting for the rest of a request [bytes] (always <= max_request).
  [[nodiscard]] std::size_t pending() const noexcept { return pending_.size(); }
  [[nodiscard]] const StreamStats& stats() const noexcept { return stats_; }
  //! Drops the pending bytes and the counters (a new connection).
  void reset();

 private:
  void fault(FaultKind kind, std::string reason, std::string_view dropped, DecodeBatch<DobotRequest>& out);
  std::size_t max_;
  std::string pending_;
  bool in_params_{false};   // '(' seen
  bool name_done_{false};   // blank after the name seen
  int depth_{0};            // {} [] nesting inside the parameters
  bool discarding_{false};  // inside an oversized or bad request: skip to ')' or line end
  FaultKind discard_kind_{FaultKind::Oversized};
  std::string discard_reason_;
  std::size_t discarded_{0};
  std::string discard_excerpt_;
  StreamStats stats_;
};

//! Splits a byte stream into replies (client side).
class DobotReplyDecoder {
 public:
  //! `max_reply` bounds one reply [bytes]; at least 16.
  explicit DobotReplyDecoder(std::size_t max_reply = kDobotMaxReply);
  //! Consumes `bytes`: complete replies and faults are appended to `out`. A reply that does not
  //! parse is dropped with a fault; one longer than the bound is dropped up to its ';'.
  void feed(std::string_view bytes, DecodeBatch<DobotReply>& out);
  [[nodiscard]] std::size_t pending() const noexcept { return pending_.size(); }
  [[nodiscard]] const StreamStats& stats() const noexcept { return stats_; }
  void reset();

 private:
  std::size_t max_;
  std::string pending_;
  int depth_{0};
  bool discarding_{false};
  std::size_t discarded_{0};
  std::string discard_excerpt_;
  StreamStats stats_;
};

}  // namespace pickline::link
