// WorkspaceViewport: the cell frame (mm, y up) <-> pixels (y down) in closed form, fit, zoom
// about a pixel, pan. Expected values are computed by hand from px = w/2 + (x - cx) s,
// py = h/2 - (y - cy) s.
#include <QtTest>
#include <random>

#include "pickline/widgets/WorkspaceViewport.h"
#include "property_env.hpp"

using pickline::pick::Point2;
using pickline::widgets::WorkspaceViewport;

class WorkspaceViewportTest : public QObject {
  Q_OBJECT
 private slots:
  void mapsByTheClosedForm() {
    WorkspaceViewport v;
    v.setViewSize(QSizeF(800, 600));
    v.setCenter({100.0, 50.0});
    v.setScale(2.0);
    QCOMPARE(v.toPixel(100.0, 50.0), QPointF(400.0, 300.0));
    QCOMPARE(v.toPixel(110.0, 50.0), QPointF(420.0, 300.0));  // +x is right
    QCOMPARE(v.toPixel(100.0, 60.0), QPointF(400.0, 280.0));  // +y is up
    QCOMPARE(v.toPixel(-100.0, -100.0), QPointF(0.0, 600.0));
    const Point2 w = v.toWorld(QPointF(0.0, 0.0));
    QCOMPARE(w.x, -100.0);
    QCOMPARE(w.y, 200.0);
    QCOMPARE(v.toPixels(25.0), 50.0);
    const auto vis = v.visibleWorld();
    QCOMPARE(vis.x0, -100.0);
    QCOMPARE(vis.x1, 300.0);
    QCOMPARE(vis.y0, -100.0);
    QCOMPARE(vis.y1, 200.0);
  }

  void roundTripsOnRandomStates() {
    std::mt19937_64 rng(pickline::testing::property_seed());
    std::uniform_real_distribution<double> coord(-5000.0, 5000.0), scale(0.01, 50.0), size(50.0, 3000.0);
    for (std::size_t c = 0; c < pickline::testing::property_cases(2000); ++c) {
      WorkspaceViewport v;
      v.setViewSize(QSizeF(size(rng), size(rng)));
      v.setCenter({coord(rng), coord(rng)});
      v.setScale(scale(rng));
      const Point2 w{coord(rng), coord(rng)};
      const Point2 back = v.toWorld(v.toPixel(w));
      QVERIFY(std::abs(back.x - w.x) < 1e-9 * (1.0 + std::abs(w.x)) &&
              std::abs(back.y - w.y) < 1e-9 * (1.0 + std::abs(w.y)));
    }
  }

  void fitCentresTheBoundsWithTheMargin() {
    WorkspaceViewport v;
    v.setViewSize(QSizeF(800, 600));
    // 1000 x 500 mm into 760 x 560 px: x limits, s = 0.76 px/mm.
    v.fit({0.0, 1000.0, 0.0, 500.0}, 20.0);
    QCOMPARE(v.scale(), 0.76);
    QCOMPARE(v.center().x, 500.0);
    QCOMPARE(v.center().y, 250.0);
    QCOMPARE(v.toPixel(0.0, 250.0).x(), 20.0);
    QCOMPARE(v.toPixel(1000.0, 250.0).x(), 780.0);
    // 100 x 500 mm: y limits, s = 560 / 500.
    v.fit({-50.0, 50.0, 0.0, 500.0}, 20.0);
    QCOMPARE(v.scale(), 1.12);
    QCOMPARE(v.toPixel(0.0, 500.0).y(), 20.0);
    QCOMPARE(v.toPixel(0.0, 0.0).y(), 580.0);
    // A view smaller than its margins: the default scale.
    v.setViewSize(QSizeF(30, 30));
    v.fit({0.0, 1.0, 0.0, 1.0}, 20.0);
    QCOMPARE(v.scale(), 0.5);
  }

  void zoomKeepsThePointUnderThePixelAndClamps() {
    WorkspaceViewport v;
    v.setViewSize(QSizeF(900, 600));
    v.setCenter({0.0, 0.0});
    v.setScale(1.0);
    const QPointF px(300.0, 200.0);  // world (-150, 100)
    v.zoomAt(px, 2.0);
    QCOMPARE(v.scale(), 2.0);
    const Point2 w = v.toWorld(px);
    QVERIFY(std::abs(w.x + 150.0) < 1e-12 && std::abs(w.y - 100.0) < 1e-12);
    // New centre by hand: cx = -150 - (300 - 450) / 2 = -75, cy = 100 + (200 - 300) / 2 = 50.
    QVERIFY(std::abs(v.center().x + 75.0) < 1e-12 && std::abs(v.center().y - 50.0) < 1e-12);
    v.zoomAt(px, 1e6);
    QCOMPARE(v.scale(), WorkspaceViewport::kMaxScale);
    v.zoomAt(px, 1e-9);
    QCOMPARE(v.scale(), WorkspaceViewport::kMinScale);
    v.zoomAt(px, -1.0);  // ignored
    QCOMPARE(v.scale(), WorkspaceViewport::kMinScale);
  }

  void panMovesTheContentWithTheCursor() {
    WorkspaceViewport v;
    v.setViewSize(QSizeF(900, 600));
    v.setCenter({10.0, 20.0});
    v.setScale(0.5);
    const Point2 grabbed = v.toWorld(QPointF(100.0, 100.0));
    v.panByPixels(QPointF(40.0, -30.0));
    // The grabbed world point is now under the moved cursor.
    const QPointF at = v.toPixel(grabbed);
    QVERIFY(std::abs(at.x() - 140.0) < 1e-9 && std::abs(at.y() - 70.0) < 1e-9);
    QCOMPARE(v.center().x, 10.0 - 80.0);
    QCOMPARE(v.center().y, 20.0 - 60.0);
  }
};

QTEST_APPLESS_MAIN(WorkspaceViewportTest)
#include "workspace_viewport_test.moc"
