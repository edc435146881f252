// A tracker report on the wire: the link layer's detection line, read back by the link layer's
// parser (pickline/link/detections.hpp, a separate module) and by an independent sscanf.
#include <gtest/gtest.h>

#include <cstdio>
#include <numbers>

#include "pickline/camera/detection_line.hpp"
#include "pickline/link/detections.hpp"

namespace pc = pickline::camera;
namespace pl = pickline::link;

TEST(DetectionLine, HandValue) {
  pc::TrackReport r;
  r.id = 17;
  r.kind = pickline::sim::WorkpieceKind::RedSquare;
  r.position = {412.3456, -23.1};
  r.angle = 12.5 * std::numbers::pi / 180.0;
  r.encoder_count = -48213;
  EXPECT_EQ(pc::format_detection_line(r), "17,red_square,412.346,-23.1,12.5,-48213\n");
  r.kind.reset();
  r.position = {-0.0001, 0.0};
  r.angle = -0.00001;
  EXPECT_EQ(pc::format_detection_line(r), "17,unknown,0,0,0,-48213\n");  // never "-0"
}

TEST(DetectionLine, TheLinkDecoderReadsItBackWithinThePrintedPrecision) {
  pl::DetectionStreamDecoder decoder;
  std::string stream;
  std::vector<pc::TrackReport> sent;
  for (int i = 0; i < 200; ++i) {
    pc::TrackReport r;
    r.id = static_cast<std::uint64_t>(i) * 7919u;
    if (i % 6 != 5) r.kind = static_cast<pickline::sim::WorkpieceKind>(i % 6);
    r.position = {i * 3.14159 - 300.0, 100.0 - i * 0.777};
    r.angle = (i - 100) * 0.0123;
    r.encoder_count = 1000000LL * i - 7;
    const std::string line = pc::format_detection_line(r);
    ASSERT_EQ(line.back(), '\n');
    // Independent reading: sscanf on the text.
    unsigned long long id = 0;
    char kind[33] = {};
    double x = 0, y = 0, a = 0;
    long long count = 0;
    ASSERT_EQ(std::sscanf(line.c_str(), "%llu,%32[a-z_],%lf,%lf,%lf,%lld", &id, kind, &x, &y, &a, &count), 6) << line;
    EXPECT_EQ(id, r.id);
    EXPECT_EQ(std::string(kind), r.kind ? std::string(pickline::sim::shape_of(*r.kind).name) : "unknown");
    EXPECT_NEAR(x, r.position.x, 0.0005 + 1e-9);
    EXPECT_NEAR(y, r.position.y, 0.0005 + 1e-9);
    EXPECT_NEAR(a, r.angle * 180.0 / std::numbers::pi, 0.005 + 1e-9);
    EXPECT_EQ(count, r.encoder_count);
    stream += line;
    sent.push_back(r);
  }
  // The link layer's stream decoder (what DetectionsSession runs) takes every line, fed in
  // arbitrary chunks.
  std::vector<pl::Detection> got;
  std::vector<pl::DetectionFault> faults;
  for (std::size_t at = 0; at < stream.size(); at += 37) decoder.feed(std::string_view(stream).substr(at, 37), got, faults);
  EXPECT_TRUE(faults.empty()) << (faults.empty() ? "" : faults[0].message);
  ASSERT_EQ(got.size(), sent.size());
  for (std::size_t i = 0; i < got.size(); ++i) {
    EXPECT_EQ(got[i].id, sent[i].id);
    EXPECT_EQ(got[i].kind, sent[i].kind ? std::string(pickline::sim::shape_of(*sent[i].kind).name) : "unknown");
    EXPECT_NEAR(got[i].x, sent[i].position.x, 0.0005 + 1e-9);
    EXPECT_NEAR(got[i].y, sent[i].position.y, 0.0005 + 1e-9);
    EXPECT_NEAR(got[i].angle, sent[i].angle, 0.005 * std::numbers::pi / 180.0 + 1e-12);
    EXPECT_EQ(got[i].encoder_count, sent[i].encoder_count);
  }
  EXPECT_EQ(decoder.stats().detections, sent.size());
  EXPECT_EQ(decoder.stats().malformed, 0u);
}
