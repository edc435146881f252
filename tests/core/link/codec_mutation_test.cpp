// Seeded random mutation fuzz of every codec, bounded in cases (PICKLINE_SEED, PICKLINE_CASES;
// default 300 to 1000 streams per codec). Valid streams cut at random points decode to exactly what was
// sent; mutated streams (flipped, inserted, deleted, duplicated, truncated bytes) never crash,
// never grow a decoder beyond its bound, account for every byte, and whatever they decode still
// re-encodes and re-parses to itself. The libFuzzer harnesses in tests/fuzz/ do the same without
// a case bound (scripts/fuzz.sh).
#include <gtest/gtest.h>

#include <random>

#include "pickline/link/detections.hpp"
#include "pickline/link/dobot_commands.hpp"
#include "pickline/link/dobot_feedback.hpp"
#include "pickline/link/dobot_status.hpp"
#include "pickline/link/dobot_text.hpp"
#include "pickline/link/encoder.hpp"
#include "pickline/link/epson_remote.hpp"
#include "property_env.hpp"

namespace pickline::link {
namespace {

using Rng = std::mt19937_64;

std::string mutate(std::string s, Rng& rng) {
  const int edits = 1 + static_cast<int>(rng() % 8);
  for (int e = 0; e < edits && !s.empty(); ++e) {
    const std::size_t pos = rng() % s.size();
    switch (rng() % 6) {
      case 0:
        s[pos] = static_cast<char>(rng());
        break;  // flip
      case 1:
        s.insert(pos, 1, static_cast<char>(rng()));
        break;  // insert
      case 2:
        s.erase(pos, 1 + rng() % 16);
        break;  // delete
      case 3:
        s.insert(pos, s.substr(pos, 1 + rng() % 64));
        break;  // duplicate
      case 4:
        s.resize(pos);
        break;  // truncate
      case 5:
        s.insert(pos, std::string(1 + rng() % 3000, static_cast<char>(rng())));
        break;  // flood
    }
  }
  return s;
}

template <class Feed>
void feed_in_chunks(const std::string& s, Rng& rng, Feed&& feed) {
  for (std::size_t pos = 0; pos < s.size();) {
    const std::size_t n = 1 + rng() % (rng() % 4 == 0 ? 3000 : 40);
    feed(std::string_view(s).substr(pos, n));
    pos += n;
  }
}

std::string random_token(Rng& rng, std::size_t max) {
  static const std::string chars = "abcXYZ019_-.+={}[](), ;$#!\r\n";
  std::string t;
  for (std::size_t i = 0, n = rng() % max; i < n; ++i) t.push_back(chars[rng() % chars.size()]);
  return t;
}

DobotCall random_call(Rng& rng) {
  DobotCall c;
  c.command = static_cast<DobotCommand>(rng() % kDobotCommandCount);
  c.ratio = static_cast<int>(rng() % 120);
  c.index = static_cast<int>(rng() % 20);
  c.target = {static_cast<double>(rng() % 2000) - 1000.0, 0.5, -3.25, 0.1};
  return c;
}

bool allowed_error_id(int id) {
  return id == 0 || id == -10000 || id == -20000 || (id <= -30001 && id >= -39999) ||
         (id <= -40001 && id >= -49999);
}

TEST(CodecMutation, DobotRequests) {
  Rng rng(testing::property_seed());
  for (std::size_t k = 0; k < testing::property_cases(1000); ++k) {
    std::vector<DobotRequest> sent;
    std::string stream;
    for (int i = 0, n = 1 + static_cast<int>(rng() % 20); i < n; ++i) {
      sent.push_back(encode_call(random_call(rng)));
      stream += encode_request(sent.back());
      if (rng() % 3 == 0) stream += "\r\n";
    }
    {
      DobotRequestDecoder d;
      DecodeBatch<DobotRequest> out;
      feed_in_chunks(stream, rng, [&](std::string_view b) { d.feed(b, out); });
      ASSERT_EQ(out.messages.size(), sent.size());
      for (std::size_t i = 0; i < sent.size(); ++i) {
        EXPECT_EQ(out.messages[i].name, sent[i].name);
        EXPECT_EQ(out.messages[i].params, sent[i].params);
      }
    }
    const std::string bad = mutate(stream, rng);
    DobotRequestDecoder d(256);
    DecodeBatch<DobotRequest> out;
    feed_in_chunks(bad, rng, [&](std::string_view b) {
      d.feed(b, out);
      ASSERT_LE(d.pending(), 256u);
    });
    EXPECT_EQ(d.stats().bytes, bad.size());
    EXPECT_LE(d.stats().dropped_bytes, bad.size());
    for (const auto& m : out.messages) {
      const auto again = parse_request(encode_request(m));
      ASSERT_TRUE(again.ok()) << m.text;
      EXPECT_EQ(again.value->params, m.params);
      for (const auto port : {DobotPort::Dashboard, DobotPort::Motion}) {
        const auto call = parse_call(m, port);
        EXPECT_TRUE(allowed_error_id(call.check.error_id)) << m.text << " -> " << call.check.error_id;
        if (call.check.ok()) {
          EXPECT_TRUE(check_call(call.call).ok()) << m.text;
        }
      }
    }
  }
}

TEST(CodecMutation, DobotReplies) {
  Rng rng(testing::property_seed() + 1);
  for (std::size_t k = 0; k < testing::property_cases(1000); ++k) {
    std::vector<DobotReply> sent;
    std::string stream;
    for (int i = 0, n = 1 + static_cast<int>(rng() % 20); i < n; ++i) {
      DobotReply r;
      r.error_id = static_cast<int>(rng() % 3) == 0 ? -40000 - static_cast<int>(rng() % 9) : 0;
      switch (rng() % 4) {
        case 0:
          r.values = "";
          break;
        case 1:
          r.values = format_pose_values({1.5, -2.0, 3.0, 0.5});
          break;
        case 2:
          r.values = format_alarm_ids(DobotAlarmIds{{-2, 17}, {{}, {5}}});
          break;
        default:
          r.values = std::to_string(rng() % 12);
          break;
      }
      r.echo = encode_request(encode_call(random_call(rng)));
      sent.push_back(r);
      stream += encode_reply(r);
    }
    {
      DobotReplyDecoder d;
      DecodeBatch<DobotReply> out;
      feed_in_chunks(stream, rng, [&](std::string_view b) { d.feed(b, out); });
      ASSERT_EQ(out.messages, sent);
    }
    const std::string bad = mutate(stream, rng);
    DobotReplyDecoder d(512);
    DecodeBatch<DobotReply> out;
    feed_in_chunks(bad, rng, [&](std::string_view b) {
      d.feed(b, out);
      ASSERT_LE(d.pending(), 512u);
    });
    EXPECT_EQ(d.stats().bytes, bad.size());
    for (const auto& m : out.messages) {
      const auto again = parse_reply(encode_reply(m));
      ASSERT_TRUE(again.ok());
      EXPECT_EQ(*again.value, m);
      (void)parse_pose_reply(m);
      (void)parse_angle_reply(m);
      (void)parse_error_id_reply(m);
      (void)parse_robot_mode_reply(m);
      (void)parse_di_reply(m);
      (void)describe_error_id(m.error_id);
    }
  }
}

TEST(CodecMutation, DobotFeedback) {
  Rng rng(testing::property_seed() + 2);
  for (std::size_t k = 0; k < testing::property_cases(300); ++k) {
    std::vector<FeedbackPacket> sent;
    std::string stream;
    for (int i = 0, n = 1 + static_cast<int>(rng() % 6); i < n; ++i) {
      FeedbackPacket p;
      p.robot_mode = rng() % 12;
      p.q_actual[0] = static_cast<double>(rng() % 1000);
      p.digital_inputs = rng();
      sent.push_back(p);
      stream += encode_feedback(p);
    }
    {
      FeedbackStreamDecoder d;
      DecodeBatch<FeedbackPacket> out;
      feed_in_chunks(stream, rng, [&](std::string_view b) { d.feed(b, out); });
      ASSERT_EQ(out.messages, sent);
    }
    const std::string bad = mutate(stream, rng);
    FeedbackStreamDecoder d;
    DecodeBatch<FeedbackPacket> out;
    feed_in_chunks(bad, rng, [&](std::string_view b) {
      d.feed(b, out);
      ASSERT_LE(d.pending(), kFeedbackPacketSize);
    });
    EXPECT_EQ(d.stats().bytes, bad.size());
    for (const auto& p : out.messages) {
      EXPECT_EQ(p.message_size, kFeedbackPacketSize);
      EXPECT_EQ(p.test_value, kFeedbackTestValue);
      (void)to_robot_state(p);
    }
  }
}

TEST(CodecMutation, EpsonLines) {
  Rng rng(testing::property_seed() + 3);
  for (std::size_t k = 0; k < testing::property_cases(1000); ++k) {
    std::vector<std::string> sent;
    std::string stream;
    for (int i = 0, n = 1 + static_cast<int>(rng() % 20); i < n; ++i) {
      EpsonStatus s;
      s.ready = (rng() & 1) != 0;
      s.error_code = static_cast<int>(rng() % 10000);
      const EpsonReply r = rng() % 2 ? EpsonReply{true, "GetStatus", format_status_fields(s), 0}
                                     : EpsonReply{false, "Start", {}, static_cast<int>(10 + rng() % 90)};
      const auto term = static_cast<LineTerminator>(rng() % 3);
      const std::string line = encode_reply(r, term);
      sent.push_back(line.substr(0, line.size() - terminator_text(term).size()));
      stream += line;
    }
    {
      LineDecoder d;
      DecodeBatch<std::string> out;
      feed_in_chunks(stream, rng, [&](std::string_view b) { d.feed(b, out); });
      ASSERT_EQ(out.messages, sent);
    }
    const std::string bad = mutate(stream, rng);
    LineDecoder d(128);
    DecodeBatch<std::string> out;
    feed_in_chunks(bad, rng, [&](std::string_view b) {
      d.feed(b, out);
      ASSERT_LE(d.pending(), 129u);
    });
    for (const auto& line : out.messages) {
      EXPECT_EQ(line.find_first_of("\r\n"), std::string::npos);
      const auto reply = parse_reply_line(line);
      if (reply.ok()) {
        (void)parse_status_reply(*reply.value);
        (void)parse_status_reply(*reply.value, EpsonFlagOrder::ReadyFirst);
        (void)parse_error_message_reply(*reply.value);
        (void)remote_error_text(reply.value->error_code);
      }
      const auto request = parse_request_line(line);
      if (request.request) {
        EXPECT_EQ(request.error_code, 0);
        const auto text = encode_request_as(EpsonRole::Monitoring, *request.request);
        if (text) {
          EXPECT_TRUE(permitted(EpsonRole::Monitoring, request.request->command));
        }
      } else {
        EXPECT_TRUE(request.error_code == 10 || request.error_code == 12);
      }
    }
  }
}

TEST(CodecMutation, Detections) {
  Rng rng(testing::property_seed() + 4);
  for (std::size_t k = 0; k < testing::property_cases(600); ++k) {
    std::vector<Detection> sent;
    std::string stream;
    for (int i = 0, n = 1 + static_cast<int>(rng() % 30); i < n; ++i) {
      Detection d;
      d.id = rng();
      d.kind = "kind" + std::to_string(rng() % 5);
      d.x = static_cast<double>(rng() % 100000) / 64.0;
      d.y = -static_cast<double>(rng() % 1000) / 8.0;
      d.angle = 0.5;
      d.encoder_count = static_cast<std::int64_t>(rng());
      sent.push_back(d);
      stream += format_detection_line(d);
    }
    {
      DetectionStreamDecoder dec;
      std::vector<Detection> got;
      std::vector<DetectionFault> faults;
      feed_in_chunks(stream, rng, [&](std::string_view b) { dec.feed(b, got, faults); });
      ASSERT_TRUE(faults.empty());
      ASSERT_EQ(got.size(), sent.size());
      for (std::size_t i = 0; i < got.size(); ++i) {
        EXPECT_EQ(got[i].id, sent[i].id);
        EXPECT_EQ(got[i].x, sent[i].x);  // multiples of 1/64: exact in 6 decimals
        EXPECT_EQ(got[i].encoder_count, sent[i].encoder_count);
      }
    }
    const std::string bad = mutate(stream, rng) + "\n";
    DetectionStreamDecoder dec;
    std::vector<Detection> got;
    std::vector<DetectionFault> faults;
    feed_in_chunks(bad, rng, [&](std::string_view b) {
      dec.feed(b, got, faults);
      ASSERT_LE(dec.pending(), kDetectionMaxLine);
    });
    const auto& st = dec.stats();
    EXPECT_EQ(st.detections + st.malformed + st.headers, st.lines);
    EXPECT_EQ(st.detections, got.size());
    EXPECT_EQ(st.malformed, faults.size());
    for (const auto& d : got) {
      const auto again =
          parse_detection_line(format_detection_line(d).substr(0, format_detection_line(d).size() - 1));
      ASSERT_TRUE(again.detection.has_value()) << format_detection_line(d);
      EXPECT_EQ(again.detection->id, d.id);
    }
  }
}

TEST(CodecMutation, TextInputsNeverCrashTheParsers) {
  Rng rng(testing::property_seed() + 5);
  for (std::size_t k = 0; k < testing::property_cases(3000); ++k) {
    const std::string t = random_token(rng, 40);
    (void)parse_request(t);
    (void)parse_reply(t);
    (void)split_top_level(t);
    (void)parse_number(t);
    (void)parse_alarm_ids(t);
    (void)parse_detection_line(t);
    (void)parse_reply_line(t);
    (void)parse_request_line(t);
    (void)permitted(EpsonRole::Monitoring, t);
    DobotRequest r{"MovL", {t, t, t, t, t}, ""};
    EXPECT_TRUE(allowed_error_id(parse_call(r, DobotPort::Motion).check.error_id));
  }
}

}  // namespace
}  // namespace pickline::link
