#pragma once
//! \file What a Dobot controller's numbers mean: RobotMode (spec 3.8 and 4; 9 = alarm has
//! priority over every other mode), the reply ErrorID (spec 6), the GetErrorID alarm lists
//! (spec 3.47) and their texts. The mode and error tables are shipped as data
//! (resources/link/dobot_protocol_tables.json, compiled in); the controller and servo alarm
//! tables of Dobot's clients carry no license and are loaded from files the user supplies.

#include <array>
#include <map>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "pickline/link/codec_types.hpp"
#include "pickline/link/dobot_text.hpp"

namespace pickline::link {

//! RobotMode values (feedback offset 24 and the RobotMode() reply).
enum class RobotMode : int {
  Init = 1,       //!< ROBOT_MODE_INIT
  BrakeOpen = 2,  //!< ROBOT_MODE_BRAKE_OPEN
  Reserved = 3,   //!< reserved
  Disabled = 4,   //!< ROBOT_MODE_DISABLED (powered, not enabled)
  Enable = 5,     //!< ROBOT_MODE_ENABLE (enabled, idle)
  Backdrive = 6,  //!< ROBOT_MODE_BACKDRIVE (drag)
  Running = 7,    //!< ROBOT_MODE_RUNNING
  Recording = 8,  //!< ROBOT_MODE_RECORDING (drag recording)
  Error = 9,      //!< ROBOT_MODE_ERROR (alarm; wins over every other mode)
  Pause = 10,     //!< ROBOT_MODE_PAUSE
  Jog = 11,       //!< ROBOT_MODE_JOG
};

//! The robot's condition as the link layer and the UI use it.
enum class RobotCondition {
  Unknown,       //!< a mode value outside 1..11
  Initializing,  //!< 1, 2, 3
  Disabled,      //!< 4
  Idle,          //!< 5: enabled, queue empty
  Running,       //!< 7
  Paused,        //!< 10
  Manual,        //!< 6, 8, 11: drag, recording, jog (an operator has the arm)
  Alarm,         //!< 9
};

//! "unknown", "initializing", "disabled", "idle", "running", "paused", "manual", "alarm".
[[nodiscard]] const char* to_string(RobotCondition condition) noexcept;
//! Condition of a mode value.
[[nodiscard]] RobotCondition condition_of_mode(std::int64_t mode) noexcept;
//! "ROBOT_MODE_ENABLE" etc.; "UNKNOWN" outside 1..11.
[[nodiscard]] std::string robot_mode_name(std::int64_t mode);
//! "enabled, idle" etc.; "unknown mode N" outside 1..11.
[[nodiscard]] std::string robot_mode_text(std::int64_t mode);

//! Families of reply error ids.
enum class DobotErrorKind {
  Ok,              //!< 0
  Failed,          //!< -1: received but failed
  UnknownCommand,  //!< -10000
  ParameterCount,  //!< -20000
  ParameterType,   //!< -30000 - n: parameter n has the wrong type
  ParameterRange,  //!< -40000 - n: parameter n is out of range
  Other,           //!< anything else (controller specific)
};

//! What an error id means.
struct ErrorIdInfo {
  DobotErrorKind kind{DobotErrorKind::Ok};  //!< family
  int parameter{0};                         //!< n for ParameterType / ParameterRange (1-based)
  std::string text;                         //!< e.g. "parameter 2 is out of range"
};
[[nodiscard]] ErrorIdInfo describe_error_id(int error_id);
//! The id of a type error of parameter n (1-based): -30000 - n.
[[nodiscard]] constexpr int parameter_type_error(int n) noexcept { return -30000 - n; }
//! The id of a range error of parameter n (1-based): -40000 - n.
[[nodiscard]] constexpr int parameter_range_error(int n) noexcept { return -40000 - n; }
inline constexpr int kErrorUnknownCommand = -10000;  //!< command does not exist
inline constexpr int kErrorParameterCount = -20000;  //!< wrong number of parameters
inline constexpr int kErrorFailed = -1;              //!< received but failed

//! The alarm ids of a GetErrorID reply: `[[c1,c2,...],[s1...],[...],...]`, the controller's
//! list first, then one list per servo (joint 1 first).
struct DobotAlarmIds {
  std::vector<int> controller;           //!< controller and algorithm alarms (-2 collision, ...)
  std::vector<std::vector<int>> servos;  //!< per servo, at most 6 lists
  [[nodiscard]] bool any() const noexcept;
  bool operator==(const DobotAlarmIds&) const = default;
};
//! Parses the values text of a GetErrorID reply ("[[-2],[],[],[],[],[]]").
[[nodiscard]] Parsed<DobotAlarmIds> parse_alarm_ids(std::string_view values);
//! Parses a whole GetErrorID reply (fails when its error id is not 0).
[[nodiscard]] Parsed<DobotAlarmIds> parse_error_id_reply(const DobotReply& reply);
//! Server side: the values text for `ids` (always 1 + 6 lists, empty ones as []).
[[nodiscard]] std::string format_alarm_ids(const DobotAlarmIds& ids);

//! Where an alarm comes from.
enum class AlarmSource {
  Controller,  //!< the controller / algorithm list
  Servo,       //!< a servo drive
};

//! One alarm with its text.
struct DobotAlarm {
  AlarmSource source{AlarmSource::Controller};  //!< controller or servo
  int servo{0};                                 //!< servo (joint) number 1..6 for AlarmSource::Servo, else 0
  int id{0};                                    //!< alarm id
  std::string text;      //!< description ("Axis 1 dropped", or a fallback naming the id)
  std::string solution;  //!< suggested remedy, may be empty
  bool operator==(const DobotAlarm&) const = default;
};

//! Controller and servo alarm texts. Built-in: -2 and -3 (spec 3.47). More come from files in
//! the format of Dobot's alarm_controller.json / alarm_servo.json (a JSON array of
//! {"id", "level", "en": {"description", "cause", "solution"}, ...}).
class DobotAlarmTable {
 public:
  //! A table with only the built-in entries.
  DobotAlarmTable();
  //! Adds the entries of one file's text; returns an error sentence naming the entry, or "".
  //! `language` selects the member ("en", "zh_CN"); entries without it fall back to "en".
  [[nodiscard]] std::string load_json(AlarmSource source, std::string_view json_text,
                                      std::string_view language = "en");
  //! Number of entries for `source`.
  [[nodiscard]] std::size_t size(AlarmSource source) const noexcept;
  //! The alarm with its text; ids without an entry get "controller alarm N (no text in the loaded
  //! alarm tables)" or "... (no alarm text table loaded)".
  [[nodiscard]] DobotAlarm describe(AlarmSource source, int id, int servo = 0) const;
  //! Every alarm of a GetErrorID result, controller first.
  [[nodiscard]] std::vector<DobotAlarm> describe_all(const DobotAlarmIds& ids) const;

 private:
  struct Entry {
    std::string description;
    std::string solution;
  };
  std::map<int, Entry> controller_;
  std::map<int, Entry> servo_;
  bool controller_loaded_{false};
  bool servo_loaded_{false};
};

}  // namespace pickline::link
