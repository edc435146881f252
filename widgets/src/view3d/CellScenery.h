#pragma once
// Internal to pickline_widgets: the fixed part of the 3D cell view, from the cell: conveyor I
// (belt, frame, legs) with the camera's field of view, conveyor II with the place points, the
// pick area (workspace annulus x pick window, on the belt) and the window's limits, a floor grid
// (100 mm, every 500 mm darker) and axes with tick labels in mm.
#include <array>
#include <memory>

#include "pickline/cell/cell.hpp"

class vtkRenderer;

namespace pickline::widgets::view3d {

class CellScenery {
 public:
  //! Opaque parts go into `renderer`; the translucent ones (camera field of view, pick area) into
  //! `overlay`, drawn after the moving parts so that they blend over them (VtkGlHost's layers).
  CellScenery(vtkRenderer* renderer, vtkRenderer* overlay);
  ~CellScenery();
  CellScenery(const CellScenery&) = delete;
  CellScenery& operator=(const CellScenery&) = delete;

  //! Rebuilds everything for `cell`; `armTopZ` is the top of the arm (for the axes' z range).
  void setCell(const cell::Cell& cell, double armTopZ);
  //! z of the floor the belts and the column stand on [mm].
  [[nodiscard]] double floorZ() const;
  //! The cell's extent [mm]: x0, x1, y0, y1, z0, z1 (what the camera presets frame).
  [[nodiscard]] std::array<double, 6> bounds() const;
  //! x of the belt's upstream and downstream ends [mm] (pieces outside are not drawn).
  [[nodiscard]] std::array<double, 2> beltX() const;
  void setGridVisible(bool visible);
  void setAxesVisible(bool visible);

  //! Floor below the lowest belt surface or place point [mm].
  static constexpr double kFloorDepth = 260.0;

 private:
  struct Private;
  std::unique_ptr<Private> d;
};

}  // namespace pickline::widgets::view3d
