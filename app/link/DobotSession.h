#pragma once
//! \file One Dobot controller (M1 Pro / MG400, TCP/IP protocol) as a session over three links:
//! dashboard (29999, request/reply one by one), motion (30003, queued commands, Sync) and
//! real-time feedback (30004, 1440 bytes every 8 ms). Requests are typed DobotCalls checked
//! against the protocol's ranges before anything is sent; replies are matched in order, with
//! their round-trip time. The feedback gives the robot state to consumers at 8 ms and drives the
//! mode and alarm tracking: RobotMode 9 makes the session ask GetErrorID and publish the alarms
//! with their texts; leaving 9 clears them.

#include <QObject>
#include <QPointer>
#include <QTimer>
#include <deque>
#include <vector>

#include "LinkManager.h"
#include "pickline/link/dobot_commands.hpp"
#include "pickline/link/dobot_feedback.hpp"
#include "pickline/link/dobot_status.hpp"

namespace pickline::comms {

//! Settings of a Dobot session.
struct DobotSessionConfig {
  QString name{QStringLiteral("dobot")};      //!< prefix of the link names (name.dashboard, ...)
  QString host{QStringLiteral("127.0.0.1")};  //!< controller address
  quint16 dashboardPort{29999};               //!< dashboard port
  quint16 motionPort{30003};                  //!< motion command port
  quint16 feedbackPort{30004};                //!< real-time feedback port (8 ms)
  int connectTimeoutMs{2000};                 //!< per link [ms]
  int feedbackTimeoutMs{500};      //!< heartbeat of the feedback link: no packet for this long = lost [ms]
  int requestTimeoutMs{2000};      //!< a dashboard or motion request without reply fails [ms]
  int syncTimeoutMs{0};            //!< Sync() without reply fails after this [ms]; 0 = wait for ever
  int maxQueuedRequests{64};       //!< dashboard requests waiting for their turn, at most
  link::ReconnectBackoff backoff;  //!< reconnect schedule of all three links
  link::DobotRules rules;          //!< ranges that depend on the model (load, J3 units)
  link::FeedbackDecoderConfig feedback;  //!< byte order, TestValue check
  bool queryAlarms{true};                //!< ask GetErrorID when the mode becomes 9
};

//! One decoded feedback packet as delivered to consumers.
struct DobotFeedbackSample {
  link::FeedbackPacket packet;  //!< every field, wire units
  link::RobotState state;       //!< core units
  qint64 receivedNs{0};         //!< when the link thread read the bytes that completed it (monotonicNs)
  quint64 sequence{0};          //!< packet number since the session started
};

class DobotSession : public QObject {
  Q_OBJECT
 public:
  DobotSession(LinkManager& manager, DobotSessionConfig config, QObject* parent = nullptr);
  ~DobotSession() override;

  [[nodiscard]] const DobotSessionConfig& config() const { return m_config; }
  [[nodiscard]] LinkInterface* dashboardLink() const { return m_dashboard; }
  [[nodiscard]] LinkInterface* motionLink() const { return m_motion; }
  [[nodiscard]] LinkInterface* feedbackLink() const { return m_feedback; }

  void connectSession();
  void disconnectSession();
  //! All three links are up.
  [[nodiscard]] bool isConnected() const { return m_allConnected; }

  //! Sends `call` to its port (dashboard requests one at a time, motion commands at once).
  //! Returns the request id. A call out of the protocol's ranges, a full queue or a link that is
  //! not up fails without sending anything: requestFailed(id, ...) follows (queued).
  quint64 send(const link::DobotCall& call);
  quint64 enableRobot();
  quint64 disableRobot();
  quint64 clearError();
  quint64 resetRobot();
  quint64 emergencyStop();
  quint64 setSpeedFactor(int ratio);
  //! MovJ, MovL or Jump to `target` (base frame, mm, rad) with `options`.
  quint64 queueMove(link::DobotCommand kind, const link::CartesianPose& target,
                    const link::MotionOptions& options = {});
  //! Sync(): syncCompleted(id) when the controller has executed everything queued before it.
  quint64 sync();

  //! The last feedback (state in core units); hasFeedback() is false until the first packet.
  [[nodiscard]] bool hasFeedback() const { return m_feedbackCount > 0; }
  [[nodiscard]] const DobotFeedbackSample& lastFeedback() const { return m_last; }
  [[nodiscard]] std::int64_t robotMode() const { return m_mode; }
  [[nodiscard]] const std::vector<link::DobotAlarm>& alarms() const { return m_alarms; }
  [[nodiscard]] quint64 feedbackPackets() const { return m_feedbackCount; }
  //! Dashboard requests waiting or in flight.
  [[nodiscard]] std::size_t pendingRequests() const;
  //! Alarm texts (load Dobot's alarm files into it, see docs/link-protocols.md).
  void setAlarmTable(link::DobotAlarmTable table) { m_alarmTable = std::move(table); }

 signals:
  void connectionChanged(bool connected);
  void replyReceived(quint64 id, pickline::link::DobotCommand command,
                     const pickline::link::DobotReply& reply, double rttMs);
  //! `errorId` < 0: the controller's (or the local range check's) protocol error id; 0: no reply
  //! (timeout, connection lost, not connected, queue full). `message` says which.
  void requestFailed(quint64 id, pickline::link::DobotCommand command, int errorId, const QString& message);
  void syncCompleted(quint64 id);
  void feedbackReceived(const pickline::comms::DobotFeedbackSample& sample);
  void robotModeChanged(qint64 mode, pickline::link::RobotCondition condition);
  //! Raised alarms (mode 9, from GetErrorID with texts); an empty list when the alarm cleared.
  void alarmsChanged(const std::vector<pickline::link::DobotAlarm>& alarms);
  //! A decoder fault or an unexpected reply on `port` ("dashboard", "motion", "feedback").
  void protocolFault(const QString& port, const QString& reason);

 private:
  struct Pending {
    quint64 id{0};
    link::DobotCall call;
    QByteArray text;
    qint64 sentNs{0};
    bool internal{false};  // the session's own GetErrorID
  };
  struct Port {
    QPointer<LinkInterface> link;
    link::DobotReplyDecoder decoder;
    std::deque<Pending> waiting;   // dashboard: not sent yet
    std::deque<Pending> inFlight;  // sent, reply expected
    QTimer* timer{nullptr};
    QString name;
  };

  quint64 submit(const link::DobotCall& call, bool internal);
  void failLater(quint64 id, link::DobotCommand command, int errorId, const QString& message);
  void pump(Port& port);
  void transmit(Port& port, Pending p);
  void armTimer(Port& port);
  void onReplyBytes(Port& port, const LinkChunk& chunk);
  void onReply(Port& port, const link::DobotReply& reply);
  void onTimeout(Port& port);
  void failAll(Port& port, const QString& why);
  void onFeedbackBytes(const LinkChunk& chunk);
  void onPacket(const link::FeedbackPacket& packet, qint64 receivedNs);
  void updateConnected();
  void queryAlarms();
  void onAlarmReply(const link::DobotReply& reply);

  QPointer<LinkManager> m_manager;
  const DobotSessionConfig m_config;
  QPointer<LinkInterface> m_dashboard;
  QPointer<LinkInterface> m_motion;
  QPointer<LinkInterface> m_feedback;
  Port m_dash;
  Port m_move;
  link::FeedbackStreamDecoder m_feedbackDecoder;
  quint64 m_nextId{0};
  bool m_allConnected{false};
  DobotFeedbackSample m_last;
  quint64 m_feedbackCount{0};
  std::int64_t m_mode{0};
  bool m_alarmQueryPending{false};
  std::vector<link::DobotAlarm> m_alarms;
  link::DobotAlarmTable m_alarmTable;
};

}  // namespace pickline::comms

Q_DECLARE_METATYPE(pickline::comms::DobotFeedbackSample)
Q_DECLARE_METATYPE(pickline::link::DobotReply)
Q_DECLARE_METATYPE(pickline::link::DobotCommand)
Q_DECLARE_METATYPE(pickline::link::RobotCondition)
Q_DECLARE_METATYPE(std::vector<pickline::link::DobotAlarm>)
