// The detection line `id,kind,x_mm,y_mm,angle_deg,encoder_count` (controller-link issue).
#include "pickline/camera/detection_line.hpp"

#include <fmt/format.h>

#include <cmath>
#include <numbers>

#include "pickline/camera/workpiece_geometry.hpp"

namespace pickline::camera {

namespace {
// Rounds to the printed precision first so that a printed "-0.000" never appears.
double tidy(double v, double quantum) {
  const double r = std::round(v / quantum) * quantum;
  return r == 0.0 ? 0.0 : r;
}
}  // namespace

std::string format_detection_line(const TrackReport& report) {
  return fmt::format("{},{},{:.3f},{:.3f},{:.2f},{}\n", report.id, kind_name(report.kind),
                     tidy(report.position.x, 0.001), tidy(report.position.y, 0.001),
                     tidy(report.angle * 180.0 / std::numbers::pi, 0.01), report.encoder_count);
}

}  // namespace pickline::camera
