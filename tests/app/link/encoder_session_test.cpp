// Encoder link and session over real Modbus TCP: an in-process QModbusTcpServer (16- and
// 32-bit counters, both word orders, the server restarted mid-run) and an independent peer
// process written with python3-pymodbus. The counter passes its wrap-around in every run.
// Independent expectations: the peers add `step` counts per period, so every continuous count
// minus the start is a non-negative multiple of `step`, and the belt speed is step / period.
#include <gtest/gtest.h>

#include <QJsonDocument>
#include <QJsonObject>
#include <QModbusTcpServer>
#include <QProcess>
#include <QTimer>

#include "EncoderSession.h"
#include "link_test_support.h"

namespace pickline::comms {
namespace {

using pickline::testing::pump;
using pickline::testing::waitFor;

// A PLC in this process: the count in holding registers, advanced by a timer.
struct QtEncoderServer : QObject {
  QModbusTcpServer server;
  QTimer timer;
  link::EncoderRegisters layout;
  std::uint64_t count{0};
  std::int64_t step{0};
  quint16 port{0};
  bool start(std::uint64_t start, std::int64_t stepCounts, int periodMs, link::EncoderRegisters regs,
             quint16 atPort = 0) {
    layout = regs;
    count = start;
    step = stepCounts;
    port = atPort != 0 ? atPort : pickline::testing::unusedPort();
    QModbusDataUnitMap map;
    map.insert(QModbusDataUnit::HoldingRegisters, {QModbusDataUnit::HoldingRegisters, 0, 16});
    server.setMap(map);
    server.setServerAddress(regs.unit_id);
    server.setConnectionParameter(QModbusDevice::NetworkAddressParameter, QStringLiteral("127.0.0.1"));
    server.setConnectionParameter(QModbusDevice::NetworkPortParameter, port);
    write();
    connect(&timer, &QTimer::timeout, this, [this] {
      count += static_cast<std::uint64_t>(step);
      write();
    });
    timer.start(periodMs);
    return server.connectDevice();
  }
  void write() {
    const std::uint64_t modulus = layout.counter_bits == 16 ? (1ull << 16) : (1ull << 32);
    const auto words = link::split_count(static_cast<std::uint32_t>(count % modulus), layout);
    for (int i = 0; i < layout.register_count(); ++i)
      server.setData(QModbusDataUnit::HoldingRegisters, static_cast<quint16>(layout.address + i),
                     words[static_cast<std::size_t>(i)]);
  }
};

EncoderSessionConfig sessionConfig(quint16 port, link::EncoderRegisters regs) {
  EncoderSessionConfig c;
  c.link.port = port;
  c.link.registers = regs;
  c.link.pollPeriodMs = 10;
  c.link.backoff.initial_delay = 0.05;
  c.link.backoff.max_delay = 0.2;
  c.scale.counts_per_mm = 100.0;
  return c;
}

struct Samples : QObject {
  std::vector<EncoderSample> all;
  void attach(EncoderSession& s) {
    connect(&s, &EncoderSession::sampleReceived, this, [this](const EncoderSample& e) { all.push_back(e); });
  }
};

// Properties every run must show (start = first continuous count the peer served).
void expectContinuousCounts(const Samples& s, std::int64_t start, std::int64_t step) {
  ASSERT_GE(s.all.size(), 10u);
  bool rawDecreased = false;
  for (std::size_t i = 0; i < s.all.size(); ++i) {
    const auto& e = s.all[i];
    EXPECT_GE(e.count, start);
    EXPECT_EQ((e.count - start) % step, 0) << "sample " << i << " count " << e.count;
    if (i > 0) {
      EXPECT_GE(e.count, s.all[i - 1].count);
      EXPECT_GT(e.timeNs, s.all[i - 1].timeNs);
      rawDecreased = rawDecreased || e.raw < s.all[i - 1].raw;
    }
    EXPECT_DOUBLE_EQ(e.positionMm, static_cast<double>(e.count) / 100.0);
  }
  EXPECT_TRUE(rawDecreased) << "the run should cross the counter's wrap-around";
}

TEST(EncoderSession, QtServer32BitWrapAroundAndSpeed) {
  for (const auto order : {link::WordOrder::HighFirst, link::WordOrder::LowFirst}) {
    link::EncoderRegisters regs;
    regs.address = 3;
    regs.word_order = order;
    QtEncoderServer plc;
    const std::uint64_t start = (1ull << 32) - 3000;
    ASSERT_TRUE(plc.start(start, 100, 10, regs));
    LinkManager manager;
    EncoderSession session(manager, sessionConfig(plc.port, regs));
    Samples s;
    s.attach(session);
    session.connectSession();
    ASSERT_TRUE(waitFor([&] { return s.all.size() >= 80; }, 5000));
    expectContinuousCounts(s, static_cast<std::int64_t>(start), 100);
    EXPECT_EQ(session.wraps(), 1u);
    EXPECT_GT(s.all.back().count, static_cast<std::int64_t>(1ull << 32));  // past 2^32, not back to 0
    // 100 counts per 10 ms at 100 counts/mm: 100 mm/s.
    ASSERT_TRUE(s.all.back().speedValid);
    EXPECT_NEAR(s.all.back().speedMmPerS, 100.0, 10.0);
    // A camera's count latched 250 counts ago maps to 2.5 mm behind.
    const std::int64_t latched = (s.all.back().count - 250) % (1ll << 32);
    EXPECT_NEAR(session.positionOfRawCount(latched), s.all.back().positionMm - 2.5, 1e-9);
    EXPECT_GT(session.link()->statistics().rttSamples, 50u);
  }
}

TEST(EncoderSession, QtServer16BitCounter) {
  link::EncoderRegisters regs;
  regs.counter_bits = 16;
  QtEncoderServer plc;
  ASSERT_TRUE(plc.start(65000, 37, 10, regs));
  LinkManager manager;
  EncoderSession session(manager, sessionConfig(plc.port, regs));
  Samples s;
  s.attach(session);
  session.connectSession();
  ASSERT_TRUE(waitFor([&] { return s.all.size() >= 60; }, 5000));
  expectContinuousCounts(s, 65000, 37);
  EXPECT_GE(session.wraps(), 1u);
}

TEST(EncoderSession, ServerRestartReconnectsAndKeepsTheCountContinuous) {
  link::EncoderRegisters regs;
  auto plc = std::make_unique<QtEncoderServer>();
  const std::uint64_t start = (1ull << 32) - 2000;  // the wrap happens while the PLC is away
  ASSERT_TRUE(plc->start(start, 50, 10, regs));
  const quint16 port = plc->port;
  LinkManager manager;
  EncoderSessionConfig cfg = sessionConfig(port, regs);
  cfg.link.responseTimeoutMs = 100;
  EncoderSession session(manager, cfg);
  Samples s;
  s.attach(session);
  int connects = 0;
  QObject::connect(session.link(), &LinkInterface::connected, &s, [&] { ++connects; });
  session.connectSession();
  ASSERT_TRUE(waitFor([&] { return s.all.size() >= 20; }));
  const std::uint64_t reached = plc->count;
  plc.reset();  // the PLC goes away
  pump(300);
  auto again = std::make_unique<QtEncoderServer>();
  ASSERT_TRUE(again->start(reached + 5000, 50, 10, regs, port));  // it counted on meanwhile
  const std::size_t before = s.all.size();
  ASSERT_TRUE(waitFor([&] { return s.all.size() >= before + 20; }, 5000));
  EXPECT_EQ(connects, 2);
  expectContinuousCounts(s, static_cast<std::int64_t>(start), 50);
  EXPECT_GE(s.all.back().count, static_cast<std::int64_t>(reached + 5000));
}

// The independent peer: python3-pymodbus in its own process.
struct PymodbusPeer {
  QProcess process;
  quint16 port{0};
  bool start(const QStringList& args) {
    process.setProgram(QStringLiteral(PICKLINE_PYTHON3));
    process.setArguments(
        QStringList{QStringLiteral(PICKLINE_SOURCE_DIR "/tests/app/link/modbus_encoder_peer.py")} + args);
    process.setProcessChannelMode(QProcess::SeparateChannels);
    process.start();
    if (!process.waitForStarted(5000)) return false;
    if (!waitFor([&] { return process.canReadLine(); }, 10000)) return false;
    const auto doc = QJsonDocument::fromJson(process.readLine());
    port = static_cast<quint16>(doc.object().value(QStringLiteral("port")).toInt());
    return port != 0;
  }
  ~PymodbusPeer() {
    process.closeWriteChannel();
    if (!process.waitForFinished(3000)) {
      process.kill();
      process.waitForFinished(3000);
    }
  }
};

TEST(EncoderSession, IndependentPymodbusPeer) {
  for (const auto& [order, name] :
       {std::pair{link::WordOrder::HighFirst, "high"}, std::pair{link::WordOrder::LowFirst, "low"}}) {
    PymodbusPeer peer;
    const std::int64_t start = (1ll << 32) - 5000;
    ASSERT_TRUE(peer.start(
        {"--start", QString::number(start), "--step", "250", "--period-ms", "10", "--word-order", name}))
        << peer.process.readAllStandardError().toStdString();
    link::EncoderRegisters regs;
    regs.word_order = order;
    LinkManager manager;
    EncoderSession session(manager, sessionConfig(peer.port, regs));
    Samples s;
    s.attach(session);
    session.connectSession();
    ASSERT_TRUE(waitFor([&] { return s.all.size() >= 60 && s.all.back().count > (1ll << 32) + 2000; }, 8000))
        << s.all.size() << " samples; " << peer.process.readAllStandardError().toStdString();
    expectContinuousCounts(s, start, 250);
    EXPECT_EQ(session.wraps(), 1u);
    // 250 counts per 10 ms (asyncio sleeps at least 10 ms, so the peer runs a little slower).
    ASSERT_TRUE(s.all.back().speedValid);
    EXPECT_GT(s.all.back().speedMmPerS, 150.0);
    EXPECT_LT(s.all.back().speedMmPerS, 260.0);
  }
}

}  // namespace
}  // namespace pickline::comms
