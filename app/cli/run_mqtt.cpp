// `run --mqtt`: the run's events -> retained state, paced counters and alarm events on an MQTT
// broker (docs/mqtt.md). The publisher (app/plant) has its own network thread; this side runs in
// the loop's thread and only hands texts over, so a slow or absent broker never delays the loop.
#include "run_mqtt.hpp"

#include <fmt/format.h>
#include <unistd.h>

#include <QUuid>
#include <algorithm>
#include <cctype>
#include <chrono>
#include <cstdio>
#include <nlohmann/json.hpp>

#include "LinkTypes.h"
#include "command_registry.hpp"
#include "option_values.hpp"
#include "pickline/link/dobot_status.hpp"
#include "pickline/sim/closed_loop.hpp"

namespace pickline::cli {

using nlohmann::ordered_json;

namespace {

constexpr double kWindowLineS = 60.0;  // picks/min: sliding window of the line's clock [s]

double utcNow() {
  return std::chrono::duration<double>(std::chrono::system_clock::now().time_since_epoch()).count();
}

// The loop's wall clock (the steady clock of the links; never the recorder's hooked reads).
double wallNow() { return static_cast<double>(comms::rawMonotonicNs()) * 1e-9; }

bool hostChar(char c) {
  return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '.' || c == '-' ||
         c == '_';
}

void parseBroker(const std::string& text, plant::MqttConfig& c) {
  const std::string rule = "expected HOST:PORT (a host name, IPv4 address or [IPv6] address, port 1..65535)";
  std::string host;
  std::string port;
  if (!text.empty() && text.front() == '[') {
    const auto close = text.find(']');
    if (close == std::string::npos || close + 1 >= text.size() || text[close + 1] != ':')
      throw UsageError{fmt::format("--mqtt: {}, got {}", rule, quote_value(text))};
    host = text.substr(1, close - 1);
    port = text.substr(close + 2);
    for (char ch : host)
      if (!(std::isxdigit(static_cast<unsigned char>(ch)) || ch == ':' || ch == '.'))
        throw UsageError{fmt::format("--mqtt: {} is not an IPv6 address; {}", quote_value(host), rule)};
  } else {
    const auto colon = text.rfind(':');
    if (colon == std::string::npos) throw UsageError{fmt::format("--mqtt: {}, got {}", rule, quote_value(text))};
    host = text.substr(0, colon);
    port = text.substr(colon + 1);
    for (char ch : host)
      if (!hostChar(ch))
        throw UsageError{fmt::format("--mqtt: host {} has a character outside [A-Za-z0-9.-_]; {}", quote_value(host), rule)};
  }
  if (host.empty() || host.size() > 253)
    throw UsageError{fmt::format("--mqtt: the host must have 1..253 characters; {}, got {}", rule, quote_value(text))};
  c.host = host;
  c.port = static_cast<int>(integer_option("--mqtt port", port, 1, 65535));
}

void checkPrefix(const std::string& p) {
  const std::string rule =
      "a topic prefix of 1..200 bytes: levels separated by '/', none empty, no '+', '#', control characters or "
      "leading '$'";
  auto bad = [&](const std::string& why) {
    throw UsageError{fmt::format("--mqtt-prefix: {} {}; {}", quote_value(p), why, rule)};
  };
  if (p.empty() || p.size() > 200) bad(fmt::format("has {} bytes", p.size()));
  if (p.front() == '$') bad("starts with '$' (the broker's own topics)");
  if (p.front() == '/' || p.back() == '/' || p.find("//") != std::string::npos) bad("has an empty level");
  for (char ch : p) {
    if (ch == '+' || ch == '#') bad(fmt::format("contains the wildcard '{}'", ch));
    if (static_cast<unsigned char>(ch) < 0x20 || ch == 0x7f) bad("contains a control character");
  }
}

void checkClientId(const std::string& id) {
  const std::string rule = "a client id of 1..64 characters [A-Za-z0-9_.-]";
  if (id.empty() || id.size() > 64)
    throw UsageError{fmt::format("--mqtt-client-id: {} has {} characters; {}", quote_value(id), id.size(), rule)};
  for (char ch : id)
    if (!hostChar(ch))
      throw UsageError{fmt::format("--mqtt-client-id: {} has a character outside [A-Za-z0-9_.-]; {}", quote_value(id), rule)};
}

std::string defaultClientId() {
  char name[256] = {};
  if (::gethostname(name, sizeof name - 1) != 0) name[0] = 0;
  std::string host;
  for (const char* c = name; *c && host.size() < 40; ++c) host += hostChar(*c) ? *c : '_';
  return fmt::format("pickline-{}-{}", host.empty() ? "host" : host, ::getpid());
}

}  // namespace

void addMqttOptions(CLI::App* cmd, MqttOptions& o) {
  add_text_option(cmd, "--mqtt", o.broker,
                  "publish state, counters and alarms to the MQTT broker HOST:PORT (docs/mqtt.md); an unreachable "
                  "broker does not stop the run");
  add_text_option(cmd, "--mqtt-prefix", o.prefix, "topic prefix of --mqtt (pickline/cell)");
  add_text_option(cmd, "--mqtt-client-id", o.clientId, "MQTT client id of --mqtt (pickline-HOST-PID)");
}

std::optional<plant::MqttConfig> mqttConfig(const MqttOptions& o) {
  if (!o.broker) {
    if (o.prefix) throw UsageError{"--mqtt-prefix: needs --mqtt HOST:PORT"};
    if (o.clientId) throw UsageError{"--mqtt-client-id: needs --mqtt HOST:PORT"};
    return std::nullopt;
  }
  plant::MqttConfig c;
  parseBroker(*o.broker, c);
  if (o.prefix) {
    checkPrefix(*o.prefix);
    c.prefix = *o.prefix;
  }
  if (o.clientId) {
    checkClientId(*o.clientId);
    c.clientId = *o.clientId;
  } else {
    c.clientId = defaultClientId();
  }
  return c;
}

// ---- MqttHooks ---------------------------------------------------------------------------------

MqttHooks::MqttHooks(plant::MqttConfig config, std::string runId, std::string cell, double timeScale)
    : m_publisher([&] {
        config.onStatus = [](const std::string& s) {
          std::fprintf(stderr, "mqtt: %s\n", s.c_str());
          std::fflush(stderr);
        };
        return config;
      }()),
      m_runId(std::move(runId)),
      m_cell(std::move(cell)),
      m_k(timeScale) {
  for (std::size_t i = 0; i < sim::kRunMissCauseCount; ++i)
    m_causes[std::string(sim::to_string(static_cast<sim::RunMissCause>(i)))] = 0;
  m_lineSinceUtc = utcNow();
}

MqttHooks::~MqttHooks() {
  if (!m_stopped) {
    m_stopped = true;
    (void)m_publisher.stop("state", stateJson(false, "the run was abandoned"), 1.0);
  }
}

bool MqttHooks::start(std::string* error) {
  if (!m_publisher.start(stateJson(false, "connection lost (last will)"), error)) return false;
  publishState();
  m_publisher.setRetained("alarms/active", activeAlarmsJson());
  publishCounters(wallNow());
  m_heartbeat.setInterval(1000);
  QObject::connect(&m_heartbeat, &QTimer::timeout, &m_heartbeat, [this] { publishCounters(wallNow()); });
  m_heartbeat.start();
  return true;
}

std::string MqttHooks::stateJson(bool online, const std::string& reason) const {
  ordered_json j;
  j["online"] = online;
  j["line"] = online ? m_line : std::string("offline");
  if (!online) j["reason"] = reason;
  j["since_utc"] = m_lineSinceUtc;
  j["links"] = {{"robot", m_robotLink}, {"encoder", m_encoderLink}, {"detections", m_detectionsLink}};
  if (m_mode) {
    j["robot_mode"] = *m_mode;
    j["robot_mode_name"] = link::robot_mode_name(*m_mode);
    j["robot_condition"] = link::to_string(link::condition_of_mode(*m_mode));
  } else {
    j["robot_mode"] = nullptr;
    j["robot_mode_name"] = nullptr;
    j["robot_condition"] = nullptr;
  }
  j["alarm_active"] = !m_active.empty();
  j["epoch"] = m_epoch;
  j["reconnects"] = m_reconnects;
  j["end"] = m_end.empty() ? ordered_json(nullptr) : ordered_json(m_end);
  if (!m_lostReason.empty() && m_line == "reconnecting") j["lost_reason"] = m_lostReason;
  j["run_id"] = m_runId;
  j["cell"] = m_cell;
  j["client_id"] = m_publisher.config().clientId;
  j["utc"] = utcNow();
  j["seq"] = m_stateSeq;
  return j.dump();
}

double MqttHooks::picksPerMinute(double now) const {
  if (m_startedWall < 0.0) return 0.0;
  const double window = kWindowLineS / m_k;  // wall seconds
  const double span = std::min(window, now - m_startedWall);
  if (!(span > 0.0)) return 0.0;
  std::size_t n = 0;
  for (double t : m_pickWall)
    if (t > now - window) ++n;
  return static_cast<double>(n) * 60.0 / (span * m_k);
}

std::string MqttHooks::countersJson(double now, bool final) const {
  ordered_json j;
  j["run_id"] = m_runId;
  j["generated"] = m_records.size();
  j["detected"] = m_detected;
  j["picked"] = m_picked;
  j["missed"] = m_records.size() - m_picked;
  ordered_json causes;
  for (std::size_t i = 0; i < sim::kRunMissCauseCount; ++i) {
    const std::string name(sim::to_string(static_cast<sim::RunMissCause>(i)));
    causes[name] = m_causes.at(name);
  }
  j["miss_causes"] = causes;
  j["picks_per_min"] = picksPerMinute(now);
  j["picks_per_min_window_s"] = kWindowLineS;
  j["refusals"] = m_refusals;
  j["reconnects"] = m_reconnects;
  j["alarms"] = m_alarms;
  j["final"] = final;
  j["utc"] = utcNow();
  j["seq"] = m_countersSeq;
  return j.dump();
}

std::string MqttHooks::activeAlarmsJson() const {
  ordered_json j;
  j["run_id"] = m_runId;
  ordered_json list = ordered_json::array();
  for (const ActiveAlarm& a : m_active) list.push_back({{"id", a.id}, {"text", a.text}, {"raised_utc", a.raisedUtc}});
  j["alarms"] = list;
  j["utc"] = utcNow();
  return j.dump();
}

void MqttHooks::publishState() {
  ++m_stateSeq;
  m_publisher.setRetained("state", stateJson(true, ""));
}

void MqttHooks::publishCounters(double now) {
  if (m_stopped) return;
  // Drop what left the window (the window only moves forward).
  const double window = kWindowLineS / m_k;
  while (!m_pickWall.empty() && m_pickWall.front() <= now - window) m_pickWall.pop_front();
  ++m_countersSeq;
  m_publisher.setPaced("counters", countersJson(now, false));
}

void MqttHooks::alarmEvent(const char* kind, const ActiveAlarm& a) {
  ordered_json j;
  j["run_id"] = m_runId;
  j["event"] = kind;
  j["id"] = a.id;
  j["text"] = a.text;
  j["raised_utc"] = a.raisedUtc;
  j["utc"] = utcNow();
  j["seq"] = ++m_alarmSeq;
  m_publisher.publishEvent("alarms/events", j.dump());
}

void MqttHooks::event(const std::string& text, double wallS) {
  if (m_stopped) return;
  const auto j = nlohmann::json::parse(text, nullptr, false);
  if (j.is_discarded() || !j.is_object()) return;
  auto setLine = [&](const std::string& line) {
    if (line != m_line) m_lineSinceUtc = utcNow();
    m_line = line;
  };
  if (j.contains("outcome")) {
    const std::pair<std::uint64_t, std::uint64_t> key{j.value("epoch", std::uint64_t{0}), j.value("id", std::uint64_t{0})};
    Record r;
    r.picked = j.value("outcome", "") == "picked";
    r.detected = j.value("detected", false);
    r.cause = j.contains("cause") && j["cause"].is_string() ? j["cause"].get<std::string>() : std::string("unfinished");
    if (!m_causes.count(r.cause)) r.cause = "unfinished";
    // A record reported again (decided later) replaces its first report.
    if (auto it = m_records.find(key); it != m_records.end()) {
      const Record& old = it->second;
      if (old.picked)
        --m_picked;
      else
        --m_causes[old.cause];
      if (old.detected) --m_detected;
    }
    const bool newPick = r.picked && !(m_records.count(key) && m_records[key].picked);
    m_records[key] = r;
    if (r.picked) ++m_picked;
    else ++m_causes[r.cause];
    if (r.detected) ++m_detected;
    if (newPick) m_pickWall.push_back(wallS);
    publishCounters(std::max(wallS, wallNow()));
    return;
  }
  const std::string ev = j.value("event", "");
  if (ev == "links") {
    m_robotLink = j.value("robot", false);
    m_encoderLink = j.value("encoder", false);
    m_detectionsLink = j.value("detections", false);
  } else if (ev == "started") {
    m_epoch = j.value("epoch", std::size_t{0});
    if (m_startedWall < 0.0) m_startedWall = wallS;
    setLine("running");
  } else if (ev == "link_lost") {
    m_lostReason = j.value("reason", "");
    setLine("reconnecting");
  } else if (ev == "reconnected") {
    m_reconnects = j.value("reconnects", m_reconnects);
    setLine("preparing");
  } else if (ev == "end") {
    m_end = j.value("end", "");
    setLine("stopped");
  } else if (ev == "refused") {
    ++m_refusals;
    publishCounters(std::max(wallS, wallNow()));
    return;
  } else if (ev == "robot_mode") {
    const long long mode = j.value("mode", 0LL);
    const bool wasAlarm = m_mode && *m_mode == static_cast<long long>(link::RobotMode::Error);
    m_mode = mode;
    if (wasAlarm && mode != static_cast<long long>(link::RobotMode::Error) && !m_active.empty()) {
      // The controller left its alarm mode: every active alarm was cleared.
      for (const ActiveAlarm& a : m_active) alarmEvent("cleared", a);
      m_active.clear();
      m_publisher.setRetained("alarms/active", activeAlarmsJson());
    }
    if (m_line != "stopped") {
      if (mode == static_cast<long long>(link::RobotMode::Error))
        setLine("alarm");
      else if (m_line == "alarm")
        setLine(m_robotLink ? "preparing" : "reconnecting");
    }
  } else if (ev == "alarm") {
    ++m_alarms;
    ActiveAlarm a;
    a.id = j.value("id", 0);
    a.text = j.value("text", "");
    a.raisedUtc = utcNow();
    const bool known = std::any_of(m_active.begin(), m_active.end(),
                                   [&](const ActiveAlarm& x) { return x.id == a.id && x.text == a.text; });
    if (!known) {
      m_active.push_back(a);
      alarmEvent("raised", a);
      m_publisher.setRetained("alarms/active", activeAlarmsJson());
    }
    if (m_line != "stopped") setLine("alarm");
    publishCounters(std::max(wallS, wallNow()));
  } else {
    return;  // commit, queue_dry, slip: not published
  }
  publishState();
}

void MqttHooks::finished(const RunOutcome& outcome) {
  if (m_stopped) return;
  m_heartbeat.stop();
  const double now = std::max(wallNow(), m_startedWall);
  ++m_countersSeq;
  m_publisher.setRetained("counters", countersJson(now, true));
  ordered_json s;
  s["run_id"] = m_runId;
  s["exit_code"] = outcome.exitCode;
  s["summary"] = ordered_json::parse(sim::run_summary_json(outcome.summary));
  m_publisher.setRetained("summary", s.dump());
  ++m_stateSeq;
  m_stopped = true;
  const bool acked = m_publisher.stop("state", stateJson(false, "the run ended: " + m_end), 3.0);
  if (!acked) {
    const auto st = m_publisher.statistics();
    std::fprintf(stderr, "warning: mqtt: the final state, counters and summary were not all acknowledged by %s:%d (%s)\n",
                 m_publisher.config().host.c_str(), m_publisher.config().port,
                 st.lastError.empty() ? "timeout" : st.lastError.c_str());
    std::fflush(stderr);
  }
}

std::shared_ptr<RunHooks> makeMqttHooks(const MqttOptions& o, const RunConfig& config, const std::string& cellName) {
  auto c = mqttConfig(o);
  if (!c) return nullptr;
  auto h = std::make_shared<MqttHooks>(std::move(*c), QUuid::createUuid().toString(QUuid::WithoutBraces).toStdString(),
                                       cellName, config.timeScale);
  std::string why;
  if (!h->start(&why)) throw UsageError{"--mqtt: " + why};
  return h;
}

}  // namespace pickline::cli
