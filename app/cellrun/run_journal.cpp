// Recording and deterministic replay of a closed-loop run (docs/recording.md).
//
// Why the clock reads are recorded: the loop decides with the wall clock (ClockSync maps it to the
// controller's clock, the sends are timed with it), so a replay that fed only the traffic would
// decide a few microseconds differently and drift. Recording every read of the loop's thread (and
// where the timers fired, and where each chunk and link signal was taken) makes the replay run
// the same code on the same inputs in the same order.
#include "run_journal.hpp"

#include <fmt/format.h>

#include <QCoreApplication>
#include <algorithm>
#include <chrono>
#include <cstdio>

#include "LinkManager.h"
#include "ReplayLink.h"
#include "pickline/cell/cell_json.hpp"
#include "pickline/sim/closed_loop.hpp"

namespace pickline::cellrun {

using record::Record;
using record::RecordType;

namespace {
std::string bytes(const QByteArray& b) { return std::string(b.constData(), static_cast<std::size_t>(b.size())); }
}  // namespace

nlohmann::json runConfigJson(const RunConfig& c) {
  nlohmann::json j;
  j["cell"] = nlohmann::json::parse(cell::to_json_text(c.cell));
  j["count"] = c.count;
  j["time_scale"] = c.timeScale;
  j["timeout_s"] = c.timeoutS;
  j["link_timeout_s"] = c.linkTimeoutS;
  j["lead_ms"] = c.leadMs;
  j["timing"] = c.timing == RunTiming::Queue ? "queue" : "send";
  j["vacuum_do"] = c.vacuumDo;
  j["held_di"] = c.heldDi;
  j["pick_arch"] = c.pickArch;
  j["place_arch"] = c.placeArch;
  j["counts_per_mm"] = c.countsPerMm;
  // The Dashboard's runs hold the line on an alarm (a decision the replay must make the same way).
  j["hold_on_alarm"] = c.holdOnAlarm;
  return j;
}

bool runConfigFromJson(const nlohmann::json& j, RunConfig& c, std::string* error) {
  try {
    const auto load = cell::parse_cell_json(j.at("cell").dump());
    if (!load.ok()) {
      if (error) *error = "header /run/cell: " + load.error.message;
      return false;
    }
    c.cell = load.cell;
    c.count = j.at("count").get<std::uint64_t>();
    c.timeScale = j.at("time_scale").get<double>();
    c.timeoutS = j.at("timeout_s").get<double>();
    c.linkTimeoutS = j.at("link_timeout_s").get<double>();
    c.leadMs = j.at("lead_ms").get<double>();
    c.timing = j.at("timing").get<std::string>() == "queue" ? RunTiming::Queue : RunTiming::Send;
    c.vacuumDo = j.at("vacuum_do").get<int>();
    c.heldDi = j.at("held_di").get<int>();
    c.pickArch = j.at("pick_arch").get<int>();
    c.placeArch = j.at("place_arch").get<int>();
    c.countsPerMm = j.at("counts_per_mm").get<double>();
    c.holdOnAlarm = j.value("hold_on_alarm", false);  // absent in the CLI's first recordings
  } catch (const std::exception& e) {
    if (error) *error = std::string("header /run: ") + e.what();
    return false;
  }
  return true;
}

// ---- recorder ---------------------------------------------------------------------------------

RunRecorder::RunRecorder(std::string path, const RunConfig& config, RunAnchor anchor) : m_path(std::move(path)) {
  m_header["format"] = "pickline-recording";
  m_header["version"] = 1;
  m_header["utc0"] = anchor.utc;
  m_header["wall0"] = anchor.wall;
  m_header["run"] = runConfigJson(config);
}

RunRecorder::~RunRecorder() {
  if (m_hooked) comms::setMonotonicClockHook(nullptr);
  m_stop = true;
  if (m_flusher.joinable()) m_flusher.join();
  m_writer.close();
}

bool RunRecorder::open(std::string* error) {
  std::string why;
  if (!m_writer.open(m_path, &why)) {
    if (error) *error = fmt::format("--record: cannot write '{}': {}", m_path, why);
    return false;
  }
  Record h;
  h.type = RecordType::Header;
  h.time_ns = comms::rawMonotonicNs();
  h.data = m_header.dump();
  m_writer.append(h);
  m_writer.flush();
  // Crash safety: what is older than 100 ms is in the file (write(2)); a kill loses at most that.
  m_flusher = std::thread([this] {
    while (!m_stop) {
      std::this_thread::sleep_for(std::chrono::milliseconds(100));
      m_writer.flush();
    }
  });
  return true;
}

int RunRecorder::indexOf(const QString& name) {
  std::lock_guard lock(m_mutex);
  return m_index.value(name, -1);
}

void RunRecorder::attach(comms::LinkManager& manager) {
  QObject::connect(&manager, &comms::LinkManager::linkAdded, &m_ctx, [this](comms::LinkInterface* l) {
    int index = 0;
    {
      std::lock_guard lock(m_mutex);
      index = static_cast<int>(m_index.size());
      m_index.insert(l->name(), index);
    }
    Record n;
    n.type = RecordType::LinkName;
    n.link = static_cast<std::uint16_t>(index);
    n.time_ns = comms::rawMonotonicNs();
    n.data = l->name().toStdString();
    append(n);
    m_byLink.insert(l, index);
    // Chunks and connected/disconnected reach the loop's thread through the tap: each is recorded
    // in the same posted call that emits it to the sessions.
    l->setSignalTap(&m_ctx, this);
    QObject::connect(
        l, &comms::LinkInterface::stateChanged, &m_ctx,
        [this, index](comms::LinkState s) {
          Record r;
          r.type = RecordType::State;
          r.link = static_cast<std::uint16_t>(index);
          r.time_ns = comms::rawMonotonicNs();
          r.value = static_cast<std::uint8_t>(s);
          append(r);
        },
        Qt::DirectConnection);  // on the link's thread, when the state changes
  });
  manager.setRecorder(std::shared_ptr<comms::LinkRecorder>(this, [](comms::LinkRecorder*) {}));
  comms::setMonotonicClockHook(this);
  m_hooked = true;
}

void RunRecorder::watchTimer(int id, QTimer& timer) {
  QObject::connect(&timer, &QTimer::timeout, &m_ctx, [this, id] {
    Record r;
    r.type = RecordType::Timer;
    r.time_ns = comms::rawMonotonicNs();
    r.value = static_cast<std::uint8_t>(id);
    append(r);
  });
}

void RunRecorder::tapChunk(comms::LinkInterface* link, const comms::LinkChunk& c) {
  Record r;
  r.type = RecordType::Received;
  r.link = static_cast<std::uint16_t>(m_byLink.value(link, 0));
  r.time_ns = c.receivedNs;
  r.request_ns = c.requestNs;
  r.sequence = c.sequence;
  r.data = bytes(c.data);
  append(r);
}

void RunRecorder::tapSignal(comms::LinkInterface* link, bool up) {
  Record r;
  r.type = RecordType::Signal;
  r.link = static_cast<std::uint16_t>(m_byLink.value(link, 0));
  r.time_ns = comms::rawMonotonicNs();
  r.value = up ? 1 : 0;
  append(r);
}

int RunRecorder::stopSignal(int live) {
  if (live != 0) {
    Record r;
    r.type = RecordType::Stop;
    r.time_ns = comms::rawMonotonicNs();
    r.value = static_cast<std::uint8_t>(live);
    append(r);
  }
  return live;
}

void RunRecorder::requests(std::vector<RunRequest>& taken) {
  // A Stop record whose value has the request flag: the operator's request, taken at this tick.
  for (const RunRequest q : taken) {
    Record r;
    r.type = RecordType::Stop;
    r.time_ns = comms::rawMonotonicNs();
    r.value = static_cast<std::uint8_t>(kRequestFlag | static_cast<std::uint8_t>(q));
    append(r);
  }
}

void RunRecorder::record(const QString& linkName, comms::RecordDirection direction, const QByteArray& data, qint64 ns) {
  // Received chunks are recorded where the loop's thread takes them (attach()).
  if (direction != comms::RecordDirection::Sent) return;
  const int index = indexOf(linkName);
  if (index < 0) return;
  Record r;
  r.type = RecordType::Sent;
  r.link = static_cast<std::uint16_t>(index);
  r.time_ns = ns;
  r.data = bytes(data);
  append(r);
}

qint64 RunRecorder::onRead(qint64 real) {
  Record r;
  r.type = RecordType::Clock;
  r.time_ns = real;
  append(r);
  return real;
}

void RunRecorder::finished(const RunOutcome& outcome) {
  if (m_hooked) comms::setMonotonicClockHook(nullptr);
  m_hooked = false;
  Record e;
  e.type = RecordType::End;
  e.time_ns = comms::rawMonotonicNs();
  e.value = static_cast<std::uint8_t>(outcome.exitCode);
  e.data = sim::run_summary_json(outcome.summary);
  {
    std::lock_guard lock(m_endMutex);
    m_writer.append(e);
    m_ended = true;
  }
  m_writer.flush();
}

// ---- replayer ---------------------------------------------------------------------------------

RunReplayer::RunReplayer(record::Recording recording, double speed) : m_rec(std::move(recording)), m_speed(speed) {
  m_names = m_rec.link_names();
}

RunReplayer::~RunReplayer() {
  if (m_hooked) comms::setMonotonicClockHook(nullptr);
}

void RunReplayer::attach(comms::LinkManager& manager) {
  manager.setLinkFactory([this](const QString& name) -> comms::LinkInterface* {
    auto* l = new comms::ReplayLink(name);
    m_links.insert(name, l);
    int index = -1;
    for (std::size_t i = 0; i < m_names.size(); ++i)
      if (m_names[i] == name.toStdString()) index = static_cast<int>(i);
    QObject::connect(l, &comms::ReplayLink::bytesWritten, l, [this, index](const QByteArray& data) {
      if (index < 0) return;
      m_actual[index].push_back(bytes(data));
      compare(index);
    });
    return l;
  });
  comms::setMonotonicClockHook(this);
  m_hooked = true;
}

void RunReplayer::compare(int link) {
  auto& a = m_actual[link];
  auto& e = m_expected[link];
  while (!a.empty() && !e.empty()) {
    ++m_check.writesCompared;
    if (a.front() != e.front()) ++m_check.writesDiffer;
    a.pop_front();
    e.pop_front();
  }
}

bool RunReplayer::applyAsync(const Record& r) {
  // Records written by the links' thread (or before the loop ran): they take effect where they
  // are in the file, also between two clock reads of one event.
  switch (r.type) {
    case RecordType::Sent:
      if (r.link < m_names.size()) {
        m_expected[r.link].push_back(r.data);
        compare(r.link);
      }
      return true;
    case RecordType::State:
      if (r.link < m_names.size())
        if (comms::ReplayLink* l = m_links.value(QString::fromStdString(m_names[r.link]), nullptr))
          l->replayState(static_cast<comms::LinkState>(r.value));
      return true;
    case RecordType::LinkName:
    case RecordType::Header:
      return true;
    default:
      return false;
  }
}

void RunReplayer::drainAsync() {
  while (m_pos < m_rec.records.size() && applyAsync(m_rec.records[m_pos])) ++m_pos;
}

qint64 RunReplayer::onRead(qint64 real) {
  (void)real;
  drainAsync();
  if (m_pos < m_rec.records.size() && m_rec.records[m_pos].type == RecordType::Clock) {
    m_last = m_rec.records[m_pos].time_ns;
    ++m_pos;
    ++m_check.clockReads;
  } else {
    if (m_check.clockMissing == 0) {
      // The record types around the position, for the one who has to find out why.
      std::string around;
      const std::size_t from = m_pos >= 8 ? m_pos - 8 : 0;
      for (std::size_t i = from; i < std::min(m_rec.records.size(), m_pos + 8); ++i) {
        if (i == m_pos) around += '|';
        around += static_cast<char>(m_rec.records[i].type);
      }
      m_check.firstMissing = "record " + std::to_string(m_pos) + " of " + std::to_string(m_rec.records.size()) +
                             " (types around it: " + around + ")";
    }
    ++m_check.clockMissing;
  }
  return m_last;
}

int RunReplayer::stopSignal(int live) {
  (void)live;
  drainAsync();
  if (m_pos < m_rec.records.size() && m_rec.records[m_pos].type == RecordType::Stop &&
      (m_rec.records[m_pos].value & kRequestFlag) == 0)
    return m_rec.records[m_pos++].value;
  return 0;
}

void RunReplayer::requests(std::vector<RunRequest>& taken) {
  // The recorded requests of this tick replace the live ones; a live Stop (the Dashboard's, during
  // a replay) still ends the replay: the only request a replay takes (docs/dashboard.md).
  const bool liveStop = std::find(taken.begin(), taken.end(), RunRequest::Stop) != taken.end();
  taken.clear();
  drainAsync();
  while (m_pos < m_rec.records.size() && m_rec.records[m_pos].type == RecordType::Stop &&
         (m_rec.records[m_pos].value & kRequestFlag) != 0) {
    const int q = m_rec.records[m_pos].value & ~kRequestFlag;
    ++m_pos;
    if (q <= static_cast<int>(RunRequest::ResetRobot)) taken.push_back(static_cast<RunRequest>(q));
    ++m_check.requests;
  }
  if (liveStop) {
    taken.push_back(RunRequest::Stop);
    ++m_check.liveStops;
  }
}

void RunReplayer::finished(const RunOutcome&) {
  m_finished = true;
  if (m_hooked) comms::setMonotonicClockHook(nullptr);
  m_hooked = false;
}

void RunReplayer::drive(const std::function<void(int)>& fire) {
  const auto& recs = m_rec.records;
  const qint64 wall0 = comms::rawMonotonicNs();
  qint64 rec0 = 0;
  bool anchored = false;
  while (m_pos < recs.size() && !m_finished) {
    const Record& r = recs[m_pos];
    if (applyAsync(r)) {
      ++m_pos;
      continue;
    }
    const bool event = r.type == RecordType::Received || r.type == RecordType::Signal || r.type == RecordType::Timer;
    if (!event) {
      if (r.type == RecordType::Clock) ++m_check.clockUnread;
      ++m_pos;
      continue;
    }
    // Pacing: the recorded instant t is due at wall0 + (t - rec0) / speed.
    if (!anchored) {
      rec0 = r.time_ns;
      anchored = true;
    }
    const auto due = wall0 + static_cast<qint64>(static_cast<double>(r.time_ns - rec0) / m_speed);
    const qint64 ahead = due - comms::rawMonotonicNs();
    if (ahead > 200'000) std::this_thread::sleep_for(std::chrono::nanoseconds(ahead));
    ++m_pos;  // before dispatching: what the loop does consumes the records that follow
    ++m_check.records;
    comms::ReplayLink* link = nullptr;
    if (r.type != RecordType::Timer && r.link < m_names.size())
      link = m_links.value(QString::fromStdString(m_names[r.link]), nullptr);
    switch (r.type) {
      case RecordType::Received:
        if (link)
          link->replayChunk(QByteArray(r.data.data(), static_cast<qsizetype>(r.data.size())), r.time_ns, r.request_ns);
        break;
      case RecordType::Signal:
        if (link) link->replaySignal(r.value != 0);
        break;
      case RecordType::Timer:
        fire(r.value);
        break;
      default:
        break;
    }
    // What the live loop had queued for itself (failures reported later) runs now.
    QCoreApplication::sendPostedEvents();
  }
  // The rest of the recorded commands, for the comparison.
  for (std::size_t i = m_pos; i < recs.size(); ++i)
    if (recs[i].type == RecordType::Sent) (void)applyAsync(recs[i]);
}

}  // namespace pickline::cellrun
