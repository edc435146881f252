#pragma once
// A minimal Dobot controller for the session tests and the latency benchmark: three loopback
// servers speaking the protocol with pickline::link's server-side codecs (parse_call ->
// error ids, encode_reply, encode_feedback). Not the simulator (pickline-robot-sim, another
// helper's): no kinematics, just the protocol and knobs for faults.
#include <QTimer>
#include <optional>
#include <random>

#include "link_test_support.h"
#include "pickline/link/dobot_commands.hpp"
#include "pickline/link/dobot_feedback.hpp"
#include "pickline/link/dobot_status.hpp"

namespace pickline::testing {

class FakeDobotController : public QObject {
 public:
  FakeDobotController() : m_feedbackTimer(new QTimer(this)) {
    dashboard.onData = [this](QTcpSocket* s, const QByteArray& d) {
      onRequests(s, d, link::DobotPort::Dashboard);
    };
    motion.onData = [this](QTcpSocket* s, const QByteArray& d) { onRequests(s, d, link::DobotPort::Motion); };
    m_feedbackTimer->setTimerType(Qt::PreciseTimer);
    QObject::connect(m_feedbackTimer, &QTimer::timeout, this, [this] { sendFeedback(); });
  }

  LoopbackPeer dashboard;
  LoopbackPeer motion;
  LoopbackPeer feedback;

  // State reported in feedback and RobotMode().
  std::uint64_t mode{4};
  link::DobotAlarmIds alarms;
  link::CartesianPose pose{250.0, 0.0, -20.0, 0.0};
  // Knobs.
  int dashboardReplyDelayMs{0};             // delay of every dashboard reply
  int syncDelayMs{50};                      // Sync() replies after this
  bool silentDashboard{false};              // never reply on the dashboard
  int splitFeedback{0};                     // >0: write every packet in random pieces up to this size
  int coalesceFeedback{1};                  // packets per write
  std::optional<int> forcedErrorId;         // reply this id to every dashboard request
  std::uint64_t (*stampPacket)(){nullptr};  // writes its value into Reserved (offset 40): latency bench

  // Observations.
  std::vector<std::string> dashboardRequests;
  std::vector<std::string> motionRequests;
  int overlappingDashboardRequests{0};  // a request arrived before the previous one was answered
  quint64 packetsSent{0};

  void startFeedback(int periodMs = 8) { m_feedbackTimer->start(periodMs); }
  void stopFeedback() { m_feedbackTimer->stop(); }

 private:
  void onRequests(QTcpSocket* s, const QByteArray& data, link::DobotPort port) {
    auto& decoder = port == link::DobotPort::Dashboard ? m_dashDecoder : m_moveDecoder;
    link::DecodeBatch<link::DobotRequest> batch;
    decoder.feed(std::string_view(data.constData(), static_cast<std::size_t>(data.size())), batch);
    for (const auto& r : batch.messages) {
      if (port == link::DobotPort::Dashboard) {
        dashboardRequests.push_back(r.text);
        if (m_dashOutstanding) ++overlappingDashboardRequests;
        m_dashOutstanding = true;
        if (silentDashboard) continue;
        reply(s, dashboardReply(r), dashboardReplyDelayMs, true);
      } else {
        motionRequests.push_back(r.text);
        const auto parsed = link::parse_call(r, port);
        const link::DobotReply rep{parsed.check.error_id, "", r.text};
        const bool isSync = parsed.check.ok() && parsed.call.command == link::DobotCommand::Sync;
        reply(s, rep, isSync ? syncDelayMs : 0, false);
      }
    }
  }

  link::DobotReply dashboardReply(const link::DobotRequest& r) {
    const auto parsed = link::parse_call(r, link::DobotPort::Dashboard);
    link::DobotReply rep{parsed.check.error_id, "", r.text};
    if (forcedErrorId) rep.error_id = *forcedErrorId;
    if (rep.error_id != 0) return rep;
    switch (parsed.call.command) {
      case link::DobotCommand::EnableRobot:
        mode = 5;
        break;
      case link::DobotCommand::DisableRobot:
        mode = 4;
        break;
      case link::DobotCommand::ClearError:
        alarms = {};
        if (mode == 9) mode = 5;
        break;
      case link::DobotCommand::RobotMode:
        rep.values = std::to_string(mode);
        break;
      case link::DobotCommand::GetErrorID:
        rep.values = link::format_alarm_ids(alarms);
        rep.echo = "GetErrorId()";  // as in the spec's example
        break;
      case link::DobotCommand::GetPose:
        rep.values = link::format_pose_values(pose);
        break;
      default:
        break;
    }
    return rep;
  }

  void reply(QTcpSocket* s, const link::DobotReply& rep, int delayMs, bool dashboardSide) {
    QPointer<QTcpSocket> sock(s);
    const QByteArray text = QByteArray::fromStdString(link::encode_reply(rep));
    auto send = [this, sock, text, dashboardSide] {
      if (dashboardSide) m_dashOutstanding = false;
      if (sock) {
        sock->write(text);
        sock->flush();
      }
    };
    if (delayMs > 0)
      QTimer::singleShot(delayMs, this, send);
    else
      send();
  }

  void sendFeedback() {
    std::string batch;
    for (int i = 0; i < coalesceFeedback; ++i) {
      link::FeedbackPacket p;
      p.robot_mode = mode;
      p.tool_vector_actual = {pose.x, pose.y, pose.z, pose.r * 180.0 / 3.14159265358979323846, 0.0, 0.0};
      p.time_stamp = packetsSent;
      if (stampPacket) p.reserved1 = stampPacket();
      batch += link::encode_feedback(p);
      ++packetsSent;
    }
    const QByteArray bytes = QByteArray::fromStdString(batch);
    if (splitFeedback > 0)
      feedback.sendSplit(bytes, m_rng, splitFeedback);
    else
      feedback.send(bytes);
  }

  link::DobotRequestDecoder m_dashDecoder;
  link::DobotRequestDecoder m_moveDecoder;
  bool m_dashOutstanding{false};
  QTimer* m_feedbackTimer;
  std::mt19937 m_rng{11};
};

}  // namespace pickline::testing
