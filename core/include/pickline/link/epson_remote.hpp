#pragma once
//! \file Epson RC+ "Remote Ethernet" (Epson RC+ user's guide, Remote Ethernet chapter; Epson's
//! Apache-2.0 client Epson-Robots/node-red-contrib-epson-robot). ASCII lines ended by CR, LF or
//! CR LF:
//!   request  `$Cmd[,p1,...]`
//!   success  `#Cmd[,data,...]`
//!   error    `!Cmd,NN`       (NN = 10..99, texts in resources/link/epson_remote_errors.json)
//! `$GetStatus` answers `#GetStatus,<11 flag characters 0/1>,<4-digit error code>`. The flag
//! order is configurable (EpsonFlagOrder); the default follows Epson's client, which reads the
//! flags as a base-2 number with Ready as bit 0, i.e. the LAST character is Ready and the first is
//! Test (docs/link-protocols.md explains why we do not take the order "from the first: Ready").
//! A client in the Monitoring role can only produce Login, Logout and Get* requests.

#include <array>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "pickline/link/codec_types.hpp"

namespace pickline::link {

//! Default upper bound of one Remote Ethernet line [bytes].
inline constexpr std::size_t kEpsonMaxLine = 1024;

//! Line terminator written by the encoder (the decoder accepts all three).
enum class LineTerminator {
  CR,    //!< "\r"
  LF,    //!< "\n"
  CRLF,  //!< "\r\n" (the default)
};
//! "\r", "\n" or "\r\n".
[[nodiscard]] std::string_view terminator_text(LineTerminator terminator) noexcept;

//! A request `$Cmd,p1,p2`.
struct EpsonRequest {
  std::string command;              //!< e.g. "Login"
  std::vector<std::string> params;  //!< e.g. {"password"}
  bool operator==(const EpsonRequest&) const = default;
};

//! A reply: `#Cmd,fields...` (ok) or `!Cmd,NN` (error).
struct EpsonReply {
  bool ok{true};                    //!< '#' reply; false for '!'
  std::string command;              //!< command it answers
  std::vector<std::string> fields;  //!< data fields after the command (ok replies)
  int error_code{0};                //!< NN of an error reply, 0 for ok replies
  bool operator==(const EpsonReply&) const = default;
};

//! `$Cmd,p1,...` plus the terminator.
[[nodiscard]] std::string encode_request(const EpsonRequest& request,
                                         LineTerminator terminator = LineTerminator::CRLF);
//! `#Cmd,f1,...` or `!Cmd,NN` plus the terminator (server side).
[[nodiscard]] std::string encode_reply(const EpsonReply& reply,
                                       LineTerminator terminator = LineTerminator::CRLF);

//! Server side: a request from one line (no terminator). Errors carry the code the controller
//! answers with: 10 (no '$'), 12 (empty command name).
struct EpsonRequestParse {
  std::optional<EpsonRequest> request;  //!< the request when the line parses
  int error_code{0};                    //!< 10 or 12 when it does not
  std::string command;                  //!< best guess of the command for the '!' reply
};
[[nodiscard]] EpsonRequestParse parse_request_line(std::string_view line);
//! Client side: a reply from one line (no terminator).
[[nodiscard]] Parsed<EpsonReply> parse_reply_line(std::string_view line);

//! Splits a byte stream into lines at CR, LF or CR LF (empty lines are skipped). A line longer
//! than the bound is dropped up to its terminator with an Oversized fault.
class LineDecoder {
 public:
  explicit LineDecoder(std::size_t max_line = kEpsonMaxLine);
  void feed(std::string_view bytes, DecodeBatch<std::string>& out);
  [[nodiscard]] std::size_t pending() const noexcept { return pending_.size(); }
  [[nodiscard]] const StreamStats& stats() const noexcept { return stats_; }
  void reset();

 private:
  std::size_t max_;
  std::string pending_;
  bool discarding_{false};
  std::size_t discarded_{0};
  std::string discard_excerpt_;
  StreamStats stats_;
};

//! The commands of the Remote Ethernet command set Pickline knows by name.
enum class EpsonCommand {
  Login,
  Logout,
  Start,
  Stop,
  Pause,
  Continue,
  Reset,
  SetMotorsOn,
  SetMotorsOff,
  Home,
  GetIO,
  SetIO,
  GetStatus,
  GetErrMsg,
  GetCurRobot,
  SetCurRobot,
  Execute,
  Abort,
  GetVariable,
  SetVariable,
};
//! Canonical spelling, e.g. "SetMotorsOn".
[[nodiscard]] std::string_view command_name(EpsonCommand command) noexcept;
//! Command from its name (case-insensitive); nullopt if unknown.
[[nodiscard]] std::optional<EpsonCommand> epson_command_from_name(std::string_view name) noexcept;

//! Who may send what.
enum class EpsonRole {
  Monitoring,  //!< Login, Logout and Get* only: never motion, start, I/O or variable writes
  Operator,    //!< every command (explicit operator actions)
};
//! Whether `role` may send `command` (by name; unknown names are refused for Monitoring).
[[nodiscard]] bool permitted(EpsonRole role, std::string_view command) noexcept;
//! The request text for `role`, or nullopt when the role may not send it (nothing is produced).
[[nodiscard]] std::optional<std::string> encode_request_as(EpsonRole role, const EpsonRequest& request,
                                                           LineTerminator terminator = LineTerminator::CRLF);

//! Order of the 11 GetStatus flag characters.
enum class EpsonFlagOrder {
  TestFirst,   //!< Test Teach Auto Warning SError Safeguard EStop Error Paused Running Ready (default)
  ReadyFirst,  //!< Ready Running Paused Error EStop Safeguard SError Warning Auto Teach Test
};

//! The controller status of a GetStatus reply.
struct EpsonStatus {
  bool ready{false};      //!< controller ready
  bool running{false};    //!< a task is running
  bool paused{false};     //!< paused
  bool error{false};      //!< an error is pending
  bool estop{false};      //!< emergency stop
  bool safeguard{false};  //!< safeguard open
  bool serror{false};     //!< critical (system) error
  bool warning{false};    //!< warning
  bool auto_mode{false};  //!< AUTO mode
  bool teach{false};      //!< TEACH mode
  bool test{false};       //!< TEST mode
  int error_code{0};      //!< the 4-digit error code, 0 = none
  bool operator==(const EpsonStatus&) const = default;
};

//! The phase Epson's client derives from Ready / Running / Paused.
enum class EpsonPhase { Reset, Ready, Running, Paused, Unknown };
//! "reset", "ready", "running", "paused", "unknown".
[[nodiscard]] const char* to_string(EpsonPhase phase) noexcept;
[[nodiscard]] EpsonPhase phase_of(const EpsonStatus& status) noexcept;

//! Parses a `#GetStatus` reply: exactly 11 characters '0'/'1' and a 4-digit code.
[[nodiscard]] Parsed<EpsonStatus> parse_status_reply(const EpsonReply& reply,
                                                     EpsonFlagOrder order = EpsonFlagOrder::TestFirst);
//! Server side: the two data fields of a `#GetStatus` reply.
[[nodiscard]] std::vector<std::string> format_status_fields(const EpsonStatus& status,
                                                            EpsonFlagOrder order = EpsonFlagOrder::TestFirst);
//! Parses a `#GetErrMsg,<text>` reply: the text after the command (commas kept).
[[nodiscard]] Parsed<std::string> parse_error_message_reply(const EpsonReply& reply);

//! Text of a remote-command error code (10..99); "unknown remote command error NN" otherwise.
[[nodiscard]] std::string remote_error_text(int code);
//! The codes of the shipped table, ascending.
[[nodiscard]] std::vector<int> remote_error_codes();

}  // namespace pickline::link
