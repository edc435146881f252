#pragma once
// Live settings (the Connections panel's) pointing at a running pickline-robot-sim
// (tests/app/robot_sim harness): its ports from the start line, 127.0.0.1, a 100 ms latency probe.
#include "LiveConnections.h"
#include "robot_sim_harness.h"

namespace pickline::testing {

inline gui::LiveSettings settingsFor(const SimProcess& sim) {
  gui::LiveSettings s;
  s.robotHost = s.encoderHost = s.detectionsHost = QStringLiteral("127.0.0.1");
  s.dashboardPort = static_cast<quint16>(sim.port("dashboard_port"));
  s.motionPort = static_cast<quint16>(sim.port("motion_port"));
  s.feedbackPort = static_cast<quint16>(sim.port("feedback_port"));
  s.encoderPort = static_cast<quint16>(sim.port("encoder_port"));
  s.detectionsPort = static_cast<quint16>(sim.port("detections_port"));
  s.probePeriodMs = 100;
  return s;
}

}  // namespace pickline::testing
