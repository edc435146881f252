#pragma once
//! \file The pick area: the robot's workspace annulus around its base intersected with the
//! conveyor pick window, and its intersection with a workpiece's path (the line y = y_d).
//!
//! Units: mm.

#include <array>
#include <cstddef>

#include "pickline/common/validation.hpp"

namespace pickline::pick {

//! Largest coordinate magnitude / radius accepted by validate() [mm].
inline constexpr double kMaxCoordinate = 1.0e6;

//! A point in the horizontal plane of the belt frame (x along the belt, +X downstream;
//! docs/frames.md).
struct Point2 {
  double x{0.0};  //!< x [mm]
  double y{0.0};  //!< y [mm]
  bool operator==(const Point2&) const = default;
};

//! Pick area = {r_min <= |p - base| <= r_max} intersected with {x_min <= x <= x_max}.
struct PickArea {
  Point2 base{0.0, 0.0};  //!< robot base (centre of the workspace annulus) [mm]
  double r_min{150.0};    //!< inner workspace radius [mm], in [0, r_max)
  double r_max{600.0};    //!< outer workspace radius [mm], in (r_min, 1e6]
  double x_min{-400.0};   //!< upstream end of the conveyor pick window [mm]
  double x_max{400.0};    //!< downstream end of the conveyor pick window [mm], > x_min

  //! Checks every field; the message names the field and its allowed range.
  [[nodiscard]] Validation validate() const;
  //! True when p lies in the pick area (boundaries included).
  [[nodiscard]] bool contains(Point2 p) const noexcept;
  bool operator==(const PickArea&) const = default;
};

//! One stretch [x_begin, x_end] of a workpiece path y = const inside the pick area.
struct AreaStretch {
  double x_begin{0.0};  //!< upstream end (entry) [mm]
  double x_end{0.0};    //!< downstream end (exit) [mm], >= x_begin
  bool operator==(const AreaStretch&) const = default;
};

//! The path's intersection with the pick area: 0, 1 or 2 stretches (2 when the line crosses the
//! inner circle r_min inside the window), ordered upstream to downstream.
struct AreaStretches {
  std::array<AreaStretch, 2> items{};  //!< the stretches; only the first `count` are valid
  std::size_t count{0};                //!< number of stretches, 0..2

  [[nodiscard]] bool empty() const noexcept { return count == 0; }
  [[nodiscard]] const AreaStretch* begin() const noexcept { return items.data(); }
  [[nodiscard]] const AreaStretch* end() const noexcept { return items.data() + count; }
};

//! Intersection of the line y = `y` [mm] with the area (area must be valid).
[[nodiscard]] AreaStretches area_stretches(const PickArea& area, double y) noexcept;

}  // namespace pickline::pick
