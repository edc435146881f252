#pragma once
// `run --record FILE` and `replay FILE`: the recording of a closed-loop run and its
// deterministic replay (docs/recording.md). The recorder writes every link's traffic (received
// chunks as the loop's thread took them, sent bytes as the link wrote them), the links' states,
// the loop's timer fires and every clock read of the loop's thread; the replayer feeds the same
// sessions and the same closed loop from it: links are ReplayLinks, the clock returns the
// recorded reads, the timers fire where they fired. Same inputs in the same order: the same
// decisions, commands, accounting and summary.
#include <QHash>
#include <QObject>
#include <atomic>
#include <deque>
#include <mutex>
#include <nlohmann/json.hpp>
#include <string>
#include <thread>

#include "LinkTypes.h"
#include "closed_loop_run.hpp"
#include "pickline/record/recording.hpp"
#include "run_hooks.hpp"

namespace pickline::comms {
class ReplayLink;
}

namespace pickline::cellrun {

//! The run's settings as the recording's header stores them (hosts and ports are not needed).
[[nodiscard]] nlohmann::json runConfigJson(const RunConfig& config);
//! Settings back from a header; false with `error` naming the field.
[[nodiscard]] bool runConfigFromJson(const nlohmann::json& j, RunConfig& config, std::string* error);

//! A Stop record (`G`) with this bit in its value is an operator request of the Dashboard
//! (RunRequest in the low bits: 0x80 stop, 0x81 pause, 0x82 continue, 0x83 clear_error,
//! 0x84 reset_robot), not a signal (docs/recording.md).
inline constexpr std::uint8_t kRequestFlag = 0x80;

//! Start instants of a run: UTC and the monotonic clock at the same moment (history times).
struct RunAnchor {
  double utc{0.0};   //!< [s since 1970]
  double wall{0.0};  //!< monotonic clock [s]
};

class RunRecorder : public RunHooks, public comms::LinkRecorder, public comms::ClockHook, public comms::SignalTap {
 public:
  RunRecorder(std::string path, const RunConfig& config, RunAnchor anchor);
  ~RunRecorder() override;
  //! Creates the file and writes the header.
  bool open(std::string* error);

  void attach(comms::LinkManager& manager) override;
  void watchTimer(int id, QTimer& timer) override;
  int stopSignal(int live) override;
  void requests(std::vector<RunRequest>& taken) override;
  void finished(const RunOutcome& outcome) override;
  void record(const QString& linkName, comms::RecordDirection direction, const QByteArray& data, qint64 ns) override;
  qint64 onRead(qint64 real) override;
  void tapChunk(comms::LinkInterface* link, const comms::LinkChunk& chunk) override;
  void tapSignal(comms::LinkInterface* link, bool connected) override;

 private:
  QHash<comms::LinkInterface*, int> m_byLink;  // the loop's thread only
  int indexOf(const QString& name);
  // Every record but End goes through here; none after End (a link of the GUI may still write
  // when the run has finished: the End record is the file's last).
  void append(record::Record r) {
    std::lock_guard lock(m_endMutex);
    if (!m_ended) m_writer.append(r);
  }
  std::mutex m_endMutex;
  bool m_ended{false};  // guarded by m_endMutex
  std::string m_path;
  nlohmann::json m_header;
  record::RecordingWriter m_writer;
  std::mutex m_mutex;
  QHash<QString, int> m_index;
  QObject m_ctx;
  std::thread m_flusher;
  std::atomic<bool> m_stop{false};
  bool m_hooked{false};
};

//! What a replay saw that differs from the recording (0 everywhere: the same run).
struct ReplayCheck {
  quint64 records{0};        //!< records dispatched
  quint64 clockReads{0};     //!< recorded clock reads consumed
  quint64 clockMissing{0};   //!< the replay read the clock where the recording has none
  quint64 clockUnread{0};    //!< recorded reads the replay did not make
  quint64 writesCompared{0};  //!< commands compared with the recorded ones
  quint64 writesDiffer{0};    //!< of them, different bytes
  quint64 requests{0};        //!< recorded operator requests replayed (a Dashboard run's Pause, Stop, ...)
  quint64 liveStops{0};       //!< Stop requests of the replaying Dashboard (the replay then ends early)
  //! Where the first missing read happened: the record index and the types around it ("" if none).
  std::string firstMissing;
};

class RunReplayer : public RunHooks, public comms::ClockHook {
 public:
  RunReplayer(record::Recording recording, double speed);
  ~RunReplayer() override;
  void attach(comms::LinkManager& manager) override;
  [[nodiscard]] bool drivesLoop() const override { return true; }
  void drive(const std::function<void(int)>& fire) override;
  int stopSignal(int live) override;
  void requests(std::vector<RunRequest>& taken) override;
  void finished(const RunOutcome& outcome) override;
  qint64 onRead(qint64 real) override;
  [[nodiscard]] const ReplayCheck& check() const { return m_check; }

 private:
  void compare(int link);
  bool applyAsync(const record::Record& r);
  void drainAsync();
  record::Recording m_rec;
  double m_speed;
  std::size_t m_pos{0};
  std::vector<std::string> m_names;
  QHash<QString, comms::ReplayLink*> m_links;
  QHash<int, std::deque<std::string>> m_expected;
  QHash<int, std::deque<std::string>> m_actual;
  qint64 m_last{0};
  bool m_finished{false};
  bool m_hooked{false};
  ReplayCheck m_check;
};

}  // namespace pickline::cellrun

namespace pickline::cli {
using cellrun::ReplayCheck;
using cellrun::RunAnchor;
using cellrun::RunRecorder;
using cellrun::RunReplayer;
using cellrun::runConfigFromJson;
using cellrun::runConfigJson;
}  // namespace pickline::cli
