#pragma once
// Internal to pickline_widgets: the outline of a workpiece kind seen from above, in its own frame
// (centre at the origin, orientation 0), from Table 3's sizes (sim::workpiece_shapes()). The 2D
// workspace view fills it, the 3D cell view extrudes it, so both draw the same shape.
// Convention at orientation 0: the PCB cable's length along x, the square's sides along x and y,
// the triangle with one side parallel to x below the centre (a vertex towards +y).
#include <vector>

#include "pickline/pick/pick_area.hpp"
#include "pickline/sim/workpiece_stream.hpp"

namespace pickline::widgets {

//! Counter-clockwise outline [mm]; circles as a regular polygon of `circleSides` corners.
[[nodiscard]] std::vector<pick::Point2> workpieceOutline(sim::WorkpieceKind kind, int circleSides = 40);
//! Height of the drawn sheet [mm] (not in Table 3: sheets 3 mm, the cable 2 mm).
[[nodiscard]] double workpieceThickness(sim::WorkpieceKind kind);
//! Colour of a kind as 0..255 RGB (white, green, the cable's amber, red, blue).
struct Rgb {
  int r, g, b;
};
[[nodiscard]] Rgb workpieceColor(sim::WorkpieceKind kind);

}  // namespace pickline::widgets
