#pragma once
//! \file A TCP client link: connect timeout, heartbeat timeout (no bytes for too long while
//! connected counts as a lost connection), reconnect with exponential backoff, TCP_NODELAY, and a
//! bound on the bytes waiting in the socket's send buffer.

#include <QTcpSocket>
#include <QTimer>

#include "LinkInterface.h"

namespace pickline::comms {

//! Settings of a TCP link.
struct TcpLinkConfig {
  QString name{QStringLiteral("tcp")};        //!< name in logs, statistics and recordings
  QString host{QStringLiteral("127.0.0.1")};  //!< peer address or host name
  quint16 port{0};                            //!< peer port
  int connectTimeoutMs{2000};                 //!< an attempt that takes longer fails [ms], > 0
  int heartbeatTimeoutMs{0};                  //!< no byte for this long while connected = lost [ms]; 0 = off
  link::ReconnectBackoff backoff;             //!< reconnect schedule
  qint64 maxSendQueueBytes{1 << 20};          //!< bytes allowed to wait in the send buffer [bytes]
  bool lowDelay{true};                        //!< TCP_NODELAY (small commands go out at once)
};

class TcpLink : public LinkInterface {
  Q_OBJECT
 public:
  explicit TcpLink(TcpLinkConfig config, QObject* parent = nullptr);
  ~TcpLink() override;
  [[nodiscard]] const TcpLinkConfig& config() const { return m_config; }

 protected:
  void startAttempt() override;
  void closeTransport() override;
  bool transportWrite(const QByteArray& data, QString* why) override;

 private:
  void onConnected();
  void onReadyRead();
  void onSocketError();
  void onSocketDisconnected();
  void onConnectTimeout();
  void onHeartbeatTimeout();
  void lose(const QString& reason);

  const TcpLinkConfig m_config;
  QTcpSocket* m_socket;
  QTimer* m_connectTimer;
  QTimer* m_heartbeatTimer;
  bool m_closing{false};
};

}  // namespace pickline::comms
