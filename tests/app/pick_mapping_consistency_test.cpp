// Issue 8 section 1: on seeded random cells (both belt directions, offset and rotated bases) the GUI
// model, `pickline-cli predict --cell FILE` (the real binary) and the simulation's pick planning
// give the same pick for the same state (1e-9 mm), and that pick is the one an independent scan
// in the cell frame finds (tests/support/cell_pick_scan.hpp: no belt frame, no mirror, no mapping).
#include "WorkbenchModel.h"
#include "cell_pick_scan.hpp"
#include "pickline/cell/cell_json.hpp"
#include "pickline/sim/pick_planning.hpp"
#include "property_env.hpp"

#include <QJsonDocument>
#include <QJsonObject>
#include <QProcess>
#include <QTemporaryDir>
#include <QtTest>

#include <cmath>
#include <numbers>
#include <random>

namespace {

namespace pc = pickline::cell;

struct Case {
  pc::Cell cell;
  pc::CellPoint effector;   // the first place point
  pc::CellPoint workpiece;  // upstream of the pick window, on the belt
};

// A random valid cell laid out around an offset, rotated base: conveyor I in front of the base,
// conveyor II with the place points between them, the belt moving +x or -x.
Case randomCase(std::mt19937_64& rng, bool negative) {
  std::uniform_real_distribution<double> u(0.0, 1.0);
  const auto in = [&](double lo, double hi) { return lo + (hi - lo) * u(rng); };
  for (int attempt = 0; attempt < 1000; ++attempt) {
    pc::Cell c;
    c.name = "random";
    const double bx = in(-500.0, 500.0), by = in(-500.0, 500.0);
    c.robot.link_lengths = {in(300.0, 350.0), in(250.0, 300.0)};
    // q1 over two turns: every direction from the base is reachable, whatever the yaw. q2 keeps
    // the inner circle below the place points (level moves stay outside it).
    c.robot.joint_limits[0] = {-2.0 * std::numbers::pi, 2.0 * std::numbers::pi};
    const double q2 = in(2.6, 2.8);
    c.robot.joint_limits[1] = {-q2, q2};
    // Fast joints: the simulation's joint check never slows the pick move down.
    c.robot.joint_max_velocity = {1000.0, 1000.0, 1.0e5, 1000.0};
    c.robot.joint_max_acceleration = {1.0e5, 1.0e5, 1.0e7, 1.0e5};
    c.motion = {in(300.0, 700.0), in(800.0, 3000.0), in(1.0e4, 4.0e4)};
    c.heights.up_height = in(50.0, 120.0);
    c.heights.down_height = in(50.0, 120.0);
    c.heights.arc_radius = in(0.0, 0.3) * std::min(c.heights.up_height, c.heights.down_height);
    if (u(rng) < 0.3) c.heights.vertical_limits = pickline::motion::MotionLimits{in(200.0, 600.0), in(800.0, 3000.0), in(1.0e4, 4.0e4)};
    c.conveyor.speed = in(50.0, 150.0);
    // The belt and the window lie inside the outer workspace circle (a1 + a2 >= 550 mm), so no pick
    // is on it: there the arm is stretched (singular) and the simulation's joint check refuses.
    c.conveyor.belt_width = in(150.0, 200.0);
    c.conveyor.center_y = by + in(330.0, 380.0);
    c.conveyor.surface_z = in(-50.0, 50.0);
    c.robot.base = {bx, by, c.conveyor.surface_z + std::max(c.heights.up_height, c.heights.down_height) + in(10.0, 50.0),
                    in(-std::numbers::pi, std::numbers::pi)};
    c.conveyor.direction = negative ? pc::BeltDirection::NegativeX : pc::BeltDirection::PositiveX;
    const double s = negative ? -1.0 : 1.0;
    c.conveyor.entry_x = bx - s * 1200.0;
    c.camera.fov_x_min = negative ? bx + 700.0 : bx - 900.0;
    c.camera.fov_x_max = c.camera.fov_x_min + 200.0;
    c.pick_window = {bx - in(150.0, 250.0), bx + in(150.0, 250.0)};
    c.output.center_y = by + 200.0;
    const double pz = c.conveyor.surface_z - in(0.0, 20.0);
    c.output.place_points.clear();
    for (double dx : {-150.0, -50.0, 50.0, 150.0}) c.output.place_points.push_back({bx + dx, by + in(180.0, 220.0), pz});
    if (!c.validate().ok()) continue;
    Case k;
    k.cell = c;
    const auto& p0 = c.output.place_points.front();
    k.effector = {p0.x, p0.y, p0.z};
    const auto span = pc::belt_span(c.conveyor);
    const double dy = in(span.y_min, span.y_max);
    const double dx = negative ? c.pick_window.x_max + in(0.0, 300.0) : c.pick_window.x_min - in(0.0, 300.0);
    k.workpiece = {dx, dy, c.conveyor.surface_z};
    return k;
  }
  qFatal("no valid random cell");
}

QString number(double v) { return QString::number(v, 'g', 17); }

}  // namespace

class PickMappingConsistencyTest : public QObject {
  Q_OBJECT
 private slots:
  void guiCliAndSimulationPickTheSamePoint() {
    std::mt19937_64 rng(pickline::testing::property_seed(808));
    const auto cases = static_cast<int>(pickline::testing::property_cases(24));
    QTemporaryDir dir;
    QVERIFY(dir.isValid());
    int reachable = 0, negative = 0;
    for (int i = 0; i < cases; ++i) {
      const bool neg = i % 2 == 1;
      const Case k = randomCase(rng, neg);
      const pc::Cell& c = k.cell;
      const QString where = QStringLiteral("case %1 (%2 belt)").arg(i).arg(neg ? "-x" : "+x");

      // Independent expectation: the scan in the cell frame.
      const auto scan = pickline::testing::scan_pick_in_cell(c, k.effector.x, k.effector.y, k.effector.z,
                                                            k.workpiece.x, k.workpiece.y);

      // GUI model: E at the first place point (its default), D set as by a drag.
      pickline::gui::WorkbenchModel model;
      QVERIFY2(model.setCell(c), qPrintable(where + ": " + QString::fromStdString(model.validation().message)));
      QCOMPARE(model.effector().x, k.effector.x);
      QCOMPARE(model.effector().y, k.effector.y);
      model.setWorkpiece({k.workpiece.x, k.workpiece.y});
      const pickline::pick::PredictionResult gui = model.selectedPrediction();

      // CLI: the real binary on the saved cell.
      const QString file = dir.filePath(QStringLiteral("cell_%1.json").arg(i));
      QVERIFY(pc::save_cell_file(c, file.toStdString()).ok());
      QProcess cli;
      cli.start(QStringLiteral(PICKLINE_CLI),
                {QStringLiteral("predict"), QStringLiteral("--cell"), file, QStringLiteral("--effector"),
                 number(k.effector.x) + "," + number(k.effector.y) + "," + number(k.effector.z),
                 QStringLiteral("--workpiece"), number(k.workpiece.x) + "," + number(k.workpiece.y)});
      QVERIFY(cli.waitForFinished(30000));
      QVERIFY2(cli.exitCode() == 0, qPrintable(where + ": " + QString::fromUtf8(cli.readAllStandardError())));
      const QJsonObject json = QJsonDocument::fromJson(cli.readAllStandardOutput()).object();
      QCOMPARE(json.value(QStringLiteral("frame")).toString(), QStringLiteral("cell"));

      // Simulation: its pick planning from the robot at rest at the first place point.
      const auto sim = pickline::sim::plan_pick_from_place(c, 0, k.workpiece);

      QCOMPARE(gui.reachable, scan.has_value());
      QCOMPARE(json.value(QStringLiteral("reachable")).toBool(), scan.has_value());
      if (!scan) {
        QVERIFY2(sim.status == pickline::sim::PickPlanStatus::Unreachable, qPrintable(where));
        continue;
      }
      ++reachable;
      negative += neg ? 1 : 0;
      QVERIFY2(sim.status == pickline::sim::PickPlanStatus::Planned,
               qPrintable(QStringLiteral("%1: simulation status %2").arg(where).arg(static_cast<int>(sim.status))));
      QCOMPARE(sim.time_scale, 1.0);
      const double cliX = json.value(QStringLiteral("pick")).toObject().value(QStringLiteral("x")).toDouble();
      const double cliY = json.value(QStringLiteral("pick")).toObject().value(QStringLiteral("y")).toDouble();
      // The same pick for the same state, to 1e-9 mm.
      const auto same = [&](double a, double b, const char* what) {
        QVERIFY2(std::abs(a - b) <= 1e-9,
                 qPrintable(QStringLiteral("%1: %2 %3 vs %4").arg(where, what, number(a), number(b))));
      };
      same(gui.pick_point.x, cliX, "x GUI vs CLI");
      same(gui.pick_point.y, cliY, "y GUI vs CLI");
      same(gui.pick_point.x, sim.pick.x, "x GUI vs simulation");
      same(gui.pick_point.y, sim.pick.y, "y GUI vs simulation");
      // ... and the independent scan's pick (the scan's own resolution: 1e-6 mm).
      QVERIFY2(std::abs(gui.pick_point.x - scan->x) <= 1e-6,
               qPrintable(QStringLiteral("%1: x %2 vs scan %3").arg(where, number(gui.pick_point.x), number(scan->x))));
      QCOMPARE(gui.pick_point.y, scan->y);
      QVERIFY2(std::abs(gui.pick_time - scan->t) <= 1e-8, qPrintable(where));
    }
    // The draw exercised both directions with reachable picks.
    QVERIFY(reachable >= cases / 2);
    QVERIFY(negative >= 1 && negative < reachable);
  }
};

QTEST_MAIN(PickMappingConsistencyTest)
#include "pick_mapping_consistency_test.moc"
