#pragma once
//! \file The detection line a smart camera sends per workpiece (controller-link issue):
//! `id,kind,x_mm,y_mm,angle_deg,encoder_count` — position in the belt frame at exposure, angle in
//! degrees, encoder count latched at exposure, one line per workpiece, '\n' terminated.
//! This formatter is the one place the vision side writes it (the link codec replaces it later).

#include <string>

#include "pickline/camera/tracker.hpp"

namespace pickline::camera {

//! The line for one report, with its trailing '\n' (x, y to 0.001 mm, angle to 0.01 deg).
[[nodiscard]] std::string format_detection_line(const TrackReport& report);

}  // namespace pickline::camera
