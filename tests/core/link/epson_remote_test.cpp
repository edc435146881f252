// Epson Remote Ethernet: request/reply texts, line framing (CR, LF, CR LF split anywhere),
// GetStatus flags in the order of Epson's own client (parseInt(flags, 2) with Ready = bit 0),
// error-code texts, and the Monitoring role that can never produce motion or start commands.
#include "pickline/link/epson_remote.hpp"

#include <gtest/gtest.h>

#include <bitset>
#include <random>

#include "property_env.hpp"

namespace pickline::link {
namespace {

TEST(EpsonRemote, RequestAndReplyTexts) {
  EXPECT_EQ(encode_request({"Login", {"secret"}}), "$Login,secret\r\n");
  EXPECT_EQ(encode_request({"GetStatus", {}}, LineTerminator::CR), "$GetStatus\r");
  EXPECT_EQ(encode_request({"Start", {"0"}}, LineTerminator::LF), "$Start,0\n");
  EXPECT_EQ(encode_reply({false, "Start", {}, 11}), "!Start,11\r\n");
  EXPECT_EQ(encode_reply({true, "GetStatus", {"00000000001", "0000"}, 0}), "#GetStatus,00000000001,0000\r\n");
  const auto ok = parse_reply_line("#Login");
  ASSERT_TRUE(ok.ok());
  EXPECT_TRUE(ok.value->ok);
  EXPECT_EQ(ok.value->command, "Login");
  const auto err = parse_reply_line("!GetIO,15");
  ASSERT_TRUE(err.ok());
  EXPECT_FALSE(err.value->ok);
  EXPECT_EQ(err.value->error_code, 15);
  EXPECT_FALSE(parse_reply_line("GetStatus,0").ok());
  EXPECT_FALSE(parse_reply_line("!Start").ok());
  EXPECT_FALSE(parse_reply_line("!Start,abc").ok());
  EXPECT_FALSE(parse_reply_line("#").ok());
}

TEST(EpsonRemote, ServerSideRequestParsing) {
  const auto r = parse_request_line("$Login,pass word");
  ASSERT_TRUE(r.request.has_value());
  EXPECT_EQ(r.request->command, "Login");
  EXPECT_EQ(r.request->params, std::vector<std::string>{"pass word"});
  const auto no_dollar = parse_request_line("Login,pw");
  EXPECT_FALSE(no_dollar.request.has_value());
  EXPECT_EQ(no_dollar.error_code, 10);
  EXPECT_EQ(no_dollar.command, "Login");
  EXPECT_EQ(parse_request_line("$,1").error_code, 12);
  EXPECT_EQ(parse_request_line("$Get Status").error_code, 12);
}

TEST(EpsonRemote, GetStatusFlagOrderOfEpsonsClient) {
  // Epson's client: bits = parseInt(field, 2); READY = 1<<0, RUNNING = 1<<1, ..., TEST = 1<<10.
  // Build the field from a bit mask with std::bitset (most significant character first).
  const char* names[11] = {"ready",  "running", "paused", "error", "estop", "safeguard",
                           "serror", "warning", "auto",   "teach", "test"};
  for (int bit = 0; bit < 11; ++bit) {
    const std::string field = std::bitset<11>(1u << bit).to_string();
    const auto s = parse_status_reply(*parse_reply_line("#GetStatus," + field + ",0000").value);
    ASSERT_TRUE(s.ok()) << s.error;
    const bool flags[11] = {s.value->ready,     s.value->running,   s.value->paused, s.value->error,
                            s.value->estop,     s.value->safeguard, s.value->serror, s.value->warning,
                            s.value->auto_mode, s.value->teach,     s.value->test};
    for (int j = 0; j < 11; ++j) EXPECT_EQ(flags[j], j == bit) << "bit " << bit << " flag " << names[j];
  }
  // Phase as Epson's client derives it.
  auto phase = [](const char* f) {
    return phase_of(
        *parse_status_reply(*parse_reply_line(std::string("#GetStatus,") + f + ",0000").value).value);
  };
  EXPECT_EQ(phase("00000000000"), EpsonPhase::Reset);
  EXPECT_EQ(phase("00100000001"), EpsonPhase::Ready);  // Auto + Ready
  EXPECT_EQ(phase("00000000010"), EpsonPhase::Running);
  EXPECT_EQ(phase("00000000100"), EpsonPhase::Paused);
  EXPECT_EQ(phase("00000000011"), EpsonPhase::Unknown);
  // The reversed order is available for controllers documented the other way round.
  const auto rf =
      parse_status_reply(*parse_reply_line("#GetStatus,10000000000,0042").value, EpsonFlagOrder::ReadyFirst);
  ASSERT_TRUE(rf.ok());
  EXPECT_TRUE(rf.value->ready);
  EXPECT_FALSE(rf.value->test);
  EXPECT_EQ(rf.value->error_code, 42);
}

TEST(EpsonRemote, GetStatusRoundTripAndRejects) {
  std::mt19937 rng(testing::property_seed());
  for (int k = 0; k < 500; ++k) {
    EpsonStatus s;
    bool* f[11] = {&s.ready,  &s.running, &s.paused,    &s.error, &s.estop, &s.safeguard,
                   &s.serror, &s.warning, &s.auto_mode, &s.teach, &s.test};
    for (auto* p : f) *p = (rng() & 1) != 0;
    s.error_code = static_cast<int>(rng() % 10000);
    for (const auto order : {EpsonFlagOrder::TestFirst, EpsonFlagOrder::ReadyFirst}) {
      const EpsonReply reply{true, "GetStatus", format_status_fields(s, order), 0};
      const auto back = parse_status_reply(
          *parse_reply_line(encode_reply(reply).substr(0, encode_reply(reply).size() - 2)).value, order);
      ASSERT_TRUE(back.ok()) << back.error;
      EXPECT_EQ(*back.value, s);
    }
  }
  auto bad = [](const std::string& line) { return !parse_status_reply(*parse_reply_line(line).value).ok(); };
  EXPECT_TRUE(bad("#GetStatus,0000000000,0000"));    // 10 flags
  EXPECT_TRUE(bad("#GetStatus,000000000001,0000"));  // 12 flags
  EXPECT_TRUE(bad("#GetStatus,0000000000x,0000"));
  EXPECT_TRUE(bad("#GetStatus,00000000001,000"));
  EXPECT_TRUE(bad("#GetStatus,00000000001,00a0"));
  EXPECT_TRUE(bad("#GetStatus,00000000001"));
  EXPECT_TRUE(bad("!GetStatus,11"));
  EXPECT_TRUE(bad("#GetIO,1"));
}

TEST(EpsonRemote, ErrorCodeTextsFromTheShippedTable) {
  EXPECT_EQ(remote_error_codes(), (std::vector<int>{10, 11, 12, 13, 14, 15, 19, 20, 21, 98, 99}));
  EXPECT_EQ(remote_error_text(11), "Remote command is wrong, or Login is not executed");
  EXPECT_EQ(remote_error_text(13), "Login command password is wrong");
  EXPECT_EQ(remote_error_text(99), "System error, or communication error");
  EXPECT_EQ(remote_error_text(42), "unknown remote command error 42");
}

TEST(EpsonRemote, ErrorMessageReplyKeepsCommas) {
  const auto m = parse_error_message_reply(*parse_reply_line("#GetErrMsg,Motor overload, joint 1").value);
  ASSERT_TRUE(m.ok());
  EXPECT_EQ(*m.value, "Motor overload, joint 1");
}

TEST(LineDecoder, EveryTerminatorSplitAnywhere) {
  const std::string stream = "#Login\r\n#GetStatus,00000000001,0000\r!Start,11\n#Logout\r\n";
  for (std::size_t cut = 0; cut <= stream.size(); ++cut) {
    LineDecoder d;
    DecodeBatch<std::string> out;
    d.feed(std::string_view(stream).substr(0, cut), out);
    d.feed(std::string_view(stream).substr(cut), out);
    ASSERT_EQ(out.messages,
              (std::vector<std::string>{"#Login", "#GetStatus,00000000001,0000", "!Start,11", "#Logout"}))
        << cut;
    EXPECT_TRUE(out.faults.empty());
  }
}

TEST(LineDecoder, OversizedLineIsDroppedBounded) {
  LineDecoder d(32);
  DecodeBatch<std::string> out;
  d.feed(std::string(10000, 'x'), out);
  EXPECT_LE(d.pending(), 33u);
  d.feed("\r\n#Login\r\n", out);
  ASSERT_EQ(out.messages, std::vector<std::string>{"#Login"});
  ASSERT_EQ(out.faults.size(), 1u);
  EXPECT_EQ(out.faults[0].kind, FaultKind::Oversized);
  EXPECT_EQ(out.faults[0].dropped, 10000u);
}

TEST(EpsonRoles, MonitoringNeverProducesMotionOrStart) {
  for (const char* c : {"Start",
                        "Stop",
                        "Pause",
                        "Continue",
                        "Reset",
                        "SetMotorsOn",
                        "SetMotorsOff",
                        "Home",
                        "Execute",
                        "Abort",
                        "SetIO",
                        "SetVariable",
                        "SetCurRobot",
                        "getStatus",
                        "Getstatus",
                        "Get",
                        "",
                        "Login2",
                        "GetStatus\r\n$Start",
                        "Get$Start"}) {
    EXPECT_FALSE(permitted(EpsonRole::Monitoring, c)) << c;
    EXPECT_FALSE(encode_request_as(EpsonRole::Monitoring, {c, {}}).has_value()) << c;
  }
  for (const char* c : {"Login", "Logout", "GetStatus", "GetErrMsg", "GetIO", "GetCurRobot", "GetVariable"})
    EXPECT_TRUE(permitted(EpsonRole::Monitoring, c)) << c;
  // A parameter cannot smuggle a second line.
  EXPECT_FALSE(encode_request_as(EpsonRole::Monitoring, {"GetIO", {"1\r\n$Start,0"}}).has_value());
  EXPECT_TRUE(encode_request_as(EpsonRole::Operator, {"Start", {"0"}}).has_value());
  // Property: whatever the name, a permitted Monitoring request starts with $Get, $Login or $Logout.
  std::mt19937 rng(testing::property_seed());
  const std::string alphabet = "GetStarLognuopsMIVbl$,\r\n ";
  for (std::size_t k = 0; k < testing::property_cases(20000); ++k) {
    std::string name;
    const std::size_t n = rng() % 12;
    for (std::size_t i = 0; i < n; ++i) name.push_back(alphabet[rng() % alphabet.size()]);
    const auto text = encode_request_as(EpsonRole::Monitoring, {name, {}});
    if (!text) continue;
    EXPECT_TRUE(text->rfind("$Get", 0) == 0 || *text == "$Login\r\n" || *text == "$Logout\r\n") << *text;
    EXPECT_EQ(text->find_first_of("\r\n"), text->size() - 2) << *text;
  }
}

}  // namespace
}  // namespace pickline::link
