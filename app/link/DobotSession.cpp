// Dobot session: typed requests in, replies matched in order (the dashboard answers one by one,
// the motion port in queue order), round-trip times to the link statistics, feedback at 8 ms
// with mode and alarm tracking. A request that times out fails with every request behind it and
// the link is reopened, because a late reply could no longer be matched.
#include "DobotSession.h"

#include <QMetaObject>

namespace pickline::comms {

namespace {

// The command name of an echo "Name(...)" (the controller may change its case).
QString echoName(const std::string& echo) {
  const auto open = echo.find('(');
  return QString::fromStdString(echo.substr(0, open)).trimmed();
}

}  // namespace

DobotSession::DobotSession(LinkManager& manager, DobotSessionConfig config, QObject* parent)
    : QObject(parent),
      m_manager(&manager),
      m_config(std::move(config)),
      m_feedbackDecoder(m_config.feedback) {
  qRegisterMetaType<pickline::comms::DobotFeedbackSample>();
  qRegisterMetaType<pickline::link::DobotReply>();
  qRegisterMetaType<pickline::link::DobotCommand>();
  qRegisterMetaType<pickline::link::RobotCondition>();
  qRegisterMetaType<std::vector<pickline::link::DobotAlarm>>();
  auto make = [&](const char* what, quint16 port, int heartbeatMs) {
    TcpLinkConfig c;
    c.name = m_config.name + QLatin1Char('.') + QLatin1String(what);
    c.host = m_config.host;
    c.port = port;
    c.connectTimeoutMs = m_config.connectTimeoutMs;
    c.heartbeatTimeoutMs = heartbeatMs;
    c.backoff = m_config.backoff;
    return manager.createLink(c);
  };
  m_dashboard = make("dashboard", m_config.dashboardPort, 0);
  m_motion = make("motion", m_config.motionPort, 0);
  m_feedback = make("feedback", m_config.feedbackPort, m_config.feedbackTimeoutMs);
  m_dash.link = m_dashboard;
  m_dash.name = QStringLiteral("dashboard");
  m_move.link = m_motion;
  m_move.name = QStringLiteral("motion");
  for (Port* p : {&m_dash, &m_move}) {
    p->timer = new QTimer(this);
    p->timer->setSingleShot(true);
    connect(p->timer, &QTimer::timeout, this, [this, p] { onTimeout(*p); });
    connect(p->link, &LinkInterface::bytesReceived, this,
            [this, p](const LinkChunk& c) { onReplyBytes(*p, c); });
    connect(p->link, &LinkInterface::connected, this, [this, p] {
      p->decoder.reset();
      updateConnected();
    });
    connect(p->link, &LinkInterface::disconnected, this, [this, p] {
      failAll(*p, QStringLiteral("%1 connection lost").arg(p->name));
      updateConnected();
    });
  }
  connect(m_feedback, &LinkInterface::bytesReceived, this, &DobotSession::onFeedbackBytes);
  connect(m_feedback, &LinkInterface::connected, this, [this] {
    m_feedbackDecoder.reset();
    updateConnected();
  });
  connect(m_feedback, &LinkInterface::disconnected, this, &DobotSession::updateConnected);
}

DobotSession::~DobotSession() {
  // The session created its links: close and delete them with it (unless the manager went first).
  for (LinkInterface* l :
       {static_cast<LinkInterface*>(m_dashboard.data()), static_cast<LinkInterface*>(m_motion.data()),
        static_cast<LinkInterface*>(m_feedback.data())})
    if (m_manager && l) m_manager->destroyLink(l);
}

void DobotSession::connectSession() {
  for (auto* l : {m_dashboard.data(), m_motion.data(), m_feedback.data()})
    if (l) l->connectLink();
}

void DobotSession::disconnectSession() {
  for (auto* l : {m_dashboard.data(), m_motion.data(), m_feedback.data()})
    if (l) l->disconnectLink();
}

std::size_t DobotSession::pendingRequests() const { return m_dash.waiting.size() + m_dash.inFlight.size(); }

void DobotSession::updateConnected() {
  const bool up = m_dashboard && m_motion && m_feedback && m_dashboard->isUp() &&
                  m_motion->isUp() && m_feedback->isUp();
  if (up == m_allConnected) return;
  m_allConnected = up;
  emit connectionChanged(up);
}

quint64 DobotSession::send(const link::DobotCall& call) { return submit(call, false); }

quint64 DobotSession::enableRobot() {
  link::DobotCall c;
  c.command = link::DobotCommand::EnableRobot;
  return send(c);
}
quint64 DobotSession::disableRobot() {
  link::DobotCall c;
  c.command = link::DobotCommand::DisableRobot;
  return send(c);
}
quint64 DobotSession::clearError() {
  link::DobotCall c;
  c.command = link::DobotCommand::ClearError;
  return send(c);
}
quint64 DobotSession::resetRobot() {
  link::DobotCall c;
  c.command = link::DobotCommand::ResetRobot;
  return send(c);
}
quint64 DobotSession::emergencyStop() {
  link::DobotCall c;
  c.command = link::DobotCommand::EmergencyStop;
  return send(c);
}
quint64 DobotSession::setSpeedFactor(int ratio) {
  link::DobotCall c;
  c.command = link::DobotCommand::SpeedFactor;
  c.ratio = ratio;
  return send(c);
}
quint64 DobotSession::queueMove(link::DobotCommand kind, const link::CartesianPose& target,
                                const link::MotionOptions& options) {
  link::DobotCall c;
  c.command = kind;
  c.target = target;
  c.options = options;
  return send(c);
}
quint64 DobotSession::sync() {
  link::DobotCall c;
  c.command = link::DobotCommand::Sync;
  return send(c);
}

void DobotSession::failLater(quint64 id, link::DobotCommand command, int errorId, const QString& message) {
  QMetaObject::invokeMethod(
      this, [this, id, command, errorId, message] { emit requestFailed(id, command, errorId, message); },
      Qt::QueuedConnection);
}

quint64 DobotSession::submit(const link::DobotCall& call, bool internal) {
  const quint64 id = ++m_nextId;
  const auto check = link::check_call(call, m_config.rules);
  if (!check.ok()) {
    failLater(id, call.command, check.error_id, QString::fromStdString(check.message));
    return id;
  }
  const bool motion = link::command_port(call.command) == link::DobotPort::Motion;
  Port& port = motion ? m_move : m_dash;
  if (!port.link || !port.link->isUp()) {
    failLater(id, call.command, 0, QStringLiteral("%1 link is not connected").arg(port.name));
    return id;
  }
  Pending p;
  p.id = id;
  p.call = call;
  p.text = QByteArray::fromStdString(link::encode_request(link::encode_call(call, m_config.rules)));
  p.internal = internal;
  if (motion) {
    transmit(port, std::move(p));
    return id;
  }
  if (static_cast<int>(port.waiting.size()) >= m_config.maxQueuedRequests) {
    failLater(id, call.command, 0,
              QStringLiteral("dashboard queue full (%1 requests waiting)").arg(m_config.maxQueuedRequests));
    return id;
  }
  port.waiting.push_back(std::move(p));
  pump(port);
  return id;
}

void DobotSession::pump(Port& port) {
  if (!port.inFlight.empty() || port.waiting.empty()) return;
  Pending p = std::move(port.waiting.front());
  port.waiting.pop_front();
  transmit(port, std::move(p));
}

void DobotSession::transmit(Port& port, Pending p) {
  p.sentNs = monotonicNs();
  port.link->writeBytes(p.text);
  port.link->noteMessageSent();
  port.inFlight.push_back(std::move(p));
  if (port.inFlight.size() == 1) armTimer(port);
}

void DobotSession::armTimer(Port& port) {
  port.timer->stop();
  if (port.inFlight.empty()) return;
  const bool isSync = port.inFlight.front().call.command == link::DobotCommand::Sync;
  const int timeout = isSync ? m_config.syncTimeoutMs : m_config.requestTimeoutMs;
  if (timeout > 0) port.timer->start(timeout);
}

void DobotSession::onReplyBytes(Port& port, const LinkChunk& chunk) {
  link::DecodeBatch<link::DobotReply> batch;
  port.decoder.feed(std::string_view(chunk.data.constData(), static_cast<std::size_t>(chunk.data.size())),
                    batch);
  for (const auto& f : batch.faults)
    emit protocolFault(port.name, QString::fromStdString(f.reason + " [" + f.excerpt + "]"));
  if (port.link) port.link->noteMessagesReceived(batch.messages.size());
  for (const auto& reply : batch.messages) onReply(port, reply);
}

void DobotSession::onReply(Port& port, const link::DobotReply& reply) {
  if (port.inFlight.empty()) {
    emit protocolFault(port.name,
                       QStringLiteral("reply without a request: %1").arg(QString::fromStdString(reply.echo)));
    return;
  }
  Pending p = std::move(port.inFlight.front());
  port.inFlight.pop_front();
  const double rttMs = static_cast<double>(monotonicNs() - p.sentNs) * 1e-6;
  if (port.link) port.link->noteRoundTrip(rttMs);
  const QString expected =
      QString::fromUtf8(link::command_name(p.call.command).data(),
                        static_cast<qsizetype>(link::command_name(p.call.command).size()));
  if (echoName(reply.echo).compare(expected, Qt::CaseInsensitive) != 0)
    emit protocolFault(
        port.name,
        QStringLiteral("reply echoes %1 for %2").arg(QString::fromStdString(reply.echo), expected));
  armTimer(port);
  if (p.internal) onAlarmReply(reply);
  emit replyReceived(p.id, p.call.command, reply, rttMs);
  if (reply.error_id != 0) {
    emit requestFailed(p.id, p.call.command, reply.error_id,
                       QStringLiteral("%1 refused: error id %2 (%3)")
                           .arg(expected)
                           .arg(reply.error_id)
                           .arg(QString::fromStdString(link::describe_error_id(reply.error_id).text)));
  } else if (p.call.command == link::DobotCommand::Sync) {
    emit syncCompleted(p.id);
  }
  pump(port);
}

void DobotSession::onTimeout(Port& port) {
  if (port.inFlight.empty()) return;
  const auto& front = port.inFlight.front();
  const QString what = QString::fromUtf8(front.text);
  failAll(port, QStringLiteral("no reply to %1 within %2 ms")
                    .arg(what)
                    .arg(front.call.command == link::DobotCommand::Sync ? m_config.syncTimeoutMs
                                                                        : m_config.requestTimeoutMs));
  if (port.link) port.link->restartLink(QStringLiteral("reply timeout: reopening to resynchronise"));
}

void DobotSession::failAll(Port& port, const QString& why) {
  port.timer->stop();
  std::deque<Pending> all;
  for (auto& p : port.inFlight) all.push_back(std::move(p));
  for (auto& p : port.waiting) all.push_back(std::move(p));
  port.inFlight.clear();
  port.waiting.clear();
  for (const auto& p : all) {
    if (p.internal) {
      m_alarmQueryPending = false;
      if (m_mode == static_cast<std::int64_t>(link::RobotMode::Error)) {
        m_alarms = {link::DobotAlarm{link::AlarmSource::Controller,
                                     0,
                                     0,
                                     "alarm (RobotMode 9); GetErrorID failed: " + why.toStdString(),
                                     {}}};
        emit alarmsChanged(m_alarms);
      }
    }
    emit requestFailed(p.id, p.call.command, 0, why);
  }
}

void DobotSession::onFeedbackBytes(const LinkChunk& chunk) {
  std::vector<link::StreamFault> faults;
  quint64 before = m_feedbackCount;
  m_feedbackDecoder.feed_each(
      std::string_view(chunk.data.constData(), static_cast<std::size_t>(chunk.data.size())),
      [this, &chunk](const link::FeedbackPacket& p) { onPacket(p, chunk.receivedNs); }, faults);
  if (m_feedback) m_feedback->noteMessagesReceived(m_feedbackCount - before);
  for (const auto& f : faults)
    emit protocolFault(QStringLiteral("feedback"), QString::fromStdString(f.reason + " [" + f.excerpt + "]"));
}

void DobotSession::onPacket(const link::FeedbackPacket& packet, qint64 receivedNs) {
  m_last.packet = packet;
  m_last.state = link::to_robot_state(packet, m_config.rules.arm);
  m_last.receivedNs = receivedNs;
  m_last.sequence = ++m_feedbackCount;
  const std::int64_t mode = m_last.state.mode;
  if (mode != m_mode) {
    const std::int64_t old = m_mode;
    m_mode = mode;
    emit robotModeChanged(mode, m_last.state.condition);
    if (mode == static_cast<std::int64_t>(link::RobotMode::Error)) {
      if (m_config.queryAlarms) queryAlarms();
    } else if (old == static_cast<std::int64_t>(link::RobotMode::Error)) {
      m_alarms.clear();
      emit alarmsChanged(m_alarms);
    }
  }
  emit feedbackReceived(m_last);
}

void DobotSession::queryAlarms() {
  if (m_alarmQueryPending) return;
  link::DobotCall c;
  c.command = link::DobotCommand::GetErrorID;
  if (!m_dashboard || !m_dashboard->isUp()) {
    m_alarms = {link::DobotAlarm{link::AlarmSource::Controller,
                                 0,
                                 0,
                                 "alarm (RobotMode 9); GetErrorID not possible: dashboard not connected",
                                 {}}};
    emit alarmsChanged(m_alarms);
    return;
  }
  m_alarmQueryPending = true;
  submit(c, true);
}

void DobotSession::onAlarmReply(const link::DobotReply& reply) {
  m_alarmQueryPending = false;
  if (m_mode != static_cast<std::int64_t>(link::RobotMode::Error)) return;  // cleared meanwhile
  const auto ids = link::parse_error_id_reply(reply);
  if (!ids.ok()) {
    m_alarms = {
        link::DobotAlarm{link::AlarmSource::Controller, 0, 0, "alarm (RobotMode 9): " + ids.error, {}}};
  } else {
    m_alarms = m_alarmTable.describe_all(*ids.value);
    if (m_alarms.empty())
      m_alarms = {link::DobotAlarm{
          link::AlarmSource::Controller, 0, 0, "alarm (RobotMode 9) without an id in GetErrorID", {}}};
  }
  emit alarmsChanged(m_alarms);
}

}  // namespace pickline::comms
