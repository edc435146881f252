// RobotMode -> condition and texts, reply error ids -> texts, GetErrorID lists -> alarms.
// Tables: resources/link/dobot_protocol_tables.json (compiled in, see protocol_tables.hpp).
#include <fmt/format.h>

#include <nlohmann/json.hpp>

#include "pickline/link/dobot_status.hpp"
#include "protocol_tables.hpp"

namespace pickline::link {

const char* to_string(RobotCondition condition) noexcept {
  switch (condition) {
    case RobotCondition::Unknown:
      return "unknown";
    case RobotCondition::Initializing:
      return "initializing";
    case RobotCondition::Disabled:
      return "disabled";
    case RobotCondition::Idle:
      return "idle";
    case RobotCondition::Running:
      return "running";
    case RobotCondition::Paused:
      return "paused";
    case RobotCondition::Manual:
      return "manual";
    case RobotCondition::Alarm:
      return "alarm";
  }
  return "unknown";
}

RobotCondition condition_of_mode(std::int64_t mode) noexcept {
  switch (mode) {
    case 1:
    case 2:
    case 3:
      return RobotCondition::Initializing;
    case 4:
      return RobotCondition::Disabled;
    case 5:
      return RobotCondition::Idle;
    case 6:
    case 8:
    case 11:
      return RobotCondition::Manual;
    case 7:
      return RobotCondition::Running;
    case 9:
      return RobotCondition::Alarm;
    case 10:
      return RobotCondition::Paused;
    default:
      return RobotCondition::Unknown;
  }
}

std::string robot_mode_name(std::int64_t mode) {
  const auto& t = detail::dobot_tables();
  const auto it = t.mode_names.find(mode);
  return it == t.mode_names.end() ? std::string("UNKNOWN") : it->second;
}

std::string robot_mode_text(std::int64_t mode) {
  const auto& t = detail::dobot_tables();
  const auto it = t.mode_texts.find(mode);
  return it == t.mode_texts.end() ? fmt::format("unknown mode {}", mode) : it->second;
}

ErrorIdInfo describe_error_id(int error_id) {
  const auto& t = detail::dobot_tables();
  ErrorIdInfo info;
  if (const auto it = t.error_ids.find(error_id); it != t.error_ids.end()) {
    info.kind = error_id == 0        ? DobotErrorKind::Ok
                : error_id == -1     ? DobotErrorKind::Failed
                : error_id == -10000 ? DobotErrorKind::UnknownCommand
                : error_id == -20000 ? DobotErrorKind::ParameterCount
                                     : DobotErrorKind::Other;
    info.text = it->second;
    return info;
  }
  // -3000n and -4000n: n is the parameter number (1-based), spec section 6.
  for (const int base : {-30000, -40000}) {
    const int n = base - error_id;
    if (n >= 1 && n <= 9999) {
      info.kind = base == -30000 ? DobotErrorKind::ParameterType : DobotErrorKind::ParameterRange;
      info.parameter = n;
      const auto f = t.families.find(base);
      std::string text = f == t.families.end() ? std::string("parameter {n} error") : f->second;
      if (const auto pos = text.find("{n}"); pos != std::string::npos)
        text.replace(pos, 3, std::to_string(n));
      info.text = text;
      return info;
    }
  }
  info.kind = DobotErrorKind::Other;
  info.text = fmt::format("error id {} (not in the protocol's table)", error_id);
  return info;
}

bool DobotAlarmIds::any() const noexcept {
  if (!controller.empty()) return true;
  for (const auto& s : servos)
    if (!s.empty()) return true;
  return false;
}

Parsed<DobotAlarmIds> parse_alarm_ids(std::string_view values) {
  // Expected: [[ids],[ids],...]; ids are integers. Blanks are allowed anywhere.
  std::string compact;
  for (char c : values)
    if (c != ' ' && c != '\t' && c != '\r' && c != '\n') compact.push_back(c);
  if (compact.size() < 2 || compact.front() != '[' || compact.back() != ']')
    return Parsed<DobotAlarmIds>::failure(fmt::format(
        "GetErrorID values must be a list of lists [[...],...], got '{}'", printable_excerpt(values)));
  const auto outer = split_top_level(std::string_view(compact).substr(1, compact.size() - 2));
  if (!outer || outer->empty())
    return Parsed<DobotAlarmIds>::failure(fmt::format(
        "GetErrorID values must hold at least the controller list, got '{}'", printable_excerpt(values)));
  if (outer->size() > 7)
    return Parsed<DobotAlarmIds>::failure(
        fmt::format("GetErrorID values hold {} lists, at most 7 (controller + 6 servos)", outer->size()));
  DobotAlarmIds ids;
  for (std::size_t li = 0; li < outer->size(); ++li) {
    const std::string_view list = (*outer)[li];
    if (list.size() < 2 || list.front() != '[' || list.back() != ']')
      return Parsed<DobotAlarmIds>::failure(
          fmt::format("GetErrorID list {} must be [id,...], got '{}'", li + 1, printable_excerpt(list)));
    const auto items = split_top_level(list.substr(1, list.size() - 2));
    if (!items)
      return Parsed<DobotAlarmIds>::failure(fmt::format("GetErrorID list {} is unbalanced", li + 1));
    std::vector<int> v;
    for (auto item : *items) {
      const auto id = parse_int(item);
      if (!id)
        return Parsed<DobotAlarmIds>::failure(
            fmt::format("GetErrorID list {} holds '{}', not an integer id", li + 1, printable_excerpt(item)));
      v.push_back(*id);
    }
    if (li == 0)
      ids.controller = std::move(v);
    else
      ids.servos.push_back(std::move(v));
  }
  return Parsed<DobotAlarmIds>::success(std::move(ids));
}

Parsed<DobotAlarmIds> parse_error_id_reply(const DobotReply& reply) {
  if (reply.error_id != 0)
    return Parsed<DobotAlarmIds>::failure(fmt::format(
        "GetErrorID failed with error id {} ({})", reply.error_id, describe_error_id(reply.error_id).text));
  return parse_alarm_ids(reply.values);
}

std::string format_alarm_ids(const DobotAlarmIds& ids) {
  std::string out;
  auto list = [&out](const std::vector<int>& v) {
    out.push_back('[');
    for (std::size_t i = 0; i < v.size(); ++i) {
      if (i > 0) out.push_back(',');
      out.append(std::to_string(v[i]));
    }
    out.push_back(']');
  };
  out.push_back('[');
  list(ids.controller);
  for (std::size_t i = 0; i < 6; ++i) {
    out.push_back(',');
    list(i < ids.servos.size() ? ids.servos[i] : std::vector<int>{});
  }
  out.push_back(']');
  return out;
}

// ---------------------------------------------------------------- alarm texts

DobotAlarmTable::DobotAlarmTable() {
  for (const auto& [id, text] : detail::dobot_tables().controller_alarms) controller_[id] = Entry{text, {}};
}

std::string DobotAlarmTable::load_json(AlarmSource source, std::string_view json_text,
                                       std::string_view language) {
  const auto j = nlohmann::json::parse(json_text, nullptr, false);
  const char* what = source == AlarmSource::Controller ? "controller alarm table" : "servo alarm table";
  if (j.is_discarded()) return fmt::format("{} is not valid JSON", what);
  if (!j.is_array()) return fmt::format("{} must be a JSON array of entries, got {}", what, j.type_name());
  std::map<int, Entry> entries;
  for (std::size_t i = 0; i < j.size(); ++i) {
    const auto& e = j[i];
    if (!e.is_object() || !e.contains("id") || !e["id"].is_number_integer())
      return fmt::format("{} entry [{}] has no integer \"id\"", what, i);
    const auto* lang = e.contains(std::string(language)) ? &e[std::string(language)]
                                                         : (e.contains("en") ? &e["en"] : nullptr);
    if (lang == nullptr || !lang->is_object() || !lang->contains("description") ||
        !(*lang)["description"].is_string())
      return fmt::format("{} entry [{}] (id {}) has no \"{}\" or \"en\" object with a \"description\" string",
                         what, i, e["id"].dump(), language);
    Entry entry;
    entry.description = (*lang)["description"].get<std::string>();
    if (lang->contains("solution") && (*lang)["solution"].is_string())
      entry.solution = (*lang)["solution"].get<std::string>();
    entries[e["id"].get<int>()] = std::move(entry);
  }
  auto& target = source == AlarmSource::Controller ? controller_ : servo_;
  for (auto& [id, entry] : entries) target[id] = std::move(entry);
  (source == AlarmSource::Controller ? controller_loaded_ : servo_loaded_) = true;
  return {};
}

std::size_t DobotAlarmTable::size(AlarmSource source) const noexcept {
  return source == AlarmSource::Controller ? controller_.size() : servo_.size();
}

DobotAlarm DobotAlarmTable::describe(AlarmSource source, int id, int servo) const {
  DobotAlarm a;
  a.source = source;
  a.servo = source == AlarmSource::Servo ? servo : 0;
  a.id = id;
  const auto& table = source == AlarmSource::Controller ? controller_ : servo_;
  if (const auto it = table.find(id); it != table.end()) {
    a.text = it->second.description;
    a.solution = it->second.solution;
    return a;
  }
  const bool loaded = source == AlarmSource::Controller ? controller_loaded_ : servo_loaded_;
  const std::string who = source == AlarmSource::Controller ? std::string("controller alarm")
                                                            : fmt::format("servo {} alarm", servo);
  a.text = loaded ? fmt::format("{} {} (no text in the loaded alarm tables)", who, id)
                  : fmt::format("{} {} (no alarm text table loaded)", who, id);
  return a;
}

std::vector<DobotAlarm> DobotAlarmTable::describe_all(const DobotAlarmIds& ids) const {
  std::vector<DobotAlarm> out;
  for (int id : ids.controller) out.push_back(describe(AlarmSource::Controller, id));
  for (std::size_t s = 0; s < ids.servos.size(); ++s)
    for (int id : ids.servos[s]) out.push_back(describe(AlarmSource::Servo, id, static_cast<int>(s) + 1));
  return out;
}

}  // namespace pickline::link
