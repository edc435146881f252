#pragma once
// Simulator-only faults: `--fault SPEC` and the dashboard command `SimFault(SPEC)`
// (docs/robot-sim.md, section 8). Parsing only; SimServer applies them.
#include <string>
#include <string_view>
#include <vector>

namespace pickline::robotsim {

//! Which connections a drop / down fault hits.
enum class FaultTarget { Dashboard, Motion, Feedback, Epson, Encoder, Detections, All };
[[nodiscard]] const char* faultTargetName(FaultTarget target) noexcept;

struct FaultSpec {
  enum class Kind { Drop, Down, Stall, Refuse, Alarm, Estop, Pause, Latency, Split, Coalesce, Clear };
  Kind kind{Kind::Clear};
  FaultTarget target{FaultTarget::All};  //!< drop, down
  double seconds{0.0};   //!< drop: after; down, stall, refuse: duration (0 = until clear) [s, simulated]
  int id{-1};            //!< refuse: error id; alarm: alarm id
  int servo{0};          //!< alarm: 0 = controller list, 1..6 = servo
  double latencyMs{0.0}; //!< latency [ms, simulated]
  double jitterMs{0.0};  //!< jitter [ms, simulated]
  int count{1};          //!< split: max bytes per piece; coalesce: items per write
  std::string text;      //!< the spec as given (for the log)
};

//! Result of parsing: the spec, or the Dobot error id (-20000 count, -3000n type, -4000n range;
//! n counts the SimFault parameters, the kind being parameter 1) and a message.
struct FaultParse {
  FaultSpec spec;
  int errorId{0};
  std::string message;
  [[nodiscard]] bool ok() const noexcept { return errorId == 0; }
};

//! Parses the parameters of SimFault(...) (already split at the commas, trimmed).
[[nodiscard]] FaultParse parseFault(const std::vector<std::string>& params);
//! Parses a --fault value "kind,p1,p2".
[[nodiscard]] FaultParse parseFault(std::string_view text);

}  // namespace pickline::robotsim
