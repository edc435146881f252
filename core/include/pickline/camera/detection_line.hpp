#pragma once
//! \file A tracker report as the controller-link layer's detection (pickline/link/detections.hpp):
//! `id,kind,x_mm,y_mm,angle_deg,encoder_count` — position in the belt frame at exposure, angle in
//! degrees on the wire, encoder count latched at exposure, one line per workpiece. The wire format
//! is the link codec's (link::format_detection_line); this is only the mapping onto it, so what the
//! vision side sends is exactly what DetectionsSession (app/link) decodes.

#include <string>

#include "pickline/camera/tracker.hpp"
#include "pickline/link/detections.hpp"

namespace pickline::camera {

//! The link detection of one report: id, kind name ("unknown" without a kind), x and y rounded to
//! 0.001 mm and the angle to 0.01 deg (the detector's accuracy is far coarser; the rounding keeps
//! the lines short and never prints "-0"), the latched encoder count.
[[nodiscard]] link::Detection to_link_detection(const TrackReport& report);

//! The wire line of one report with its trailing '\n':
//! link::format_detection_line(to_link_detection(report)).
[[nodiscard]] std::string format_detection_line(const TrackReport& report);

}  // namespace pickline::camera
