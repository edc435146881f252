// Link thread -> consumer latency of the 8 ms Dobot feedback over loopback (issue 9, section 7:
// p95 <= 20 ms). A feedback server on its own thread writes one 1440-byte packet every 8 ms,
// stamped with its send time; the DobotSession's consumer (the main thread, where a GUI would
// bind) takes the time when feedbackReceived() arrives. Counters [ms]:
//   link_p50/p95/max  from the link thread's read (LinkChunk::receivedNs) to the consumer
//   wire_p50/p95/max  from the server's write to the consumer
// Two runs: an idle consumer thread, and one busy 4 ms out of every 16 ms (a GUI repainting).
#include <benchmark/benchmark.h>

#include <QCoreApplication>
#include <QElapsedTimer>
#include <QTcpServer>
#include <QTcpSocket>
#include <QThread>
#include <QTimer>
#include <algorithm>
#include <vector>

#include "DobotSession.h"
#include "fake_dobot_controller.h"

using namespace pickline;

namespace {

// The feedback port on its own thread (created there: listen() and the timer belong to it).
class FeedbackServer : public QObject {
 public:
  void setUp() {
    m_server = new QTcpServer(this);
    m_server->listen(QHostAddress::LocalHost, 0);
    connect(m_server, &QTcpServer::newConnection, this, [this] {
      while (QTcpSocket* s = m_server->nextPendingConnection()) m_clients.push_back(s);
    });
    m_timer = new QTimer(this);
    m_timer->setTimerType(Qt::PreciseTimer);
    connect(m_timer, &QTimer::timeout, this, [this] {
      link::FeedbackPacket p;
      p.robot_mode = 7;
      p.reserved1 = static_cast<std::uint64_t>(comms::monotonicNs());
      const QByteArray bytes = QByteArray::fromStdString(link::encode_feedback(p));
      for (QTcpSocket* s : m_clients) {
        s->write(bytes);
        s->flush();
      }
    });
  }
  quint16 port() const { return m_server->serverPort(); }
  void start() { m_timer->start(8); }
  void stop() { m_timer->stop(); }

 private:
  QTcpServer* m_server{nullptr};
  QTimer* m_timer{nullptr};
  std::vector<QTcpSocket*> m_clients;
};

double pct(std::vector<double> v, double q) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  const auto k = static_cast<std::size_t>(std::max(0.0, std::ceil(q * static_cast<double>(v.size())) - 1.0));
  return v[std::min(k, v.size() - 1)];
}

void run(benchmark::State& state, bool busyConsumer) {
  int argc = 1;
  char name[] = "link_latency_bench";
  char* argv[] = {name, nullptr};
  QCoreApplication* app = QCoreApplication::instance();
  std::unique_ptr<QCoreApplication> owned;
  if (!app) owned = std::make_unique<QCoreApplication>(argc, argv);
  for (auto _ : state) {
    QThread serverThread;
    auto* server = new FeedbackServer;
    server->moveToThread(&serverThread);
    serverThread.start();
    QMetaObject::invokeMethod(
        server, [server] { server->setUp(); }, Qt::BlockingQueuedConnection);
    testing::FakeDobotController fake;  // dashboard and motion ports (idle)
    comms::LinkManager manager;
    comms::DobotSessionConfig cfg;
    cfg.dashboardPort = fake.dashboard.port();
    cfg.motionPort = fake.motion.port();
    cfg.feedbackPort = server->port();
    comms::DobotSession session(manager, cfg);
    std::vector<double> linkMs;
    std::vector<double> wireMs;
    QObject::connect(
        &session, &comms::DobotSession::feedbackReceived, &session, [&](const comms::DobotFeedbackSample& s) {
          const qint64 now = comms::monotonicNs();
          linkMs.push_back(static_cast<double>(now - s.receivedNs) * 1e-6);
          wireMs.push_back(static_cast<double>(now - static_cast<qint64>(s.packet.reserved1)) * 1e-6);
        });
    QTimer load;
    if (busyConsumer) {
      QObject::connect(&load, &QTimer::timeout, &session, [] {
        QElapsedTimer t;
        t.start();
        volatile double x = 0.0;
        while (t.nsecsElapsed() < 4'000'000) x = x + 1.0;
      });
      load.start(16);
    }
    session.connectSession();
    QMetaObject::invokeMethod(
        server, [server] { server->start(); }, Qt::QueuedConnection);
    QElapsedTimer t;
    t.start();
    while (t.elapsed() < 6000) QCoreApplication::processEvents(QEventLoop::WaitForMoreEvents, 50);
    QMetaObject::invokeMethod(
        server, [server] { server->stop(); }, Qt::BlockingQueuedConnection);
    load.stop();
    state.counters["packets"] = static_cast<double>(linkMs.size());
    state.counters["link_p50_ms"] = pct(linkMs, 0.5);
    state.counters["link_p95_ms"] = pct(linkMs, 0.95);
    state.counters["link_max_ms"] = pct(linkMs, 1.0);
    state.counters["wire_p50_ms"] = pct(wireMs, 0.5);
    state.counters["wire_p95_ms"] = pct(wireMs, 0.95);
    state.counters["wire_max_ms"] = pct(wireMs, 1.0);
    session.disconnectSession();
    QMetaObject::invokeMethod(
        server, [server] { delete server; }, Qt::BlockingQueuedConnection);
    serverThread.quit();
    serverThread.wait();
    if (linkMs.size() < 600) state.SkipWithError("fewer packets than expected in 6 s at 8 ms");
  }
}

void BM_FeedbackLatencyIdleConsumer(benchmark::State& state) { run(state, false); }
void BM_FeedbackLatencyBusyConsumer(benchmark::State& state) { run(state, true); }
BENCHMARK(BM_FeedbackLatencyIdleConsumer)->Iterations(1)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_FeedbackLatencyBusyConsumer)->Iterations(1)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
