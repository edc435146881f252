#pragma once
//! \file The 2D workspace view's mapping between the cell frame (world: mm, y up) and widget
//! pixels (y down): px = w/2 + (x - cx) s, py = h/2 - (y - cy) s with the world point (cx, cy)
//! at the view's centre and s pixels per mm. Plain value type (QtCore geometry only), no painting.

#include <QPointF>
#include <QSizeF>

#include "pickline/pick/pick_area.hpp"

namespace pickline::widgets {

class WorkspaceViewport {
 public:
  //! An axis-aligned rectangle of the cell frame [mm].
  struct WorldRect {
    double x0{0.0}, x1{0.0}, y0{0.0}, y1{0.0};
  };
  //! Scale range of zoomAt() [px/mm].
  static constexpr double kMinScale = 0.01;
  static constexpr double kMaxScale = 50.0;

  void setViewSize(QSizeF size) { m_size = size; }
  [[nodiscard]] QSizeF viewSize() const { return m_size; }
  void setCenter(pick::Point2 center) { m_center = center; }
  [[nodiscard]] pick::Point2 center() const { return m_center; }
  //! Pixels per mm (> 0; other values are ignored).
  void setScale(double pixelsPerMm);
  [[nodiscard]] double scale() const { return m_scale; }

  [[nodiscard]] QPointF toPixel(double x, double y) const;
  [[nodiscard]] QPointF toPixel(pick::Point2 world) const { return toPixel(world.x, world.y); }
  [[nodiscard]] pick::Point2 toWorld(QPointF pixel) const;
  //! A length [mm] in pixels.
  [[nodiscard]] double toPixels(double mm) const { return mm * m_scale; }
  //! The world rectangle the view shows.
  [[nodiscard]] WorldRect visibleWorld() const;

  //! Centres `bounds` and picks the largest scale that shows it with `marginPx` on every side
  //! (0.5 px/mm when the view is too small for that).
  void fit(const WorldRect& bounds, double marginPx = 20.0);
  //! Multiplies the scale by `factor` (clamped to [kMinScale, kMaxScale]) keeping the world
  //! point under `pixel` in place.
  void zoomAt(QPointF pixel, double factor);
  //! Moves the content by `delta` pixels (the world point under the cursor follows it).
  void panByPixels(QPointF delta);

 private:
  QSizeF m_size{640.0, 480.0};
  pick::Point2 m_center{0.0, 200.0};
  double m_scale{0.5};
};

}  // namespace pickline::widgets
