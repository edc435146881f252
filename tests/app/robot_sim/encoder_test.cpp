// pickline-robot-sim: the belt encoder over Modbus TCP, read by an independent peer (a pymodbus
// client process). Expected counts from the belt by hand: count(t) = start + round(100 counts/mm *
// 100 mm/s * t) modulo 2^bits, with t bracketed by the simulator's SimTime() around each read.
#include <gtest/gtest.h>

#include <cstdio>

#include "robot_sim_harness.h"

using namespace pickline;
using namespace pickline::testing;

namespace {

struct Read {
  double t0{0.0}, t1{0.0};
  std::vector<std::uint32_t> regs;
};

std::vector<Read> readWithPymodbus(const SimProcess& sim, const std::string& extra, int reads = 15) {
  const std::string cmd = std::string(PICKLINE_PYTHON3) + " " + PICKLINE_SOURCE_DIR +
                          "/tests/app/robot_sim/modbus_encoder_client.py --port " + std::to_string(sim.port("encoder_port")) +
                          " --dashboard-port " + std::to_string(sim.port("dashboard_port")) + " --reads " +
                          std::to_string(reads) + " " + extra;
  FILE* p = ::popen(cmd.c_str(), "r");
  std::vector<Read> out;
  if (!p) return out;
  char line[4096];
  while (std::fgets(line, sizeof line, p)) {
    const json j = json::parse(line);
    EXPECT_FALSE(j.contains("error")) << j.dump();
    if (j.contains("error")) continue;
    Read r;
    r.t0 = j.at("t0").get<double>();
    r.t1 = j.at("t1").get<double>();
    for (const auto& v : j.at("regs")) r.regs.push_back(v.get<std::uint32_t>());
    out.push_back(std::move(r));
  }
  ::pclose(p);
  return out;
}

// The continuous count at simulated time t, by hand (default cell: belt 100 mm/s).
std::int64_t countAt(double t, double countsPerMm, std::int64_t start) {
  return start + std::llround(countsPerMm * 100.0 * t);
}

}  // namespace

TEST(Encoder, ThirtyTwoBitCountHighWordFirstFollowsTheBelt) {
  SimProcess sim;
  sim.start({"--time-scale", "5"});
  const auto reads = readWithPymodbus(sim, "--count 2");
  ASSERT_EQ(reads.size(), 15u);
  for (const auto& r : reads) {
    ASSERT_EQ(r.regs.size(), 2u);
    const std::int64_t value = (static_cast<std::int64_t>(r.regs[0]) << 16) | r.regs[1];
    EXPECT_GE(value, countAt(r.t0, 100.0, 0)) << r.t0;
    EXPECT_LE(value, countAt(r.t1, 100.0, 0)) << r.t1;
  }
  // 15 reads over at least 0.3 s of wall time at K = 5: the belt moved, at 10,000 counts per simulated second.
  EXPECT_GT(reads.back().t0 - reads.front().t0, 1.0);
}

TEST(Encoder, WrapsAroundAtTwoToTheThirtyTwo) {
  SimProcess sim;
  // 4,294,900,000 + 10,000 counts/s: the counter wraps after 6.7 simulated seconds (1.3 s wall at K = 5).
  sim.start({"--time-scale", "5", "--encoder-start", "4294900000"});
  const auto reads = readWithPymodbus(sim, "--count 2 --period-ms 100", 20);
  ASSERT_EQ(reads.size(), 20u);
  bool wrapped = false, before = false;
  for (const auto& r : reads) {
    const std::uint64_t raw = (static_cast<std::uint64_t>(r.regs[0]) << 16) | r.regs[1];
    const std::int64_t lo = countAt(r.t0, 100.0, 4294900000LL), hi = countAt(r.t1, 100.0, 4294900000LL);
    // The register holds the count modulo 2^32: unwrap with the expected range.
    const std::int64_t unwrapped = static_cast<std::int64_t>(raw) + (lo >= (1LL << 32) ? (1LL << 32) : 0);
    const bool ok = (unwrapped >= lo && unwrapped <= hi) ||
                    (static_cast<std::int64_t>(raw) + (1LL << 32) >= lo && static_cast<std::int64_t>(raw) + (1LL << 32) <= hi);
    EXPECT_TRUE(ok) << raw << " not in [" << lo << ", " << hi << "]";
    if (hi < (1LL << 32)) before = true;
    if (lo >= (1LL << 32)) {
      wrapped = true;
      EXPECT_LT(raw, 1000000u) << "small after the wrap";
    }
  }
  EXPECT_TRUE(before);
  EXPECT_TRUE(wrapped);
}

TEST(Encoder, SixteenBitsLowWordOrderInputRegistersAndUnitId) {
  SimProcess sim;
  sim.start({"--time-scale", "5", "--encoder-bits", "16", "--encoder-table", "input", "--encoder-address", "100",
             "--encoder-unit", "3", "--counts-per-mm", "10"});
  const auto reads = readWithPymodbus(sim, "--count 1 --table input --address 100 --unit 3");
  ASSERT_EQ(reads.size(), 15u);
  for (const auto& r : reads) {
    ASSERT_EQ(r.regs.size(), 1u);
    const std::int64_t lo = countAt(r.t0, 10.0, 0), hi = countAt(r.t1, 10.0, 0);
    bool ok = false;
    for (std::int64_t c = lo; c <= hi; ++c) ok = ok || static_cast<std::uint32_t>(c & 0xFFFF) == r.regs[0];
    EXPECT_TRUE(ok) << r.regs[0] << " vs [" << lo << ", " << hi << "] mod 65536";
  }
  SimProcess low;
  low.start({"--time-scale", "5", "--encoder-word-order", "low_first", "--encoder-start", "123456789"});
  const auto lreads = readWithPymodbus(low, "--count 2", 5);
  ASSERT_EQ(lreads.size(), 5u);
  for (const auto& r : lreads) {
    const std::int64_t value = (static_cast<std::int64_t>(r.regs[1]) << 16) | r.regs[0];
    EXPECT_GE(value, countAt(r.t0, 100.0, 123456789));
    EXPECT_LE(value, countAt(r.t1, 100.0, 123456789));
  }
}

TEST(Encoder, DownFaultClosesTheModbusServerForAWhile) {
  SimProcess sim;
  sim.start({"--time-scale", "10"});
  TcpClient dash(sim.port("dashboard_port"));
  ASSERT_EQ(dash.request("SimFault(down,encoder,3)").error_id, 0);  // 0.3 s wall
  TcpClient probe;
  EXPECT_FALSE(probe.connectTo(sim.port("encoder_port")));
  std::this_thread::sleep_for(std::chrono::milliseconds(600));
  EXPECT_TRUE(probe.connectTo(sim.port("encoder_port")));
  probe.close();
  const auto reads = readWithPymodbus(sim, "--count 2", 3);
  EXPECT_EQ(reads.size(), 3u) << "served again on the same port";
}
