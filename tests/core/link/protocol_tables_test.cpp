// The shipped tables (resources/link/*.json) are what the library answers: read the files here
// independently and compare; RobotMode conditions; error-id families; alarm tables in Dobot's
// file format (a sample written here, not Dobot's texts).
#include <gtest/gtest.h>

#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "pickline/link/dobot_status.hpp"
#include "pickline/link/epson_remote.hpp"

namespace pickline::link {
namespace {

nlohmann::json read_resource(const char* name) {
  std::ifstream in(std::string(PICKLINE_SOURCE_DIR) + "/resources/link/" + name);
  EXPECT_TRUE(in.good()) << name;
  std::stringstream ss;
  ss << in.rdbuf();
  return nlohmann::json::parse(ss.str());
}

TEST(ProtocolTables, EpsonTextsAreTheShippedFile) {
  const auto j = read_resource("epson_remote_errors.json");
  ASSERT_EQ(j.at("codes").size(), remote_error_codes().size());
  for (const auto& c : j.at("codes"))
    EXPECT_EQ(remote_error_text(c.at("code").get<int>()), c.at("text").get<std::string>());
}

TEST(ProtocolTables, DobotTextsAreTheShippedFile) {
  const auto j = read_resource("dobot_protocol_tables.json");
  for (const auto& m : j.at("robot_modes")) {
    EXPECT_EQ(robot_mode_name(m.at("mode").get<int>()), m.at("name").get<std::string>());
    EXPECT_EQ(robot_mode_text(m.at("mode").get<int>()), m.at("text").get<std::string>());
  }
  for (const auto& e : j.at("error_ids"))
    EXPECT_EQ(describe_error_id(e.at("id").get<int>()).text, e.at("text").get<std::string>());
  const DobotAlarmTable table;
  for (const auto& a : j.at("controller_alarms"))
    EXPECT_EQ(table.describe(AlarmSource::Controller, a.at("id").get<int>()).text,
              a.at("text").get<std::string>());
}

TEST(ProtocolTables, RobotModeConditions) {
  // Spec 4: 9 (alarm) wins; 5 enabled idle; 7 running; 10 paused; 6, 8, 11 an operator moves the arm.
  EXPECT_EQ(condition_of_mode(9), RobotCondition::Alarm);
  EXPECT_EQ(condition_of_mode(5), RobotCondition::Idle);
  EXPECT_EQ(condition_of_mode(7), RobotCondition::Running);
  EXPECT_EQ(condition_of_mode(10), RobotCondition::Paused);
  EXPECT_EQ(condition_of_mode(4), RobotCondition::Disabled);
  for (int m : {6, 8, 11}) EXPECT_EQ(condition_of_mode(m), RobotCondition::Manual);
  for (int m : {1, 2, 3}) EXPECT_EQ(condition_of_mode(m), RobotCondition::Initializing);
  EXPECT_EQ(condition_of_mode(0), RobotCondition::Unknown);
  EXPECT_EQ(condition_of_mode(12), RobotCondition::Unknown);
  EXPECT_EQ(robot_mode_text(42), "unknown mode 42");
}

TEST(ProtocolTables, ErrorIdFamilies) {
  const auto t = describe_error_id(-30003);
  EXPECT_EQ(t.kind, DobotErrorKind::ParameterType);
  EXPECT_EQ(t.parameter, 3);
  EXPECT_EQ(t.text, "parameter 3 has the wrong type");
  const auto r = describe_error_id(-40001);
  EXPECT_EQ(r.kind, DobotErrorKind::ParameterRange);
  EXPECT_EQ(r.parameter, 1);
  EXPECT_EQ(describe_error_id(-1).kind, DobotErrorKind::Failed);
  EXPECT_EQ(describe_error_id(0).kind, DobotErrorKind::Ok);
  EXPECT_EQ(describe_error_id(-20000).kind, DobotErrorKind::ParameterCount);
  EXPECT_EQ(describe_error_id(-7).kind, DobotErrorKind::Other);
  EXPECT_EQ(parameter_range_error(5), -40005);
  EXPECT_EQ(parameter_type_error(2), -30002);
}

TEST(DobotAlarmTable, LoadsTheDobotFileFormat) {
  DobotAlarmTable t;
  EXPECT_EQ(t.describe(AlarmSource::Controller, 17).text, "controller alarm 17 (no alarm text table loaded)");
  const std::string controller = R"([
    {"id": 17, "level": 5, "en": {"description": "Sample: no IK solution", "cause": "", "solution": "Pick another point"},
                          "zh_CN": {"description": "sample zh", "cause": "", "solution": ""}},
    {"id": 18, "level": 5, "en": {"description": "Sample: joint limit", "cause": "", "solution": ""}}
  ])";
  EXPECT_EQ(t.load_json(AlarmSource::Controller, controller), "");
  EXPECT_EQ(t.describe(AlarmSource::Controller, 17).text, "Sample: no IK solution");
  EXPECT_EQ(t.describe(AlarmSource::Controller, 17).solution, "Pick another point");
  EXPECT_EQ(t.describe(AlarmSource::Controller, -2).text, "collision detected");  // built-in kept
  EXPECT_EQ(t.describe(AlarmSource::Controller, 99).text,
            "controller alarm 99 (no text in the loaded alarm tables)");
  DobotAlarmTable zh;
  EXPECT_EQ(zh.load_json(AlarmSource::Controller, controller, "zh_CN"), "");
  EXPECT_EQ(zh.describe(AlarmSource::Controller, 17).text, "sample zh");
  EXPECT_EQ(zh.describe(AlarmSource::Controller, 18).text, "Sample: joint limit");  // falls back to en
  const auto all = t.describe_all(*parse_alarm_ids("[[17,-2],[],[8752]]").value);
  ASSERT_EQ(all.size(), 3u);
  EXPECT_EQ(all[2].source, AlarmSource::Servo);
  EXPECT_EQ(all[2].servo, 2);
  EXPECT_EQ(all[2].text, "servo 2 alarm 8752 (no alarm text table loaded)");
}

TEST(DobotAlarmTable, RejectsBadFilesWithTheEntry) {
  DobotAlarmTable t;
  EXPECT_NE(t.load_json(AlarmSource::Servo, "{").find("not valid JSON"), std::string::npos);
  EXPECT_NE(t.load_json(AlarmSource::Servo, "{}").find("array"), std::string::npos);
  EXPECT_NE(t.load_json(AlarmSource::Servo, R"([{"id": 1, "en": {}}])").find("entry [0]"), std::string::npos);
  EXPECT_NE(t.load_json(AlarmSource::Servo, R"([{"en": {"description": "x"}}])").find("integer \"id\""),
            std::string::npos);
  EXPECT_EQ(t.size(AlarmSource::Servo), 0u);
}

TEST(DobotAlarmIds, FormatParseRoundTrip) {
  DobotAlarmIds ids;
  ids.controller = {-2, 17};
  ids.servos = {{}, {8752, 9040}, {}, {}, {}, {1}};
  const std::string text = format_alarm_ids(ids);
  EXPECT_EQ(text, "[[-2,17],[],[8752,9040],[],[],[],[1]]");
  EXPECT_EQ(*parse_alarm_ids(text).value, ids);
  EXPECT_FALSE(parse_alarm_ids("[-2]").ok());
  EXPECT_FALSE(parse_alarm_ids("[[a]]").ok());
  EXPECT_FALSE(parse_alarm_ids("[[],[],[],[],[],[],[],[]]").ok());
  EXPECT_FALSE(parse_alarm_ids("").ok());
  EXPECT_FALSE(DobotAlarmIds{}.any());
}

}  // namespace
}  // namespace pickline::link
