// Replay links and the player (docs/recording.md, "Replay"). Pacing: a recorded instant t is due
// at wall time anchorWall + (t - anchorRec) / speed; play, seek and setSpeed re-anchor, so a
// speed change never jumps. Seek restores each link's recorded state at the target instant and
// makes the sessions resynchronise as after a reconnect (disconnected, then connected).
#include "ReplayLink.h"

#include <algorithm>
#include <limits>

namespace pickline::comms {

using record::Record;
using record::RecordType;

ReplayLink::ReplayLink(QString name, QObject* parent) : LinkInterface(std::move(name), link::ReconnectBackoff{}, parent) {}

void ReplayLink::replayChunk(const QByteArray& data, qint64 receivedNs, qint64 requestNs) {
  deliverStamped(data, receivedNs, requestNs);
}

void ReplayLink::replayState(LinkState state) { replaySetState(state); }

void ReplayLink::replaySignal(bool up) { signalUp(up); }

bool ReplayLink::transportWrite(const QByteArray& data, QString*) {
  m_written.append(data);
  emit bytesWritten(data);
  return true;
}

ReplayPlayer::ReplayPlayer(QObject* parent) : QObject(parent), m_wall([] { return rawMonotonicNs(); }) {
  qRegisterMetaType<pickline::comms::ReplayState>();
  m_timer.setTimerType(Qt::PreciseTimer);
  m_timer.setInterval(1);
  connect(&m_timer, &QTimer::timeout, this, &ReplayPlayer::pump);
}

ReplayPlayer::~ReplayPlayer() = default;

bool ReplayPlayer::open(const QString& path, QString* error) {
  record::Recording rec;
  std::string why;
  if (record::read_recording(path.toStdString(), rec, &why) != record::ReadStatus::Ok) {
    if (error) *error = QString::fromStdString(why);
    return false;
  }
  setRecording(std::move(rec));
  return true;
}

bool ReplayPlayer::isTraffic(const Record& r) const {
  return r.type == RecordType::Received || r.type == RecordType::State || r.type == RecordType::Signal;
}

void ReplayPlayer::setRecording(record::Recording recording) {
  m_recording = std::move(recording);
  m_names.clear();
  for (const std::string& n : m_recording.link_names()) m_names.push_back(QString::fromStdString(n));
  m_startNs = std::numeric_limits<qint64>::max();
  m_endNs = std::numeric_limits<qint64>::min();
  for (const Record& r : m_recording.records) {
    if (!isTraffic(r)) continue;
    m_startNs = std::min<qint64>(m_startNs, r.time_ns);
    m_endNs = std::max<qint64>(m_endNs, r.time_ns);
  }
  if (m_startNs > m_endNs) m_startNs = m_endNs = 0;
  m_next = 0;
  m_positionNs = m_startNs;
  m_dispatched = 0;
  m_state = ReplayState::Paused;
}

ReplayLink* ReplayPlayer::link(const QString& name) {
  if (auto it = m_links.find(name); it != m_links.end()) return it.value();
  auto owned = std::make_unique<ReplayLink>(name);
  ReplayLink* l = owned.get();
  m_owned.push_back(std::move(owned));
  m_links.insert(name, l);
  return l;
}

std::function<LinkInterface*(const QString&)> ReplayPlayer::linkFactory() {
  return [this](const QString& name) -> LinkInterface* {
    // The manager owns (and deletes) what its factory makes.
    auto* l = new ReplayLink(name);
    m_links.insert(name, l);
    return l;
  };
}

void ReplayPlayer::anchor() {
  m_anchorWall = m_wall();
  m_anchorRec = m_positionNs;
}

void ReplayPlayer::play() {
  if (m_state == ReplayState::Playing) return;
  if (m_next >= m_recording.records.size()) return;
  anchor();
  m_state = ReplayState::Playing;
  m_timer.start();
  emit stateChanged(m_state);
}

void ReplayPlayer::pause() {
  if (m_state != ReplayState::Playing) return;
  pump();
  m_timer.stop();
  m_state = ReplayState::Paused;
  emit stateChanged(m_state);
}

bool ReplayPlayer::setSpeed(double speed) {
  if (!(speed >= kMinSpeed && speed <= kMaxSpeed)) return false;
  if (m_state == ReplayState::Playing) {
    // Re-anchor at the current recorded instant so the change does not jump.
    const qint64 now = m_wall();
    m_positionNs = std::max(m_positionNs, m_anchorRec + static_cast<qint64>(static_cast<double>(now - m_anchorWall) * m_speed));
    m_anchorWall = now;
    m_anchorRec = m_positionNs;
  }
  m_speed = speed;
  return true;
}

void ReplayPlayer::dispatch(const Record& r) {
  if (r.link >= m_names.size()) return;
  ReplayLink* l = m_links.value(m_names[r.link], nullptr);
  if (!l) return;
  switch (r.type) {
    case RecordType::Received:
      l->replayChunk(QByteArray(r.data.data(), static_cast<qsizetype>(r.data.size())), r.time_ns, r.request_ns);
      break;
    case RecordType::State:
      l->replayState(static_cast<LinkState>(r.value));
      break;
    case RecordType::Signal:
      l->replaySignal(r.value != 0);
      break;
    default:
      break;
  }
}

void ReplayPlayer::pump() {
  if (m_state != ReplayState::Playing) return;
  const qint64 due = m_anchorRec + static_cast<qint64>(static_cast<double>(m_wall() - m_anchorWall) * m_speed);
  const auto& recs = m_recording.records;
  while (m_next < recs.size()) {
    const Record& r = recs[m_next];
    if (!isTraffic(r)) {
      ++m_next;
      continue;
    }
    if (r.time_ns > due) break;
    ++m_next;
    m_positionNs = std::max<qint64>(m_positionNs, r.time_ns);
    ++m_dispatched;
    dispatch(r);
  }
  emit positionChanged(m_positionNs);
  if (m_next >= recs.size()) {
    m_timer.stop();
    m_state = ReplayState::Finished;
    emit stateChanged(m_state);
    emit finished();
  }
}

void ReplayPlayer::seek(qint64 ns) {
  const auto& recs = m_recording.records;
  // Link states at `ns`: the last State record of each link before it.
  std::vector<int> state(m_names.size(), static_cast<int>(LinkState::Disconnected));
  std::size_t at = 0;
  for (; at < recs.size(); ++at) {
    const Record& r = recs[at];
    if (isTraffic(r) && r.time_ns >= ns) break;
    if (r.type == RecordType::State && r.link < state.size()) state[r.link] = r.value;
  }
  for (std::size_t i = 0; i < m_names.size(); ++i) {
    ReplayLink* l = m_links.value(m_names[i], nullptr);
    if (!l) continue;
    // Resync like a reconnect: drop, then take the recorded state at the target.
    if (l->isConnected()) {
      l->replayState(LinkState::Disconnected);
      l->replaySignal(false);
    }
    const auto s = static_cast<LinkState>(state[i]);
    l->replayState(s);
    if (s == LinkState::Connected) l->replaySignal(true);
  }
  m_next = at;
  m_positionNs = ns;
  m_dispatched = 0;
  if (m_state == ReplayState::Finished && m_next < recs.size()) m_state = ReplayState::Paused;
  anchor();
  emit positionChanged(m_positionNs);
}

}  // namespace pickline::comms
