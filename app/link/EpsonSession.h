#pragma once
//! \file An Epson RC+ controller over Remote Ethernet: login, status polling (GetStatus every
//! pollPeriodMs, which also keeps the controller from dropping a silent client), the error text
//! of a pending error (GetErrMsg), and start / stop / pause / continue / reset / motors as
//! explicit operator actions. The monitoring path (login, polling, error text) encodes its
//! requests in the Monitoring role, which can produce nothing but Login, Logout and Get*; the
//! operator actions are refused unless the session was configured to allow them.

#include <QObject>
#include <QPointer>
#include <QTimer>
#include <deque>

#include "LinkManager.h"
#include "pickline/link/epson_remote.hpp"

namespace pickline::comms {

//! Settings of an Epson session.
struct EpsonSessionConfig {
  QString name{QStringLiteral("epson")};                        //!< link name
  QString host{QStringLiteral("127.0.0.1")};                    //!< controller address
  quint16 port{5000};                                           //!< Remote Ethernet port (RC+ default 5000)
  QString password;                                             //!< Login password ("" = none configured)
  link::LineTerminator terminator{link::LineTerminator::CRLF};  //!< as set in RC+
  link::EpsonFlagOrder flagOrder{link::EpsonFlagOrder::TestFirst};  //!< GetStatus flag order
  int pollPeriodMs{500};             //!< GetStatus period [ms], > 0 (well below RC+'s 60 s timeout)
  int requestTimeoutMs{2000};        //!< a request without reply fails and the link is reopened [ms]
  bool allowOperatorActions{false};  //!< false: a pure monitor, start/stop/... are refused
  int connectTimeoutMs{2000};        //!< [ms]
  link::ReconnectBackoff backoff;    //!< reconnect schedule
  int maxQueuedRequests{16};         //!< requests waiting for their turn, at most
};

class EpsonSession : public QObject {
  Q_OBJECT
 public:
  EpsonSession(LinkManager& manager, EpsonSessionConfig config, QObject* parent = nullptr);
  ~EpsonSession() override;

  [[nodiscard]] const EpsonSessionConfig& config() const { return m_config; }
  [[nodiscard]] TcpLink* link() const { return m_link; }
  void connectSession();
  void disconnectSession();

  [[nodiscard]] bool isLoggedIn() const { return m_loggedIn; }
  [[nodiscard]] bool hasStatus() const { return m_hasStatus; }
  [[nodiscard]] const link::EpsonStatus& status() const { return m_status; }
  [[nodiscard]] int errorCode() const { return m_status.error_code; }
  [[nodiscard]] const QString& errorText() const { return m_errorText; }
  [[nodiscard]] quint64 statusPolls() const { return m_polls; }

  //! Operator actions. Each returns false and emits actionRefused() when the session is a
  //! monitor (allowOperatorActions false), not logged in, or the queue is full.
  bool start(int program);
  bool stop();
  bool pause();
  bool continueRun();
  bool reset();
  bool setMotors(bool on, int robot = 0);

 signals:
  void loggedIn();
  void loginFailed(int code, const QString& text);
  void statusChanged(const pickline::link::EpsonStatus& status);
  //! A pending controller error (code != 0, with GetErrMsg's text) or its end (0, "").
  void errorChanged(int code, const QString& text);
  //! A request answered `!Cmd,NN` (code NN with its text) or not at all (code 0).
  void commandFailed(const QString& command, int code, const QString& text);
  void actionRefused(const QString& command, const QString& reason);
  void replyReceived(const pickline::link::EpsonReply& reply);

 private:
  struct Pending {
    link::EpsonRequest request;
    QByteArray text;
    qint64 sentNs{0};
  };
  bool enqueue(link::EpsonRole role, link::EpsonRequest request);
  bool operatorAction(link::EpsonRequest request);
  void pump();
  void poll();
  void onBytes(const LinkChunk& chunk);
  void onLine(const std::string& line);
  void onTimeout();
  void onConnected();
  void onDisconnected();

  QPointer<LinkManager> m_manager;
  const EpsonSessionConfig m_config;
  QPointer<TcpLink> m_link;
  link::LineDecoder m_lines;
  std::deque<Pending> m_waiting;
  std::optional<Pending> m_inFlight;
  QTimer* m_pollTimer;
  QTimer* m_timeoutTimer;
  bool m_loggedIn{false};
  bool m_hasStatus{false};
  link::EpsonStatus m_status;
  QString m_errorText;
  int m_reportedError{0};
  quint64 m_polls{0};
};

}  // namespace pickline::comms

Q_DECLARE_METATYPE(pickline::link::EpsonStatus)
Q_DECLARE_METATYPE(pickline::link::EpsonReply)
