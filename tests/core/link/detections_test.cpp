// Detection lines: valid lines, each kind of malformed line with its reason, the header, line
// numbers over CR LF, every split position, oversized lines, and format/parse round trips.
#include "pickline/link/detections.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "property_env.hpp"

namespace pickline::link {
namespace {

constexpr double kPi = 3.14159265358979323846;

TEST(Detections, ParsesAValidLine) {
  const auto p = parse_detection_line("17,white_round,-812.5,410.25,90,123456789");
  ASSERT_TRUE(p.detection.has_value());
  EXPECT_EQ(p.detection->id, 17u);
  EXPECT_EQ(p.detection->kind, "white_round");
  EXPECT_EQ(p.detection->x, -812.5);
  EXPECT_EQ(p.detection->y, 410.25);
  EXPECT_NEAR(p.detection->angle, kPi / 2, 1e-15);
  EXPECT_EQ(p.detection->encoder_count, 123456789);
  // Blanks around fields, a negative (32-bit wrapped by the sender) count.
  const auto q = parse_detection_line(" 18 , pcb_cable , 0 , -1e2 , -45.5 , -2147483648 ");
  ASSERT_TRUE(q.detection.has_value());
  EXPECT_EQ(q.detection->y, -100.0);
  EXPECT_EQ(q.detection->encoder_count, -2147483648LL);
}

struct BadLine {
  const char* line;
  DetectionError error;
  const char* field;
};

TEST(Detections, EachMalformedLineHasItsReason) {
  const BadLine cases[] = {
      {"1,a,2,3,4", DetectionError::FieldCount, ""},
      {"1,a,2,3,4,5,6", DetectionError::FieldCount, ""},
      {"-1,a,2,3,4,5", DetectionError::BadId, "id"},
      {"x,a,2,3,4,5", DetectionError::BadId, "id"},
      {"18446744073709551616,a,2,3,4,5", DetectionError::BadId, "id"},
      {"1,,2,3,4,5", DetectionError::BadKind, "kind"},
      {"1,white round,2,3,4,5", DetectionError::BadKind, "kind"},
      {"1,abcdefghijklmnopqrstuvwxyz0123456,2,3,4,5", DetectionError::BadKind, "kind"},
      {"1,a,two,3,4,5", DetectionError::BadNumber, "x_mm"},
      {"1,a,2,nan,4,5", DetectionError::BadNumber, "y_mm"},
      {"1,a,2,3,inf,5", DetectionError::BadNumber, "angle_deg"},
      {"1,a,2e7,3,4,5", DetectionError::OutOfRange, "x_mm"},
      {"1,a,2,3,4,5.5", DetectionError::BadEncoder, "encoder_count"},
      {"1,a,2,3,4,99999999999999999999", DetectionError::BadEncoder, "encoder_count"},
  };
  for (const auto& c : cases) {
    const auto p = parse_detection_line(c.line);
    ASSERT_FALSE(p.detection.has_value()) << c.line;
    ASSERT_TRUE(p.fault.has_value());
    EXPECT_EQ(p.fault->error, c.error) << c.line << ": " << p.fault->message;
    EXPECT_EQ(p.fault->field, c.field) << c.line;
    if (*c.field) {
      EXPECT_NE(p.fault->message.find(c.field), std::string::npos) << p.fault->message;
    }
  }
}

TEST(DetectionStream, CountsLinesAndSkipsTheHeader) {
  const std::string stream =
      "id,kind,x_mm,y_mm,angle_deg,encoder_count\r\n"
      "1,red_square,-800,400,0,1000\r\n"
      "\r\n"
      "garbage\r\n"
      "2,blue_triangle,-790,380,30,1500\n"
      "3,green_round,-780,420,-10,2000\r";
  for (std::size_t cut = 0; cut <= stream.size(); ++cut) {
    DetectionStreamDecoder d;
    std::vector<Detection> out;
    std::vector<DetectionFault> faults;
    d.feed(std::string_view(stream).substr(0, cut), out, faults);
    d.feed(std::string_view(stream).substr(cut), out, faults);
    ASSERT_EQ(out.size(), 3u) << cut;
    EXPECT_EQ(out[2].kind, "green_round");
    ASSERT_EQ(faults.size(), 1u);
    EXPECT_EQ(faults[0].error, DetectionError::FieldCount);
    EXPECT_EQ(faults[0].line_number, 4u);  // header, 1, blank, garbage
    EXPECT_EQ(faults[0].excerpt, "garbage");
    EXPECT_EQ(d.stats().headers, 1u);
    EXPECT_EQ(d.stats().detections, 3u);
    EXPECT_EQ(d.stats().malformed, 1u);
    EXPECT_EQ(d.stats().lines, 5u);
    EXPECT_EQ(d.stats().by_error[static_cast<std::size_t>(DetectionError::FieldCount)], 1u);
  }
}

TEST(DetectionStream, OversizedLineIsCountedAndTheNextParses) {
  DetectionStreamDecoder d;
  std::vector<Detection> out;
  std::vector<DetectionFault> faults;
  d.feed(std::string(100000, '7'), out, faults);
  EXPECT_LE(d.pending(), kDetectionMaxLine);
  d.feed("\n5,a,1,2,3,4\n", out, faults);
  ASSERT_EQ(out.size(), 1u);
  EXPECT_EQ(out[0].id, 5u);
  ASSERT_EQ(faults.size(), 1u);
  EXPECT_EQ(faults[0].error, DetectionError::TooLong);
  EXPECT_EQ(faults[0].line_number, 1u);
  EXPECT_EQ(d.stats().malformed, 1u);
}

TEST(Detections, FormatParseRoundTrip) {
  std::mt19937_64 rng(testing::property_seed());
  std::uniform_real_distribution<double> xy(-2000.0, 2000.0);
  std::uniform_real_distribution<double> a(-kPi, kPi);
  const char* kinds[] = {"white_round", "green_round", "pcb_cable", "red_square", "blue_triangle", "K-1.x"};
  DetectionStreamDecoder d;
  std::vector<Detection> sent;
  std::string stream;
  for (std::size_t k = 0; k < testing::property_cases(2000); ++k) {
    Detection det;
    det.id = rng();
    det.kind = kinds[rng() % 6];
    det.x = xy(rng);
    det.y = xy(rng);
    det.angle = a(rng);
    det.encoder_count = static_cast<std::int64_t>(rng());
    sent.push_back(det);
    stream += format_detection_line(det);
  }
  std::vector<Detection> got;
  std::vector<DetectionFault> faults;
  for (std::size_t pos = 0; pos < stream.size();) {
    const std::size_t n = 1 + rng() % 97;
    d.feed(std::string_view(stream).substr(pos, n), got, faults);
    pos += n;
  }
  ASSERT_TRUE(faults.empty());
  ASSERT_EQ(got.size(), sent.size());
  for (std::size_t i = 0; i < sent.size(); ++i) {
    EXPECT_EQ(got[i].id, sent[i].id);
    EXPECT_EQ(got[i].kind, sent[i].kind);
    EXPECT_NEAR(got[i].x, sent[i].x, 5.1e-7);
    EXPECT_NEAR(got[i].y, sent[i].y, 5.1e-7);
    EXPECT_NEAR(got[i].angle, sent[i].angle, 5.1e-7 * kPi / 180.0);
    EXPECT_EQ(got[i].encoder_count, sent[i].encoder_count);
  }
}

}  // namespace
}  // namespace pickline::link
