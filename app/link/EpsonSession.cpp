// Epson session: one request in flight (the controller answers in order), a poll timer, the
// error text on a new error code, and the two roles of the codec.
#include "EpsonSession.h"

namespace pickline::comms {

EpsonSession::EpsonSession(LinkManager& manager, EpsonSessionConfig config, QObject* parent)
    : QObject(parent),
      m_manager(&manager),
      m_config(std::move(config)),
      m_pollTimer(new QTimer(this)),
      m_timeoutTimer(new QTimer(this)) {
  qRegisterMetaType<pickline::link::EpsonStatus>();
  qRegisterMetaType<pickline::link::EpsonReply>();
  TcpLinkConfig c;
  c.name = m_config.name;
  c.host = m_config.host;
  c.port = m_config.port;
  c.connectTimeoutMs = m_config.connectTimeoutMs;
  c.backoff = m_config.backoff;
  m_link = manager.createTcpLink(c);
  m_timeoutTimer->setSingleShot(true);
  connect(m_pollTimer, &QTimer::timeout, this, &EpsonSession::poll);
  connect(m_timeoutTimer, &QTimer::timeout, this, &EpsonSession::onTimeout);
  connect(m_link, &LinkInterface::bytesReceived, this, &EpsonSession::onBytes);
  connect(m_link, &LinkInterface::connected, this, &EpsonSession::onConnected);
  connect(m_link, &LinkInterface::disconnected, this, &EpsonSession::onDisconnected);
}

EpsonSession::~EpsonSession() {
  // The session created its links: close and delete them with it (unless the manager went first).
  for (LinkInterface* l : {static_cast<LinkInterface*>(m_link.data())})
    if (m_manager && l) m_manager->destroyLink(l);
}

void EpsonSession::connectSession() {
  if (m_link) m_link->connectLink();
}

void EpsonSession::disconnectSession() {
  if (m_link) m_link->disconnectLink();
}

void EpsonSession::onConnected() {
  m_lines.reset();
  m_loggedIn = false;
  link::EpsonRequest login{"Login", {}};
  if (!m_config.password.isEmpty()) login.params.push_back(m_config.password.toStdString());
  if (!enqueue(link::EpsonRole::Monitoring, login))
    emit loginFailed(0, QStringLiteral("the password cannot be sent (it holds a line break)"));
}

void EpsonSession::onDisconnected() {
  m_pollTimer->stop();
  m_timeoutTimer->stop();
  m_loggedIn = false;
  if (m_inFlight)
    emit commandFailed(QString::fromStdString(m_inFlight->request.command), 0,
                       QStringLiteral("connection lost"));
  for (const auto& p : m_waiting)
    emit commandFailed(QString::fromStdString(p.request.command), 0, QStringLiteral("connection lost"));
  m_inFlight.reset();
  m_waiting.clear();
}

bool EpsonSession::enqueue(link::EpsonRole role, link::EpsonRequest request) {
  const auto text = link::encode_request_as(role, request, m_config.terminator);
  if (!text) return false;  // the role may not send it: nothing leaves the session
  if (static_cast<int>(m_waiting.size()) >= m_config.maxQueuedRequests) return false;
  m_waiting.push_back(Pending{std::move(request), QByteArray::fromStdString(*text), 0});
  pump();
  return true;
}

bool EpsonSession::operatorAction(link::EpsonRequest request) {
  const QString cmd = QString::fromStdString(request.command);
  if (!m_config.allowOperatorActions) {
    emit actionRefused(cmd, QStringLiteral("this Epson session is a monitor (allowOperatorActions is off)"));
    return false;
  }
  if (!m_loggedIn) {
    emit actionRefused(cmd, QStringLiteral("not logged in"));
    return false;
  }
  if (!enqueue(link::EpsonRole::Operator, std::move(request))) {
    emit actionRefused(cmd, QStringLiteral("request queue full or request not encodable"));
    return false;
  }
  return true;
}

bool EpsonSession::start(int program) { return operatorAction({"Start", {std::to_string(program)}}); }
bool EpsonSession::stop() { return operatorAction({"Stop", {}}); }
bool EpsonSession::pause() { return operatorAction({"Pause", {}}); }
bool EpsonSession::continueRun() { return operatorAction({"Continue", {}}); }
bool EpsonSession::reset() { return operatorAction({"Reset", {}}); }
bool EpsonSession::setMotors(bool on, int robot) {
  return operatorAction({on ? "SetMotorsOn" : "SetMotorsOff", {std::to_string(robot)}});
}

void EpsonSession::pump() {
  if (m_inFlight || m_waiting.empty() || !m_link || !m_link->isUp()) return;
  Pending p = std::move(m_waiting.front());
  m_waiting.pop_front();
  p.sentNs = monotonicNs();
  m_link->writeBytes(p.text);
  m_link->noteMessageSent();
  m_inFlight = std::move(p);
  m_timeoutTimer->start(std::max(1, m_config.requestTimeoutMs));
}

void EpsonSession::poll() {
  if (!m_loggedIn || m_inFlight || !m_waiting.empty()) return;  // keep at most one poll outstanding
  ++m_polls;
  enqueue(link::EpsonRole::Monitoring, {"GetStatus", {}});
}

void EpsonSession::onBytes(const LinkChunk& chunk) {
  link::DecodeBatch<std::string> batch;
  m_lines.feed(std::string_view(chunk.data.constData(), static_cast<std::size_t>(chunk.data.size())), batch);
  for (const auto& f : batch.faults)
    emit commandFailed(QStringLiteral("?"), 0, QString::fromStdString("line dropped: " + f.reason));
  if (m_link) m_link->noteMessagesReceived(batch.messages.size());
  for (const auto& line : batch.messages) onLine(line);
}

void EpsonSession::onLine(const std::string& line) {
  const auto parsed = link::parse_reply_line(line);
  if (!parsed.ok()) {
    emit commandFailed(QStringLiteral("?"), 0, QString::fromStdString("unreadable reply: " + parsed.error));
    return;
  }
  const link::EpsonReply& reply = *parsed.value;
  if (!m_inFlight) {
    emit commandFailed(QString::fromStdString(reply.command), 0, QStringLiteral("reply without a request"));
    return;
  }
  Pending p = std::move(*m_inFlight);
  m_inFlight.reset();
  m_timeoutTimer->stop();
  if (m_link) m_link->noteRoundTrip(static_cast<double>(monotonicNs() - p.sentNs) * 1e-6);
  const QString cmd = QString::fromStdString(p.request.command);
  emit replyReceived(reply);
  if (QString::fromStdString(reply.command).compare(cmd, Qt::CaseInsensitive) != 0) {
    emit commandFailed(
        cmd, 0,
        QStringLiteral("reply to %1 while %2 was pending").arg(QString::fromStdString(reply.command), cmd));
  } else if (!reply.ok) {
    const QString text = QString::fromStdString(link::remote_error_text(reply.error_code));
    if (p.request.command == "Login") {
      emit loginFailed(reply.error_code, text);
    } else if (reply.error_code == 11 && p.request.command == "GetStatus") {
      // Not logged in (the controller forgot us): log in again.
      m_loggedIn = false;
      m_pollTimer->stop();
      onConnected();
    }
    emit commandFailed(cmd, reply.error_code, text);
  } else if (p.request.command == "Login") {
    m_loggedIn = true;
    emit loggedIn();
    m_pollTimer->start(std::max(1, m_config.pollPeriodMs));
    poll();
  } else if (p.request.command == "GetStatus") {
    const auto status = link::parse_status_reply(reply, m_config.flagOrder);
    if (!status.ok()) {
      emit commandFailed(cmd, 0, QString::fromStdString(status.error));
    } else {
      const bool changed = !m_hasStatus || *status.value != m_status;
      m_status = *status.value;
      m_hasStatus = true;
      if (changed) emit statusChanged(m_status);
      if (m_status.error_code != 0 && m_status.error_code != m_reportedError) {
        m_reportedError = m_status.error_code;
        enqueue(link::EpsonRole::Monitoring, {"GetErrMsg", {std::to_string(m_status.error_code)}});
      } else if (m_status.error_code == 0 && m_reportedError != 0) {
        m_reportedError = 0;
        m_errorText.clear();
        emit errorChanged(0, QString());
      }
    }
  } else if (p.request.command == "GetErrMsg") {
    const auto text = link::parse_error_message_reply(reply);
    m_errorText = text.ok() ? QString::fromStdString(*text.value) : QString::fromStdString(text.error);
    emit errorChanged(m_reportedError, m_errorText);
  }
  pump();
}

void EpsonSession::onTimeout() {
  if (!m_inFlight) return;
  const QString cmd = QString::fromStdString(m_inFlight->request.command);
  m_inFlight.reset();
  emit commandFailed(cmd, 0, QStringLiteral("no reply within %1 ms").arg(m_config.requestTimeoutMs));
  if (m_link) m_link->restartLink(QStringLiteral("Epson controller silent: reopening"));
}

}  // namespace pickline::comms
