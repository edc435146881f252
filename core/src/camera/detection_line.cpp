// A tracker report as the link layer's detection `id,kind,x_mm,y_mm,angle_deg,encoder_count`
// (the wire format is the link codec's: pickline/link/detections.hpp).
#include "pickline/camera/detection_line.hpp"

#include <cmath>
#include <numbers>

#include "pickline/camera/workpiece_geometry.hpp"

namespace pickline::camera {

namespace {
// Rounds to the quantum; a rounded zero is +0 (never "-0" on the wire).
double tidy(double v, double quantum) {
  const double r = std::round(v / quantum) * quantum;
  return r == 0.0 ? 0.0 : r;
}
constexpr double kDeg = std::numbers::pi / 180.0;
}  // namespace

link::Detection to_link_detection(const TrackReport& report) {
  link::Detection d;
  d.id = report.id;
  d.kind = std::string(kind_name(report.kind));
  d.x = tidy(report.position.x, 0.001);
  d.y = tidy(report.position.y, 0.001);
  d.angle = tidy(report.angle / kDeg, 0.01) * kDeg;
  d.encoder_count = report.encoder_count;
  return d;
}

std::string format_detection_line(const TrackReport& report) {
  return link::format_detection_line(to_link_detection(report));
}

}  // namespace pickline::camera
