#pragma once
// The protocol tables shipped in resources/link (compiled in by core/CMakeLists.txt), parsed
// once on first use.
#include <map>
#include <string>

namespace pickline::link::detail {

extern const char* const kDobotTablesJson;
extern const char* const kEpsonErrorsJson;

struct DobotTables {
  std::map<long long, std::string> mode_names;   // RobotMode value -> ROBOT_MODE_*
  std::map<long long, std::string> mode_texts;   // RobotMode value -> text
  std::map<int, std::string> error_ids;          // exact reply error ids
  std::map<int, std::string> families;           // base (-30000, -40000) -> text with {n}
  std::map<int, std::string> controller_alarms;  // built-in controller alarm texts
  bool loaded{false};
};

const DobotTables& dobot_tables();
const std::map<int, std::string>& epson_remote_errors();

}  // namespace pickline::link::detail
