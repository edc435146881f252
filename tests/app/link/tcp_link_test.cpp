// TcpLink over real loopback TCP: connect, split and coalesced writes by the peer, disconnect by
// the peer and reconnect with backoff, a refusing peer (the backoff schedule measured), the
// heartbeat timeout on a silent peer, the connect timeout, the send-queue bound, the recorder.
#include <gtest/gtest.h>

#include <QMutex>
#include <QMutexLocker>
#include <random>

#include "LinkManager.h"
#include "link_test_support.h"

namespace pickline::comms {
namespace {

using pickline::testing::LoopbackPeer;
using pickline::testing::pump;
using pickline::testing::waitFor;

TcpLinkConfig configFor(quint16 port) {
  TcpLinkConfig c;
  c.name = QStringLiteral("test");
  c.port = port;
  c.backoff.initial_delay = 0.05;
  c.backoff.max_delay = 0.4;
  return c;
}

struct Collector : QObject {
  QByteArray bytes;
  std::vector<LinkChunk> chunks;
  QStringList errors;
  std::vector<std::pair<LinkState, qint64>> states;
  int connects{0};
  int disconnects{0};
  void attach(LinkInterface* l) {
    connect(l, &LinkInterface::bytesReceived, this, [this](const LinkChunk& c) {
      bytes += c.data;
      chunks.push_back(c);
    });
    connect(l, &LinkInterface::errorOccurred, this, [this](const QString& e) { errors << e; });
    connect(l, &LinkInterface::stateChanged, this,
            [this](LinkState s) { states.emplace_back(s, monotonicNs()); });
    connect(l, &LinkInterface::connected, this, [this] { ++connects; });
    connect(l, &LinkInterface::disconnected, this, [this] { ++disconnects; });
  }
};

TEST(TcpLink, ConnectsAndDeliversSplitAndCoalescedBytesInOrder) {
  LoopbackPeer peer;
  LinkManager manager;
  TcpLink* link = manager.createTcpLink(configFor(peer.port()));
  EXPECT_EQ(link->thread(), manager.workerThread());
  Collector c;
  c.attach(link);
  link->connectLink();
  ASSERT_TRUE(waitFor([&] { return c.connects == 1 && peer.clients() == 1; }));
  EXPECT_EQ(link->state(), LinkState::Connected);
  QByteArray expected;
  std::mt19937 rng(5);
  for (int i = 0; i < 200; ++i) expected += QByteArray::number(i) + ';';
  peer.sendSplit(expected.left(300), rng, 7);  // many tiny writes
  peer.send(expected.mid(300));                // the rest in one go
  ASSERT_TRUE(waitFor([&] { return c.bytes.size() == expected.size(); }));
  EXPECT_EQ(c.bytes, expected);
  for (std::size_t i = 1; i < c.chunks.size(); ++i) {
    EXPECT_GE(c.chunks[i].receivedNs, c.chunks[i - 1].receivedNs);
    EXPECT_EQ(c.chunks[i].sequence, c.chunks[i - 1].sequence + 1);
  }
  const auto stats = link->statistics();
  EXPECT_EQ(stats.bytesReceived, static_cast<quint64>(expected.size()));
  EXPECT_EQ(stats.chunksReceived, c.chunks.size());
  EXPECT_GE(stats.lastMessageAgeMs(monotonicNs()), 0.0);
  // Client -> peer.
  link->writeBytes("hello");
  ASSERT_TRUE(waitFor([&] { return peer.received() == "hello"; }));
  EXPECT_EQ(link->statistics().bytesSent, 5u);
  link->disconnectLink();
  ASSERT_TRUE(waitFor([&] { return link->state() == LinkState::Disconnected && c.disconnects == 1; }));
}

TEST(TcpLink, ReconnectsAfterThePeerDropsIt) {
  LoopbackPeer peer;
  LinkManager manager;
  TcpLink* link = manager.createTcpLink(configFor(peer.port()));
  Collector c;
  c.attach(link);
  link->connectLink();
  ASSERT_TRUE(waitFor([&] { return c.connects == 1 && peer.clients() == 1; }));
  const qint64 dropNs = monotonicNs();
  peer.closeClients();
  ASSERT_TRUE(waitFor([&] { return c.connects == 2; }));
  const qint64 backNs = monotonicNs();
  EXPECT_EQ(c.disconnects, 1);
  EXPECT_EQ(peer.accepted(), 2);
  EXPECT_GE(backNs - dropNs, 45'000'000);  // waited the first backoff delay (50 ms)
  EXPECT_FALSE(c.errors.isEmpty());
  EXPECT_TRUE(c.errors.first().contains(QStringLiteral("closed"))) << c.errors.first().toStdString();
  const auto stats = link->statistics();
  EXPECT_EQ(stats.connects, 2u);
  EXPECT_EQ(stats.reconnectAttempts, 1u);
  EXPECT_EQ(link->attempt(), 0);  // reset by the successful connection
}

TEST(TcpLink, RefusedConnectionBacksOffExponentiallyThenGivesUp) {
  const quint16 port = pickline::testing::unusedPort();
  LinkManager manager;
  TcpLinkConfig cfg = configFor(port);
  cfg.backoff.initial_delay = 0.04;
  cfg.backoff.factor = 2.0;
  cfg.backoff.max_delay = 1.0;
  cfg.backoff.max_attempts = 4;
  TcpLink* link = manager.createTcpLink(cfg);
  Collector c;
  c.attach(link);
  link->connectLink();
  ASSERT_TRUE(waitFor([&] { return !c.states.empty() && c.states.back().first == LinkState::Failed; }, 5000));
  // Connecting times: the first at once, then after 40, 80, 160, 320 ms.
  std::vector<qint64> attempts;
  for (const auto& [s, t] : c.states)
    if (s == LinkState::Connecting) attempts.push_back(t);
  ASSERT_EQ(attempts.size(), 5u);
  const double expectedMs[] = {40, 80, 160, 320};
  for (std::size_t i = 1; i < attempts.size(); ++i) {
    const double gap = static_cast<double>(attempts[i] - attempts[i - 1]) * 1e-6;
    EXPECT_GE(gap, expectedMs[i - 1] - 5.0) << "gap " << i;  // stamps are taken on delivery in this thread
    EXPECT_LE(gap, expectedMs[i - 1] + 150.0) << "gap " << i;
  }
  EXPECT_EQ(c.connects, 0);
  EXPECT_TRUE(c.errors.last().contains(QStringLiteral("gave up after 4"))) << c.errors.last().toStdString();
  EXPECT_EQ(link->statistics().reconnectAttempts, 4u);
}

TEST(TcpLink, ConnectsOnceThePeerComesUp) {
  const quint16 port = pickline::testing::unusedPort();
  LinkManager manager;
  TcpLink* link = manager.createTcpLink(configFor(port));
  Collector c;
  c.attach(link);
  link->connectLink();
  pump(300);  // a few refused attempts
  EXPECT_GE(link->statistics().reconnectAttempts, 2u);
  LoopbackPeer peer(port);
  ASSERT_TRUE(peer.listening());
  ASSERT_TRUE(waitFor([&] { return c.connects == 1; }, 3000));
}

TEST(TcpLink, HeartbeatTimeoutOnASilentPeer) {
  LoopbackPeer peer;
  LinkManager manager;
  TcpLinkConfig cfg = configFor(peer.port());
  cfg.heartbeatTimeoutMs = 150;
  TcpLink* link = manager.createTcpLink(cfg);
  Collector c;
  c.attach(link);
  link->connectLink();
  ASSERT_TRUE(waitFor([&] { return c.connects == 1; }));
  const qint64 upNs = monotonicNs();
  // Data keeps it alive...
  for (int i = 0; i < 6; ++i) {
    pump(60);
    peer.send("x");
  }
  EXPECT_TRUE(c.errors.isEmpty());
  // ...silence does not.
  ASSERT_TRUE(waitFor([&] { return !c.errors.isEmpty(); }, 2000));
  EXPECT_TRUE(c.errors.first().contains(QStringLiteral("heartbeat timeout")))
      << c.errors.first().toStdString();
  EXPECT_GE(monotonicNs() - upNs, 360'000'000 + 140'000'000);
  ASSERT_TRUE(waitFor([&] { return c.connects == 2; }));  // and it comes back
}

TEST(TcpLink, ConnectTimeoutWhenThePeerNeverAccepts) {
  // A listening socket whose accept queue is full: the kernel drops further SYNs, so a connect
  // hangs until our timeout.
  QTcpServer full;
  full.setListenBacklogSize(0);
  ASSERT_TRUE(full.listen(QHostAddress::LocalHost, 0));
  full.pauseAccepting();
  std::vector<std::unique_ptr<QTcpSocket>> fillers;
  for (int i = 0; i < 4; ++i) {
    fillers.push_back(std::make_unique<QTcpSocket>());
    fillers.back()->connectToHost(QHostAddress::LocalHost, full.serverPort());
  }
  pump(100);
  LinkManager manager;
  TcpLinkConfig cfg = configFor(full.serverPort());
  cfg.connectTimeoutMs = 150;
  cfg.backoff.max_attempts = 1;
  TcpLink* link = manager.createTcpLink(cfg);
  Collector c;
  c.attach(link);
  link->connectLink();
  ASSERT_TRUE(waitFor([&] { return !c.errors.isEmpty(); }, 3000));
  EXPECT_TRUE(c.errors.first().contains(QStringLiteral("connect timeout after 150 ms")))
      << c.errors.first().toStdString();
}

TEST(TcpLink, SendQueueIsBoundedAndWritesWhileDownAreRefused) {
  LoopbackPeer peer;
  LinkManager manager;
  TcpLinkConfig cfg = configFor(peer.port());
  cfg.maxSendQueueBytes = 1000;
  TcpLink* link = manager.createTcpLink(cfg);
  Collector c;
  c.attach(link);
  QStringList rejected;
  QObject::connect(link, &LinkInterface::writeRejected, &c,
                   [&](const QString& why, qint64) { rejected << why; });
  link->writeBytes("too early");  // not connected yet
  ASSERT_TRUE(waitFor([&] { return rejected.size() == 1; }));
  EXPECT_TRUE(rejected.first().contains(QStringLiteral("not connected")));
  link->connectLink();
  ASSERT_TRUE(waitFor([&] { return c.connects == 1 && peer.clients() == 1; }));
  const QByteArray block(600, 'b');
  // Queue the writes on the link thread in one go: the socket has no chance to drain in between.
  QMetaObject::invokeMethod(
      link,
      [link, block] {
        for (int i = 0; i < 10; ++i) link->writeBytes(block);
      },
      Qt::BlockingQueuedConnection);
  const auto stats = link->statistics();
  EXPECT_GE(stats.writesRejected, 2u);  // the one before connecting and at least one over the bound
  EXPECT_LT(stats.bytesSent, 10u * 600u);
  ASSERT_TRUE(waitFor([&] { return peer.received().size() == static_cast<qsizetype>(stats.bytesSent); }));
  pump(100);
  EXPECT_EQ(peer.received().size(), static_cast<qsizetype>(stats.bytesSent));  // exactly the accepted bytes
  EXPECT_TRUE(rejected.last().contains(QStringLiteral("send queue full")));
}

struct MemoryRecorder : LinkRecorder {
  QMutex mutex;
  std::vector<std::tuple<QString, RecordDirection, QByteArray, qint64>> entries;
  void record(const QString& name, RecordDirection d, const QByteArray& data, qint64 ns) override {
    QMutexLocker lock(&mutex);
    entries.emplace_back(name, d, data, ns);
  }
};

TEST(TcpLink, RecorderSeesBothDirectionsWithTimestamps) {
  LoopbackPeer peer;
  LinkManager manager;
  auto recorder = std::make_shared<MemoryRecorder>();
  manager.setRecorder(recorder);
  TcpLink* link = manager.createTcpLink(configFor(peer.port()));
  Collector c;
  c.attach(link);
  link->connectLink();
  ASSERT_TRUE(waitFor([&] { return c.connects == 1 && peer.clients() == 1; }));
  link->writeBytes("ping");
  ASSERT_TRUE(waitFor([&] { return peer.received() == "ping"; }));
  peer.send("pong");
  ASSERT_TRUE(waitFor([&] { return c.bytes == "pong"; }));
  QMutexLocker lock(&recorder->mutex);
  ASSERT_EQ(recorder->entries.size(), 2u);
  EXPECT_EQ(std::get<0>(recorder->entries[0]), QStringLiteral("test"));
  EXPECT_EQ(std::get<1>(recorder->entries[0]), RecordDirection::Sent);
  EXPECT_EQ(std::get<2>(recorder->entries[0]), QByteArray("ping"));
  EXPECT_EQ(std::get<1>(recorder->entries[1]), RecordDirection::Received);
  EXPECT_EQ(std::get<3>(recorder->entries[1]), c.chunks.front().receivedNs);
  EXPECT_LT(std::get<3>(recorder->entries[0]), std::get<3>(recorder->entries[1]));
}

}  // namespace
}  // namespace pickline::comms
