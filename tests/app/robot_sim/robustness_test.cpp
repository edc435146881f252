// pickline-robot-sim: garbage, oversized and split input on every port never crashes it; the next
// well-formed request is answered. Seeded (PICKLINE_SEED, PICKLINE_CASES).
#include <gtest/gtest.h>

#include "property_env.hpp"
#include "robot_sim_harness.h"

using namespace pickline;
using namespace pickline::testing;

TEST(Robustness, GarbageOnEveryPortThenNormalService) {
  SimSession s({"--time-scale", "10"});
  std::mt19937_64 rng(property_seed());
  const std::size_t rounds = property_cases(8);
  const std::string alphabet = "(),{}[];=\r\n $#!abcXYZ0123456789.-+eE\x01\xff";
  for (std::size_t round = 0; round < rounds; ++round) {
    for (const char* port : {"dashboard_port", "motion_port", "epson_port", "feedback_port", "detections_port"}) {
      TcpClient c(s.sim.port(port));
      ASSERT_TRUE(c.open()) << port;
      std::string junk;
      const std::size_t n = 1 + rng() % 8192;
      for (std::size_t i = 0; i < n; ++i)
        junk += (rng() % 4 == 0) ? static_cast<char>(rng() & 0xFF) : alphabet[rng() % alphabet.size()];
      // Sent in random pieces.
      for (std::size_t pos = 0; pos < junk.size();) {
        const std::size_t k = std::min<std::size_t>(1 + rng() % 700, junk.size() - pos);
        try {
          c.send(junk.substr(pos, k));
        } catch (const std::exception&) {
          break;  // the peer may close on garbage (Epson drops nothing, but a reset is allowed)
        }
        pos += k;
      }
      (void)c.receive(5);
    }
  }
  // An oversized request (no closing parenthesis for 5000 bytes), then a good one on the same connection.
  s.dashboard.send("RobotMode(" + std::string(5000, '1') + ")");
  EXPECT_EQ(s.dash("RobotMode()").values, "4");
  // A fresh connection on every port still works.
  TcpClient dash(s.sim.port("dashboard_port"));
  EXPECT_EQ(dash.request("RobotMode()").error_id, 0);
  TcpClient motion(s.sim.port("motion_port"));
  EXPECT_EQ(motion.request("Sync()").error_id, 0);
  FeedbackReader fb(s.sim.port("feedback_port"));
  fb.readFor(0.05);
  EXPECT_FALSE(fb.packets.empty());
  EXPECT_TRUE(fb.faults.empty());
  EXPECT_FALSE(s.sim.events("malformed").empty()) << "garbage is logged";
  EXPECT_EQ(s.sim.stop(), 0) << "alive until SIGTERM";
}

TEST(Robustness, RequestsSplitAtEveryByteAndCoalesced) {
  SimSession s({"--time-scale", "10"});
  const std::string req = "EnableRobot()RobotMode()GetPose(1,0)";
  for (char ch : req) {
    s.dashboard.send(std::string(1, ch));
    std::this_thread::sleep_for(std::chrono::microseconds(300));
  }
  EXPECT_EQ(s.dashboard.nextReply().echo, "EnableRobot()");
  EXPECT_EQ(s.dashboard.nextReply().values, "5");
  EXPECT_EQ(s.dashboard.nextReply().echo, "GetPose(1,0)");
  // Blanks, CR LF and ';' between requests are skipped, as clients differ.
  s.dashboard.send("RobotMode();\r\n  RobotMode()\n");
  EXPECT_EQ(s.dashboard.nextReply().values, "5");
  EXPECT_EQ(s.dashboard.nextReply().values, "5");
}
