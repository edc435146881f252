// The detection line `id,kind,x_mm,y_mm,angle_deg,encoder_count`, read back by an independent
// parser (sscanf).
#include <gtest/gtest.h>

#include <cstdio>
#include <numbers>

#include "pickline/camera/detection_line.hpp"

namespace pc = pickline::camera;

TEST(DetectionLine, HandValue) {
  pc::TrackReport r;
  r.id = 17;
  r.kind = pickline::sim::WorkpieceKind::RedSquare;
  r.position = {412.3456, -23.1};
  r.angle = 12.5 * std::numbers::pi / 180.0;
  r.encoder_count = -48213;
  EXPECT_EQ(pc::format_detection_line(r), "17,red_square,412.346,-23.100,12.50,-48213\n");
  r.kind.reset();
  r.position = {-0.0001, 0.0};
  r.angle = -0.00001;
  EXPECT_EQ(pc::format_detection_line(r), "17,unknown,0.000,0.000,0.00,-48213\n");  // never "-0.000"
}

TEST(DetectionLine, ParsesBackWithinThePrintedPrecision) {
  for (int i = 0; i < 200; ++i) {
    pc::TrackReport r;
    r.id = static_cast<std::uint64_t>(i) * 7919u;
    r.kind = static_cast<pickline::sim::WorkpieceKind>(i % 5);
    r.position = {i * 3.14159 - 300.0, 100.0 - i * 0.777};
    r.angle = (i - 100) * 0.0123;
    r.encoder_count = 1000000LL * i - 7;
    const std::string line = pc::format_detection_line(r);
    unsigned long long id = 0;
    char kind[32] = {};
    double x = 0, y = 0, a = 0;
    long long count = 0;
    ASSERT_EQ(std::sscanf(line.c_str(), "%llu,%31[a-z_],%lf,%lf,%lf,%lld\n", &id, kind, &x, &y, &a, &count), 6) << line;
    EXPECT_EQ(id, r.id);
    EXPECT_EQ(std::string(kind), std::string(pickline::sim::shape_of(*r.kind).name));
    EXPECT_NEAR(x, r.position.x, 0.0005);
    EXPECT_NEAR(y, r.position.y, 0.0005);
    EXPECT_NEAR(a, r.angle * 180.0 / std::numbers::pi, 0.005);
    EXPECT_EQ(count, r.encoder_count);
    EXPECT_EQ(line.back(), '\n');
  }
}
