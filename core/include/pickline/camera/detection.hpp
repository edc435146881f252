#pragma once
//! \file What the detector reports for one workpiece in one frame (plain data: no OpenCV). The
//! pixel fields are always set; the belt fields only with a calibration. Frames: frames.hpp.

#include <optional>
#include <string_view>
#include <vector>

#include "pickline/camera/frames.hpp"
#include "pickline/sim/line_simulation.hpp"

namespace pickline::camera {

//! Shape class of a blob, decided before the kind (mono frames without a calibration stop here).
enum class Shape {
  Round,      //!< a disc
  Rectangle,  //!< an elongated rectangle (the PCB cable)
  Square,     //!< a square
  Triangle,   //!< an equilateral triangle
  Other,      //!< none of the above (touching pieces, debris, a cut piece)
};

//! "round", "rectangle", "square", "triangle", "other".
[[nodiscard]] std::string_view to_string(Shape shape) noexcept;
//! Rotation that maps the shape onto itself [rad]: 0 (round: any), pi, pi/2, 2 pi/3; 2 pi for Other.
[[nodiscard]] double shape_symmetry(Shape shape) noexcept;

//! One detected workpiece in one frame.
struct Detection {
  std::optional<sim::WorkpieceKind> kind;  //!< the kind, nullopt = "unknown"
  Shape shape{Shape::Other};               //!< shape class
  bool partial{false};                     //!< cut by the frame edge: position is that of the visible part
  double confidence{0.0};                  //!< [0, 1]: how well shape, size (and colour) fit the kind
  PixelPoint centroid_px;                  //!< centroid [px]
  double area_px{0.0};                     //!< area [px^2]
  double angle_px{0.0};  //!< image-frame angle (from +u towards +v) [rad], reduced modulo the symmetry
  double length_px{0.0};  //!< longer side of the minimum-area rectangle [px]
  double width_px{0.0};   //!< shorter side [px]
  bool calibrated{false};  //!< the belt fields below are valid
  BeltPoint position;      //!< centroid in the belt frame [mm]
  double angle{0.0};       //!< belt-frame angle [rad], reduced modulo the symmetry (round: 0)
  double area_mm2{0.0};    //!< area on the belt [mm^2]
  double length_mm{0.0};   //!< longer side [mm]
  double width_mm{0.0};    //!< shorter side [mm]
  std::vector<PixelPoint> contour;  //!< outline [px], simplified to within 1 px, for overlays
};

}  // namespace pickline::camera
