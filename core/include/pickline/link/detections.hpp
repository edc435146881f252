#pragma once
//! \file Camera detections over TCP, one line per workpiece, as smart cameras send them:
//!   `id,kind,x_mm,y_mm,angle_deg,encoder_count`
//! position of the workpiece's centre in the belt frame at the moment of exposure, its rotation,
//! and the conveyor encoder count latched at exposure. Lines end with LF, CR LF or CR; blank
//! lines and the header line `id,kind,x_mm,y_mm,angle_deg,encoder_count` are skipped. A
//! malformed line is counted and reported with its reason (never a crash); the stream goes on.
//! docs/link-protocols.md, "Detections", has the grammar and limits.

#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "pickline/link/codec_types.hpp"
#include "pickline/link/epson_remote.hpp"

namespace pickline::link {

//! Upper bound of one detection line [bytes].
inline constexpr std::size_t kDetectionMaxLine = 256;
//! Upper bound of the kind token [characters].
inline constexpr std::size_t kDetectionMaxKind = 32;
//! Largest |x|, |y| accepted [mm].
inline constexpr double kDetectionMaxCoordinate = 1.0e6;
//! Largest |angle| accepted [deg].
inline constexpr double kDetectionMaxAngleDeg = 1.0e6;

//! One detected workpiece.
struct Detection {
  std::uint64_t id{0};            //!< camera's workpiece id
  std::string kind;               //!< kind token, e.g. "white_round" ([A-Za-z0-9_.-], 1..32)
  double x{0.0};                  //!< centre x in the belt frame at exposure [mm]
  double y{0.0};                  //!< centre y in the belt frame at exposure [mm]
  double angle{0.0};              //!< rotation on the belt [rad] (degrees on the wire)
  std::int64_t encoder_count{0};  //!< encoder count latched at exposure (raw, as the encoder counts)
  bool operator==(const Detection&) const = default;
};

//! Why a line was rejected.
enum class DetectionError {
  TooLong,     //!< longer than kDetectionMaxLine
  FieldCount,  //!< not exactly 6 comma-separated fields
  BadId,       //!< id is not an unsigned 64-bit decimal
  BadKind,     //!< kind empty, too long, or with characters outside [A-Za-z0-9_.-]
  BadNumber,   //!< x_mm, y_mm or angle_deg is not a finite decimal number
  OutOfRange,  //!< a number beyond its bound (kDetectionMaxCoordinate, kDetectionMaxAngleDeg)
  BadEncoder,  //!< encoder_count is not a signed 64-bit decimal
};
//! Number of DetectionError values.
inline constexpr std::size_t kDetectionErrorCount = 7;
//! "too_long", "field_count", "bad_id", "bad_kind", "bad_number", "out_of_range", "bad_encoder".
[[nodiscard]] const char* to_string(DetectionError error) noexcept;

//! A rejected line.
struct DetectionFault {
  DetectionError error{DetectionError::FieldCount};  //!< why
  std::uint64_t line_number{0};  //!< 1-based line number in the stream (blank lines counted)
  std::string field;             //!< offending field name ("x_mm", ...), empty for TooLong / FieldCount
  std::string message;           //!< sentence naming the field, the rule and the value
  std::string excerpt;           //!< start of the line (printable)
  bool operator==(const DetectionFault&) const = default;
};

//! The header line that is skipped.
inline constexpr std::string_view kDetectionHeader = "id,kind,x_mm,y_mm,angle_deg,encoder_count";

//! Result of one line.
struct DetectionParse {
  std::optional<Detection> detection;   //!< the detection when the line is valid
  std::optional<DetectionFault> fault;  //!< why not (line_number 0: set by the stream decoder)
};
//! Parses one line without its terminator (blanks around fields are allowed).
[[nodiscard]] DetectionParse parse_detection_line(std::string_view line);
//! `id,kind,x,y,angle_deg,count\n` (camera / simulator side); numbers with at most 6 decimals.
[[nodiscard]] std::string format_detection_line(const Detection& detection);

//! Counters of a detection stream.
struct DetectionStats {
  std::uint64_t lines{0};                                      //!< non-blank lines seen (header included)
  std::uint64_t detections{0};                                 //!< valid detections
  std::uint64_t headers{0};                                    //!< header lines skipped
  std::uint64_t malformed{0};                                  //!< rejected lines
  std::array<std::uint64_t, kDetectionErrorCount> by_error{};  //!< rejected lines per DetectionError
  bool operator==(const DetectionStats&) const = default;
};

//! Splits a byte stream into detections.
class DetectionStreamDecoder {
 public:
  DetectionStreamDecoder();
  //! Consumes `bytes`: valid detections to `out`, rejected lines to `faults`.
  void feed(std::string_view bytes, std::vector<Detection>& out, std::vector<DetectionFault>& faults);
  [[nodiscard]] const DetectionStats& stats() const noexcept { return stats_; }
  [[nodiscard]] std::size_t pending() const noexcept { return pending_.size(); }
  //! Drops the unfinished line (a new connection) and keeps the counters and line numbers.
  void drop_pending() noexcept;
  void reset();

 private:
  void line(std::string_view text, std::vector<Detection>& out, std::vector<DetectionFault>& faults);
  std::string pending_;
  bool discarding_{false};
  bool last_was_cr_{false};
  std::uint64_t line_number_{0};
  DetectionStats stats_;
};

}  // namespace pickline::link
