// The link base: thread hopping of the public calls, the reconnect state machine with the
// core's ReconnectBackoff, and the statistics.
#include "LinkInterface.h"

#include <QMutexLocker>
#include <QPointer>
#include <QThread>
#include <algorithm>
#include <chrono>
#include <cmath>

namespace pickline::comms {

namespace {
std::atomic<ClockHook*> g_clockHook{nullptr};
std::atomic<QThread*> g_clockHookThread{nullptr};
}  // namespace

qint64 rawMonotonicNs() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(
             std::chrono::steady_clock::now().time_since_epoch())
      .count();
}

qint64 monotonicNs() {
  const qint64 t = rawMonotonicNs();
  ClockHook* hook = g_clockHook.load(std::memory_order_acquire);
  if (hook && QThread::currentThread() == g_clockHookThread.load(std::memory_order_acquire)) return hook->onRead(t);
  return t;
}

void setMonotonicClockHook(ClockHook* hook) {
  g_clockHookThread.store(hook ? QThread::currentThread() : nullptr, std::memory_order_release);
  g_clockHook.store(hook, std::memory_order_release);
}

QString toString(LinkState state) {
  switch (state) {
    case LinkState::Disconnected:
      return QStringLiteral("disconnected");
    case LinkState::Connecting:
      return QStringLiteral("connecting");
    case LinkState::Connected:
      return QStringLiteral("connected");
    case LinkState::WaitingToReconnect:
      return QStringLiteral("waiting");
    case LinkState::Failed:
      return QStringLiteral("failed");
  }
  return QStringLiteral("unknown");
}

void RoundTripWindow::add(double ms) {
  constexpr std::size_t kKeep = 512;
  if (m_samples.size() < kKeep) {
    m_samples.push_back(ms);
  } else {
    m_samples[m_next] = ms;
    m_next = (m_next + 1) % kKeep;
  }
  ++m_count;
  m_last = ms;
}

double RoundTripWindow::mean() const {
  if (m_samples.empty()) return 0.0;
  double s = 0.0;
  for (double v : m_samples) s += v;
  return s / static_cast<double>(m_samples.size());
}

double RoundTripWindow::percentile(double q) const {
  if (m_samples.empty()) return 0.0;
  std::vector<double> v = m_samples;
  const auto rank =
      static_cast<std::size_t>(std::ceil(std::clamp(q, 0.0, 1.0) * static_cast<double>(v.size())));
  const std::size_t k = rank == 0 ? 0 : rank - 1;
  std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(k), v.end());
  return v[k];
}

LinkInterface::LinkInterface(QString name, link::ReconnectBackoff backoff, QObject* parent)
    : QObject(parent), m_name(std::move(name)), m_backoff(backoff), m_reconnectTimer(new QTimer(this)) {
  qRegisterMetaType<pickline::comms::LinkChunk>();
  qRegisterMetaType<pickline::comms::LinkState>();
  m_reconnectTimer->setSingleShot(true);
  m_reconnectTimer->setTimerType(Qt::PreciseTimer);  // a coarse timer may fire 5 % early
  connect(m_reconnectTimer, &QTimer::timeout, this, [this] {
    if (!m_wanted) return;
    setState(LinkState::Connecting);
    startAttempt();
  });
}

LinkInterface::~LinkInterface() = default;

LinkStatistics LinkInterface::statistics() const {
  QMutexLocker lock(&m_mutex);
  LinkStatistics s = m_stats;
  s.rttLastMs = m_rtt.last();
  s.rttMeanMs = m_rtt.mean();
  s.rttP95Ms = m_rtt.percentile(0.95);
  s.rttSamples = m_rtt.count();
  return s;
}

void LinkInterface::setRecorder(std::shared_ptr<LinkRecorder> recorder) {
  QMutexLocker lock(&m_mutex);
  m_recorder = std::move(recorder);
}

void LinkInterface::connectLink() {
  if (QThread::currentThread() != thread()) {
    QMetaObject::invokeMethod(
        this, [this] { doConnect(); }, Qt::QueuedConnection);
    return;
  }
  doConnect();
}

void LinkInterface::disconnectLink() {
  if (QThread::currentThread() != thread()) {
    QMetaObject::invokeMethod(
        this, [this] { doDisconnect(); }, Qt::QueuedConnection);
    return;
  }
  doDisconnect();
}

void LinkInterface::writeBytes(const QByteArray& data) {
  if (QThread::currentThread() != thread()) {
    QMetaObject::invokeMethod(
        this, [this, data] { doWrite(data); }, Qt::QueuedConnection);
    return;
  }
  doWrite(data);
}

void LinkInterface::restartLink(const QString& reason) {
  if (QThread::currentThread() != thread()) {
    QMetaObject::invokeMethod(
        this, [this, reason] { restartLink(reason); }, Qt::QueuedConnection);
    return;
  }
  if (!m_wanted || state() != LinkState::Connected) return;
  closeTransport();
  connectionLost(reason);
}

void LinkInterface::noteMessagesReceived(quint64 count) {
  QMutexLocker lock(&m_mutex);
  m_stats.messagesReceived += count;
}

void LinkInterface::noteMessageSent() {
  QMutexLocker lock(&m_mutex);
  ++m_stats.messagesSent;
}

void LinkInterface::noteRoundTrip(double ms) {
  QMutexLocker lock(&m_mutex);
  m_rtt.add(ms);
}

void LinkInterface::doConnect() {
  if (m_wanted && (state() == LinkState::Connecting || state() == LinkState::Connected)) return;
  m_wanted = true;
  m_attempt = 0;
  m_reconnectTimer->stop();
  setState(LinkState::Connecting);
  startAttempt();
}

void LinkInterface::doDisconnect() {
  const bool wasConnected = state() == LinkState::Connected;
  m_wanted = false;
  m_reconnectTimer->stop();
  closeTransport();
  setState(LinkState::Disconnected);
  if (wasConnected) emitUp(false);
}

void LinkInterface::doWrite(const QByteArray& data) {
  QString why;
  bool ok = false;
  if (state() != LinkState::Connected) {
    why = QStringLiteral("%1: not connected (%2), %3 bytes not sent")
              .arg(m_name, toString(state()))
              .arg(data.size());
  } else {
    ok = transportWrite(data, &why);
  }
  std::shared_ptr<LinkRecorder> recorder;
  {
    QMutexLocker lock(&m_mutex);
    if (ok) {
      m_stats.bytesSent += static_cast<quint64>(data.size());
      recorder = m_recorder;
    } else {
      ++m_stats.writesRejected;
    }
  }
  if (ok && recorder) recorder->record(m_name, RecordDirection::Sent, data, monotonicNs());
  if (!ok) emit writeRejected(why, data.size());
}

void LinkInterface::setState(LinkState state) {
  if (m_state.exchange(state) != state) emit stateChanged(state);
}

void LinkInterface::countError() {
  QMutexLocker lock(&m_mutex);
  ++m_stats.errors;
}

void LinkInterface::reportError(const QString& message) {
  countError();
  emit errorOccurred(message);
}

void LinkInterface::attemptSucceeded() {
  m_attempt = 0;
  {
    QMutexLocker lock(&m_mutex);
    ++m_stats.connects;
  }
  setState(LinkState::Connected);
  emitUp(true);
}

void LinkInterface::connectionLost(const QString& reason) {
  const bool wasConnected = state() == LinkState::Connected;
  if (state() == LinkState::WaitingToReconnect || state() == LinkState::Disconnected ||
      state() == LinkState::Failed)
    return;  // already handled (a socket reports error and disconnect for one loss)
  if (wasConnected) emitUp(false);
  countError();
  emit errorOccurred(QStringLiteral("%1: %2").arg(m_name, reason));
  if (!m_wanted) {
    setState(LinkState::Disconnected);
    return;
  }
  if (m_backoff.exhausted(m_attempt)) {
    countError();
    emit errorOccurred(QStringLiteral("%1: gave up after %2 attempt(s)").arg(m_name).arg(m_attempt.load()));
    setState(LinkState::Failed);
    return;
  }
  const double delay = m_backoff.delay(m_attempt);
  ++m_attempt;
  {
    QMutexLocker lock(&m_mutex);
    ++m_stats.reconnectAttempts;
  }
  setState(LinkState::WaitingToReconnect);
  m_reconnectTimer->start(std::max(1, static_cast<int>(std::lround(delay * 1000.0))));
}

void LinkInterface::deliver(QByteArray data, qint64 requestNs) { deliverStamped(std::move(data), monotonicNs(), requestNs); }

void LinkInterface::replaySetState(LinkState state) { setState(state); }

void LinkInterface::deliverStamped(QByteArray data, qint64 receivedNs, qint64 requestNs) {
  LinkChunk chunk;
  chunk.receivedNs = receivedNs;
  chunk.requestNs = requestNs;
  chunk.sequence = ++m_sequence;
  std::shared_ptr<LinkRecorder> recorder;
  {
    QMutexLocker lock(&m_mutex);
    m_stats.bytesReceived += static_cast<quint64>(data.size());
    ++m_stats.chunksReceived;
    m_stats.lastReceivedNs = chunk.receivedNs;
    recorder = m_recorder;
  }
  if (recorder) recorder->record(m_name, RecordDirection::Received, data, chunk.receivedNs);
  chunk.data = std::move(data);
  emitChunk(chunk);
}

void LinkInterface::setSignalTap(QObject* context, SignalTap* tap) {
  m_tap.store(tap);
  m_tapContext.store(context);
}

void LinkInterface::emitChunk(const LinkChunk& chunk) {
  QObject* context = m_tapContext.load();
  SignalTap* tap = m_tap.load();
  if (!context || !tap) {
    emit bytesReceived(chunk);
    return;
  }
  QPointer<LinkInterface> self(this);
  QMetaObject::invokeMethod(
      context,
      [self, tap, chunk] {
        if (!self) return;
        tap->tapChunk(self, chunk);
        emit self->bytesReceived(chunk);
      },
      Qt::QueuedConnection);
}

void LinkInterface::emitUp(bool up) {
  QObject* context = m_tapContext.load();
  SignalTap* tap = m_tap.load();
  if (!context || !tap) {
    signalUp(up);
    return;
  }
  QPointer<LinkInterface> self(this);
  QMetaObject::invokeMethod(
      context,
      [self, tap, up] {
        if (!self) return;
        tap->tapSignal(self, up);
        self->signalUp(up);
      },
      Qt::QueuedConnection);
}

void LinkInterface::signalUp(bool up) {
  m_up = up;
  if (up)
    emit connected();
  else
    emit disconnected();
}

}  // namespace pickline::comms
