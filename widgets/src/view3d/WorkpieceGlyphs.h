#pragma once
// Internal to pickline_widgets: the workpieces of the 3D cell view, one instanced glyph mapper per
// kind (Table 3's five shapes, extruded from the same outline the 2D view fills): per frame only
// the points, the rotations and the colours change, so 200 pieces cost five draw calls, not 200
// actors.
#include <array>
#include <memory>
#include <vector>

#include "pickline/sim/workpiece_stream.hpp"
#include "pickline/widgets/CellFrame.h"

class vtkRenderer;

namespace pickline::widgets::view3d {

class WorkpieceGlyphs {
 public:
  explicit WorkpieceGlyphs(vtkRenderer* renderer);
  ~WorkpieceGlyphs();
  WorkpieceGlyphs(const WorkpieceGlyphs&) = delete;
  WorkpieceGlyphs& operator=(const WorkpieceGlyphs&) = delete;

  //! Replaces the drawn pieces (missed ones greyed).
  void setWorkpieces(const std::vector<FrameWorkpiece>& pieces);
  //! Pieces drawn per kind (enum order).
  [[nodiscard]] std::array<int, sim::kWorkpieceKindCount> counts() const;
  //! Centre of the i-th drawn piece of `kind` [mm] (as given to the glyph mapper).
  [[nodiscard]] path::Point3 drawnPosition(sim::WorkpieceKind kind, int i) const;

 private:
  struct Private;
  std::unique_ptr<Private> d;
};

}  // namespace pickline::widgets::view3d
