// EpsonSession against a Remote Ethernet peer on loopback (the codec's server side): login,
// status polling, error code -> GetErrMsg text, replies split into single bytes, a monitor that
// never sends motion or start commands, operator actions when allowed, '!' errors, silence and
// disconnect.
#include <gtest/gtest.h>

#include "EpsonSession.h"
#include "link_test_support.h"

namespace pickline::comms {
namespace {

using pickline::testing::LoopbackPeer;
using pickline::testing::pump;
using pickline::testing::waitFor;

// An Epson controller's Remote Ethernet port, as far as the session needs it.
struct FakeEpson : QObject {
  LoopbackPeer peer;
  link::LineDecoder lines;
  std::vector<std::string> received;  // every request line
  std::string password{"secret"};
  link::EpsonStatus status;
  std::string errorMessage{"Motor overload, joint 1"};
  bool byteByByte{false};
  bool silent{false};
  bool forgetLogin{false};  // answer the next GetStatus with !GetStatus,11
  std::mt19937 rng{3};

  FakeEpson() {
    status.ready = true;
    status.auto_mode = true;
    peer.onData = [this](QTcpSocket*, const QByteArray& data) {
      link::DecodeBatch<std::string> batch;
      lines.feed(std::string_view(data.constData(), static_cast<std::size_t>(data.size())), batch);
      for (const auto& l : batch.messages) {
        received.push_back(l);
        if (!silent) answer(l);
      }
    };
  }
  void answer(const std::string& line) {
    const auto r = link::parse_request_line(line);
    link::EpsonReply reply;
    if (!r.request) {
      reply = {false, r.command, {}, r.error_code};
    } else {
      const auto& cmd = r.request->command;
      reply.command = cmd;
      if (cmd == "Login") {
        if (r.request->params != std::vector<std::string>{password}) reply = {false, cmd, {}, 13};
      } else if (cmd == "GetStatus") {
        if (forgetLogin) {
          forgetLogin = false;
          reply = {false, cmd, {}, 11};
        } else {
          reply.fields = link::format_status_fields(status);
        }
      } else if (cmd == "GetErrMsg") {
        reply.fields = {errorMessage};
      } else if (cmd == "Start") {
        status.running = true;
        status.ready = false;
      }
    }
    const QByteArray text = QByteArray::fromStdString(link::encode_reply(reply));
    if (byteByByte)
      peer.sendSplit(text, rng, 1);
    else
      peer.send(text);
  }
  bool sawOnlyMonitoring() const {
    for (const auto& l : received)
      if (!(l.rfind("$Login", 0) == 0 || l.rfind("$Get", 0) == 0)) return false;
    return true;
  }
};

EpsonSessionConfig configFor(const FakeEpson& fake) {
  EpsonSessionConfig c;
  c.port = fake.peer.port();
  c.password = QStringLiteral("secret");
  c.pollPeriodMs = 30;
  c.requestTimeoutMs = 300;
  c.backoff.initial_delay = 0.05;
  return c;
}

struct Events : QObject {
  int logins{0};
  std::vector<link::EpsonStatus> statuses;
  std::vector<std::pair<int, QString>> errors;
  std::vector<std::tuple<QString, int, QString>> failures;
  QStringList refused;
  std::vector<std::pair<int, QString>> loginFailures;
  void attach(EpsonSession& s) {
    connect(&s, &EpsonSession::loggedIn, this, [this] { ++logins; });
    connect(&s, &EpsonSession::statusChanged, this,
            [this](const link::EpsonStatus& st) { statuses.push_back(st); });
    connect(&s, &EpsonSession::errorChanged, this,
            [this](int c, const QString& t) { errors.emplace_back(c, t); });
    connect(&s, &EpsonSession::commandFailed, this,
            [this](const QString& c, int code, const QString& t) { failures.emplace_back(c, code, t); });
    connect(&s, &EpsonSession::actionRefused, this,
            [this](const QString& c, const QString&) { refused << c; });
    connect(&s, &EpsonSession::loginFailed, this,
            [this](int c, const QString& t) { loginFailures.emplace_back(c, t); });
  }
};

TEST(EpsonSession, LogsInPollsAndReadsTheErrorText) {
  for (const bool split : {false, true}) {
    FakeEpson fake;
    fake.byteByByte = split;
    LinkManager manager;
    EpsonSession session(manager, configFor(fake));
    Events ev;
    ev.attach(session);
    session.connectSession();
    ASSERT_TRUE(waitFor([&] { return ev.logins == 1 && session.hasStatus(); }));
    EXPECT_EQ(fake.received.front(), "$Login,secret");
    EXPECT_TRUE(session.status().ready);
    EXPECT_TRUE(session.status().auto_mode);
    EXPECT_EQ(link::phase_of(session.status()), link::EpsonPhase::Ready);
    // An error appears: the session asks for its text once.
    fake.status.error = true;
    fake.status.error_code = 4001;
    ASSERT_TRUE(waitFor([&] { return !ev.errors.empty(); }));
    EXPECT_EQ(ev.errors.front(), std::make_pair(4001, QStringLiteral("Motor overload, joint 1")));
    pump(150);
    int errMsgRequests = 0;
    for (const auto& l : fake.received) errMsgRequests += l == "$GetErrMsg,4001" ? 1 : 0;
    EXPECT_EQ(errMsgRequests, 1);
    // It clears.
    fake.status.error = false;
    fake.status.error_code = 0;
    ASSERT_TRUE(waitFor([&] { return ev.errors.size() == 2; }));
    EXPECT_EQ(ev.errors.back().first, 0);
    EXPECT_GE(session.statusPolls(), 5u);
    EXPECT_TRUE(fake.sawOnlyMonitoring());
    EXPECT_GE(session.link()->statistics().rttSamples, 5u);
  }
}

TEST(EpsonSession, MonitorNeverSendsMotionOrStart) {
  FakeEpson fake;
  LinkManager manager;
  EpsonSession session(manager, configFor(fake));  // allowOperatorActions is off by default
  Events ev;
  ev.attach(session);
  session.connectSession();
  ASSERT_TRUE(waitFor([&] { return ev.logins == 1; }));
  EXPECT_FALSE(session.start(1));
  EXPECT_FALSE(session.stop());
  EXPECT_FALSE(session.pause());
  EXPECT_FALSE(session.continueRun());
  EXPECT_FALSE(session.reset());
  EXPECT_FALSE(session.setMotors(true));
  EXPECT_EQ(ev.refused, (QStringList{"Start", "Stop", "Pause", "Continue", "Reset", "SetMotorsOn"}));
  pump(200);
  EXPECT_TRUE(fake.sawOnlyMonitoring());
  EXPECT_FALSE(fake.status.running);
}

TEST(EpsonSession, OperatorActionsWhenAllowed) {
  FakeEpson fake;
  LinkManager manager;
  EpsonSessionConfig cfg = configFor(fake);
  cfg.allowOperatorActions = true;
  EpsonSession session(manager, cfg);
  Events ev;
  ev.attach(session);
  session.connectSession();
  ASSERT_TRUE(waitFor([&] { return ev.logins == 1; }));
  EXPECT_TRUE(session.start(2));
  ASSERT_TRUE(waitFor([&] { return session.hasStatus() && session.status().running; }));
  EXPECT_NE(std::find(fake.received.begin(), fake.received.end(), "$Start,2"), fake.received.end());
  EXPECT_EQ(link::phase_of(session.status()), link::EpsonPhase::Running);
}

TEST(EpsonSession, WrongPasswordAndErrorReplies) {
  FakeEpson fake;
  fake.password = "other";
  LinkManager manager;
  EpsonSession session(manager, configFor(fake));
  Events ev;
  ev.attach(session);
  session.connectSession();
  ASSERT_TRUE(waitFor([&] { return !ev.loginFailures.empty(); }));
  EXPECT_EQ(ev.loginFailures.front().first, 13);
  EXPECT_EQ(ev.loginFailures.front().second, QStringLiteral("Login command password is wrong"));
  EXPECT_FALSE(session.isLoggedIn());
  pump(100);
  EXPECT_EQ(fake.received.size(), 1u);  // no polling without a login
}

TEST(EpsonSession, ForgottenLoginIsRenewed) {
  FakeEpson fake;
  LinkManager manager;
  EpsonSession session(manager, configFor(fake));
  Events ev;
  ev.attach(session);
  session.connectSession();
  ASSERT_TRUE(waitFor([&] { return ev.logins == 1 && session.hasStatus(); }));
  fake.forgetLogin = true;
  ASSERT_TRUE(waitFor([&] { return ev.logins == 2; }));
  ASSERT_FALSE(ev.failures.empty());
  EXPECT_EQ(std::get<1>(ev.failures.front()), 11);
  EXPECT_EQ(std::get<2>(ev.failures.front()),
            QStringLiteral("Remote command is wrong, or Login is not executed"));
}

TEST(EpsonSession, SilenceTimesOutAndReconnects) {
  FakeEpson fake;
  LinkManager manager;
  EpsonSession session(manager, configFor(fake));
  Events ev;
  ev.attach(session);
  session.connectSession();
  ASSERT_TRUE(waitFor([&] { return ev.logins == 1 && session.hasStatus(); }));
  fake.silent = true;
  ASSERT_TRUE(waitFor([&] { return !ev.failures.empty(); }, 2000));
  EXPECT_TRUE(std::get<2>(ev.failures.front()).contains(QStringLiteral("no reply within 300 ms")));
  fake.silent = false;
  ASSERT_TRUE(waitFor([&] { return ev.logins == 2 && fake.peer.accepted() == 2; }, 3000));
}

TEST(EpsonSession, PeerDisconnectThenLoginAgain) {
  FakeEpson fake;
  LinkManager manager;
  EpsonSession session(manager, configFor(fake));
  Events ev;
  ev.attach(session);
  session.connectSession();
  ASSERT_TRUE(waitFor([&] { return ev.logins == 1; }));
  fake.peer.closeClients();
  ASSERT_TRUE(waitFor([&] { return ev.logins == 2; }, 3000));
  EXPECT_EQ(fake.peer.accepted(), 2);
}

}  // namespace
}  // namespace pickline::comms
