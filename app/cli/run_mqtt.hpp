#pragma once
// `run --mqtt HOST:PORT [--mqtt-prefix P] [--mqtt-client-id ID]` (issue 10 section 5): the run's
// state, counters and alarms on an MQTT broker (docs/mqtt.md). Like --history, a RunHooks that
// sees only the run's event lines and its end: everything published is derived from them.
#include <CLI/CLI.hpp>
#include <QTimer>
#include <deque>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "MqttPublisher.h"
#include "closed_loop_run.hpp"
#include "run_hooks.hpp"

namespace pickline::cli {

//! The --mqtt flags as typed (nullopt when absent).
struct MqttOptions {
  std::optional<std::string> broker;    //!< --mqtt HOST:PORT
  std::optional<std::string> prefix;    //!< --mqtt-prefix (default pickline/cell)
  std::optional<std::string> clientId;  //!< --mqtt-client-id (default pickline-HOST-PID)
};

//! Adds --mqtt, --mqtt-prefix and --mqtt-client-id to `cmd`.
void addMqttOptions(CLI::App* cmd, MqttOptions& options);

//! The checked settings (nullopt without --mqtt). Throws UsageError naming the flag, its rule and
//! the value: HOST:PORT (port 1..65535), a topic prefix of 1..200 bytes of levels separated by
//! '/', none empty, no '+', '#', control characters or leading '$'; a client id of 1..64
//! characters [A-Za-z0-9_.-]. --mqtt-prefix / --mqtt-client-id without --mqtt are errors.
[[nodiscard]] std::optional<plant::MqttConfig> mqttConfig(const MqttOptions& options);

//! The publisher of one run (docs/mqtt.md, "Topics").
class MqttHooks : public RunHooks {
 public:
  //! `timeScale`: the controller's clock runs this much faster than the wall clock (picks/min are
  //! per minute of the line's clock).
  MqttHooks(plant::MqttConfig config, std::string runId, std::string cell, double timeScale);
  ~MqttHooks() override;
  //! Starts the publisher (it connects in the background); false with `error` for settings that
  //! libmosquitto refuses. An unreachable broker is not an error: the publisher keeps trying.
  bool start(std::string* error);
  void event(const std::string& json, double wallS) override;
  void finished(const RunOutcome& outcome) override;

 private:
  struct Record {
    bool picked{false};
    bool detected{false};
    std::string cause;
  };
  struct ActiveAlarm {
    int id{0};
    std::string text;
    double raisedUtc{0.0};
  };
  [[nodiscard]] std::string stateJson(bool online, const std::string& reason) const;
  [[nodiscard]] std::string countersJson(double wallNow, bool final) const;
  [[nodiscard]] std::string activeAlarmsJson() const;
  void publishState();
  void publishCounters(double wallNow);
  void alarmEvent(const char* kind, const ActiveAlarm& a);
  [[nodiscard]] double picksPerMinute(double wallNow) const;

  plant::MqttPublisher m_publisher;
  const std::string m_runId;
  const std::string m_cell;
  const double m_k;
  QTimer m_heartbeat;  // counters at 1 Hz (picks/min over a sliding window changes with time)
  bool m_stopped{false};

  // state
  std::string m_line{"connecting"};
  double m_lineSinceUtc{0.0};
  bool m_robotLink{false}, m_encoderLink{false}, m_detectionsLink{false};
  std::optional<long long> m_mode;
  std::size_t m_epoch{0};
  std::string m_end;
  std::string m_lostReason;
  std::uint64_t m_stateSeq{0};

  // counters
  std::map<std::pair<std::uint64_t, std::uint64_t>, Record> m_records;  // (epoch, id)
  std::size_t m_picked{0}, m_detected{0};
  std::map<std::string, std::size_t> m_causes;
  std::deque<double> m_pickWall;  // wall time of each pick in the sliding window [s]
  double m_startedWall{-1.0};
  std::size_t m_refusals{0}, m_reconnects{0}, m_alarms{0};
  std::uint64_t m_countersSeq{0};

  // alarms
  std::vector<ActiveAlarm> m_active;
  std::uint64_t m_alarmSeq{0};
};

//! The hooks of the --mqtt flags for a live run (nullptr without --mqtt). Throws UsageError.
//! Call with a QCoreApplication in place.
[[nodiscard]] std::shared_ptr<RunHooks> makeMqttHooks(const MqttOptions& options, const RunConfig& config,
                                                      const std::string& cellName);

}  // namespace pickline::cli
