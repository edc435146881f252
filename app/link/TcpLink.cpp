// TCP transport. The socket's signals of one loss (error + disconnected) are folded into one
// connectionLost(); closing on purpose mutes them.
#include "TcpLink.h"

namespace pickline::comms {

TcpLink::TcpLink(TcpLinkConfig config, QObject* parent)
    : LinkInterface(config.name, config.backoff, parent),
      m_config(std::move(config)),
      m_socket(new QTcpSocket(this)),
      m_connectTimer(new QTimer(this)),
      m_heartbeatTimer(new QTimer(this)) {
  m_connectTimer->setSingleShot(true);
  m_heartbeatTimer->setSingleShot(true);
  connect(m_socket, &QTcpSocket::connected, this, &TcpLink::onConnected);
  connect(m_socket, &QTcpSocket::readyRead, this, &TcpLink::onReadyRead);
  connect(m_socket, &QTcpSocket::errorOccurred, this, &TcpLink::onSocketError);
  connect(m_socket, &QTcpSocket::disconnected, this, &TcpLink::onSocketDisconnected);
  connect(m_connectTimer, &QTimer::timeout, this, &TcpLink::onConnectTimeout);
  connect(m_heartbeatTimer, &QTimer::timeout, this, &TcpLink::onHeartbeatTimeout);
}

TcpLink::~TcpLink() {
  m_closing = true;
  m_socket->abort();
}

void TcpLink::startAttempt() {
  m_closing = true;
  m_socket->abort();
  m_closing = false;
  m_connectTimer->start(std::max(1, m_config.connectTimeoutMs));
  m_socket->connectToHost(m_config.host, m_config.port);
}

void TcpLink::closeTransport() {
  m_connectTimer->stop();
  m_heartbeatTimer->stop();
  m_closing = true;
  m_socket->abort();
  m_closing = false;
}

bool TcpLink::transportWrite(const QByteArray& data, QString* why) {
  const qint64 queued = m_socket->bytesToWrite();
  if (queued + data.size() > m_config.maxSendQueueBytes) {
    *why = QStringLiteral("%1: send queue full (%2 bytes waiting, bound %3), %4 bytes not sent")
               .arg(m_config.name)
               .arg(queued)
               .arg(m_config.maxSendQueueBytes)
               .arg(data.size());
    return false;
  }
  if (m_socket->write(data) != data.size()) {
    *why = QStringLiteral("%1: write failed: %2").arg(m_config.name, m_socket->errorString());
    return false;
  }
  return true;
}

void TcpLink::onConnected() {
  m_connectTimer->stop();
  if (m_config.lowDelay) m_socket->setSocketOption(QAbstractSocket::LowDelayOption, 1);
  if (m_config.heartbeatTimeoutMs > 0) m_heartbeatTimer->start(m_config.heartbeatTimeoutMs);
  attemptSucceeded();
}

void TcpLink::onReadyRead() {
  QByteArray data = m_socket->readAll();
  if (data.isEmpty()) return;
  if (m_config.heartbeatTimeoutMs > 0) m_heartbeatTimer->start(m_config.heartbeatTimeoutMs);
  deliver(std::move(data));
}

void TcpLink::lose(const QString& reason) {
  if (m_closing) return;
  m_connectTimer->stop();
  m_heartbeatTimer->stop();
  m_closing = true;
  m_socket->abort();
  m_closing = false;
  connectionLost(reason);
}

void TcpLink::onSocketError() {
  if (m_closing) return;
  lose(QStringLiteral("%1:%2: %3").arg(m_config.host).arg(m_config.port).arg(m_socket->errorString()));
}

void TcpLink::onSocketDisconnected() {
  if (m_closing) return;
  lose(QStringLiteral("%1:%2: connection closed by the peer").arg(m_config.host).arg(m_config.port));
}

void TcpLink::onConnectTimeout() {
  lose(QStringLiteral("%1:%2: connect timeout after %3 ms")
           .arg(m_config.host)
           .arg(m_config.port)
           .arg(m_config.connectTimeoutMs));
}

void TcpLink::onHeartbeatTimeout() {
  lose(QStringLiteral("%1:%2: heartbeat timeout: no data for %3 ms")
           .arg(m_config.host)
           .arg(m_config.port)
           .arg(m_config.heartbeatTimeoutMs));
}

}  // namespace pickline::comms
