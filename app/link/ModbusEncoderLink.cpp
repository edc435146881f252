// Modbus TCP polling of the encoder registers. Modbus is request/reply, so the link never has
// more than one read outstanding; a reply's chunk carries both times for the session's sample time.
#include "ModbusEncoderLink.h"

#include <QModbusDataUnit>
#include <QModbusReply>
#include <QVariant>

namespace pickline::comms {

ModbusEncoderLink::ModbusEncoderLink(ModbusLinkConfig config, QObject* parent)
    : LinkInterface(config.name, config.backoff, parent),
      m_config(std::move(config)),
      m_client(new QModbusTcpClient(this)),
      m_pollTimer(new QTimer(this)),
      m_connectTimer(new QTimer(this)) {
  m_pollTimer->setTimerType(Qt::PreciseTimer);
  m_connectTimer->setSingleShot(true);
  m_client->setTimeout(std::max(1, m_config.responseTimeoutMs));
  m_client->setNumberOfRetries(0);
  connect(m_client, &QModbusDevice::stateChanged, this, &ModbusEncoderLink::onStateChanged);
  connect(m_client, &QModbusDevice::errorOccurred, this, &ModbusEncoderLink::onErrorOccurred);
  connect(m_pollTimer, &QTimer::timeout, this, &ModbusEncoderLink::poll);
  connect(m_connectTimer, &QTimer::timeout, this, [this] {
    lose(QStringLiteral("%1:%2: connect timeout after %3 ms")
             .arg(m_config.host)
             .arg(m_config.port)
             .arg(m_config.connectTimeoutMs));
  });
}

ModbusEncoderLink::~ModbusEncoderLink() {
  m_closing = true;
  m_client->disconnectDevice();
}

void ModbusEncoderLink::startAttempt() {
  m_closing = true;
  m_client->disconnectDevice();
  m_closing = false;
  m_failures = 0;
  m_outstanding = false;
  m_client->setConnectionParameter(QModbusDevice::NetworkAddressParameter, m_config.host);
  m_client->setConnectionParameter(QModbusDevice::NetworkPortParameter, static_cast<int>(m_config.port));
  m_connectTimer->start(std::max(1, m_config.connectTimeoutMs));
  if (!m_client->connectDevice())
    lose(QStringLiteral("%1:%2: %3").arg(m_config.host).arg(m_config.port).arg(m_client->errorString()));
}

void ModbusEncoderLink::closeTransport() {
  m_pollTimer->stop();
  m_connectTimer->stop();
  m_closing = true;
  m_client->disconnectDevice();
  m_closing = false;
  m_outstanding = false;
}

bool ModbusEncoderLink::transportWrite(const QByteArray& /*data*/, QString* why) {
  *why = QStringLiteral("%1: the encoder link only reads registers").arg(m_config.name);
  return false;
}

void ModbusEncoderLink::onStateChanged(QModbusDevice::State s) {
  if (m_closing) return;
  if (s == QModbusDevice::ConnectedState) {
    m_connectTimer->stop();
    m_failures = 0;
    attemptSucceeded();
    m_pollTimer->start(std::max(1, m_config.pollPeriodMs));
    poll();
  } else if (s == QModbusDevice::UnconnectedState &&
             (state() == LinkState::Connected || state() == LinkState::Connecting)) {
    lose(QStringLiteral("%1:%2: connection closed").arg(m_config.host).arg(m_config.port));
  }
}

void ModbusEncoderLink::onErrorOccurred(QModbusDevice::Error error) {
  if (m_closing || error == QModbusDevice::NoError) return;
  if (error == QModbusDevice::ConnectionError)
    lose(QStringLiteral("%1:%2: %3").arg(m_config.host).arg(m_config.port).arg(m_client->errorString()));
}

void ModbusEncoderLink::lose(const QString& reason) {
  if (m_closing) return;
  m_pollTimer->stop();
  m_connectTimer->stop();
  m_closing = true;
  m_client->disconnectDevice();
  m_closing = false;
  m_outstanding = false;
  connectionLost(reason);
}

void ModbusEncoderLink::poll() {
  if (state() != LinkState::Connected || m_outstanding) return;
  const auto table = m_config.registers.table == link::RegisterTable::Holding
                         ? QModbusDataUnit::HoldingRegisters
                         : QModbusDataUnit::InputRegisters;
  const QModbusDataUnit unit(table, m_config.registers.address,
                             static_cast<quint16>(m_config.registers.register_count()));
  const qint64 requestNs = monotonicNs();
  QModbusReply* reply = m_client->sendReadRequest(unit, m_config.registers.unit_id);
  if (reply == nullptr) {
    lose(QStringLiteral("%1:%2: read request not sent: %3")
             .arg(m_config.host)
             .arg(m_config.port)
             .arg(m_client->errorString()));
    return;
  }
  noteMessageSent();
  m_outstanding = true;
  auto finish = [this, reply, requestNs] {
    reply->deleteLater();
    m_outstanding = false;
    if (m_closing || state() != LinkState::Connected) return;
    if (reply->error() != QModbusDevice::NoError) {
      ++m_failures;
      reportError(QStringLiteral("%1: poll failed (%2 in a row): %3")
                      .arg(name())
                      .arg(m_failures)
                      .arg(reply->errorString()));
      if (m_failures >= std::max(1, m_config.failuresBeforeReconnect))
        lose(QStringLiteral("%1 polls in a row failed: %2").arg(m_failures).arg(reply->errorString()));
      return;
    }
    m_failures = 0;
    const QModbusDataUnit result = reply->result();
    QByteArray bytes;
    bytes.reserve(static_cast<qsizetype>(result.valueCount()) * 2);
    for (qsizetype i = 0; i < result.valueCount(); ++i) {
      const quint16 v = result.value(i);
      bytes.append(static_cast<char>(v >> 8));
      bytes.append(static_cast<char>(v & 0xFF));
    }
    const qint64 replyNs = monotonicNs();
    noteRoundTrip(static_cast<double>(replyNs - requestNs) * 1e-6);
    noteMessagesReceived();
    ++m_answered;
    deliver(std::move(bytes), requestNs);
  };
  if (reply->isFinished())
    finish();
  else
    connect(reply, &QModbusReply::finished, this, finish);
}

}  // namespace pickline::comms
