#pragma once
//! \file The conveyor encoder's link: a Modbus TCP client (Qt SerialBus QModbusTcpClient) that
//! polls the count register(s) at a fixed period. Each reply is delivered as a chunk holding the
//! register values big-endian (2 bytes each, as on the Modbus wire) with the request and reply
//! times, so the EncoderSession decodes it like any other stream and a replay can reproduce it.
//! A failed poll counts as a missed heartbeat; `failuresBeforeReconnect` in a row drop the link.

#include <QModbusTcpClient>
#include <QTimer>

#include "LinkInterface.h"
#include "pickline/link/encoder.hpp"

namespace pickline::comms {

//! Settings of the encoder link.
struct ModbusLinkConfig {
  QString name{QStringLiteral("encoder")};    //!< link name
  QString host{QStringLiteral("127.0.0.1")};  //!< PLC address
  quint16 port{502};                          //!< Modbus TCP port
  link::EncoderRegisters registers;           //!< table, address, width, word order, unit id
  int pollPeriodMs{10};                       //!< period of the read requests [ms], > 0
  int responseTimeoutMs{200};                 //!< a poll without reply fails after this [ms]
  int failuresBeforeReconnect{3};             //!< consecutive failed polls that drop the link, >= 1
  int connectTimeoutMs{2000};                 //!< [ms]
  link::ReconnectBackoff backoff;             //!< reconnect schedule
};

class ModbusEncoderLink : public LinkInterface {
  Q_OBJECT
 public:
  explicit ModbusEncoderLink(ModbusLinkConfig config, QObject* parent = nullptr);
  ~ModbusEncoderLink() override;
  [[nodiscard]] const ModbusLinkConfig& config() const { return m_config; }
  //! Polls answered since construction.
  [[nodiscard]] quint64 pollsAnswered() const { return m_answered.load(); }

 protected:
  void startAttempt() override;
  void closeTransport() override;
  bool transportWrite(const QByteArray& data, QString* why) override;

 private:
  void onStateChanged(QModbusDevice::State state);
  void onErrorOccurred(QModbusDevice::Error error);
  void poll();
  void lose(const QString& reason);

  const ModbusLinkConfig m_config;
  QModbusTcpClient* m_client;
  QTimer* m_pollTimer;
  QTimer* m_connectTimer;
  bool m_closing{false};
  bool m_outstanding{false};
  int m_failures{0};
  std::atomic<quint64> m_answered{0};
};

}  // namespace pickline::comms
