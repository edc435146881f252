// Tools > "Identify limits from recording…" (app/gui/LimitFitDialog): a real .plrec written here
// (core RecordingWriter, feedback packets from core encode_feedback) with level moves integrated
// from the reference S-curve of tests/support at known limits (F = 380, a_max = 900, J_max =
// 11000; 20..400 mm, so all three are reached) and no vertical moves. The dialog must show the
// fit and emit the merged limits on "Apply to cell".
#include <QLabel>
#include <QPushButton>
#include <QSignalSpy>
#include <QTableWidget>
#include <QtTest>
#include <random>

#include "LimitFitDialog.h"
#include "pickline/widgets/ProfilePlotWidget.h"
#include "pickline/link/dobot_feedback.hpp"
#include "pickline/record/recording.hpp"
#include "reference_scurve.hpp"

using namespace pickline;

namespace {

const testing::Law kLaw{380.0, 900.0, 11000.0};

struct Piece {
  double t0, L, sign, x0;
  std::array<double, 7> d;
};

QString writeRecording(const QString& dir, int moves, std::vector<Piece>* out = nullptr) {
  const QString path = QDir(dir).filePath(QStringLiteral("moves.plrec"));
  record::RecordingWriter w;
  if (!w.open(path.toStdString())) return {};
  w.append({record::RecordType::LinkName, 0, 0, 0, 0, 0, "dobot.feedback"});
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> len(20.0, 400.0);
  std::vector<Piece> pieces;
  double t = 0.2, x = 0.0;
  for (int i = 0; i < moves; ++i) {
    const double L = len(rng), sign = i % 2 ? -1.0 : 1.0;
    const auto d = testing::durations(L, kLaw);
    pieces.push_back({t, L, sign, x, d});
    x += sign * L;
    t += testing::total(d) + 0.2;
  }
  std::size_t k = 0;
  for (std::uint64_t ms = 0; ms <= static_cast<std::uint64_t>(t * 1000.0) + 200; ms += 8) {
    const double ts = static_cast<double>(ms) / 1000.0;
    while (k + 1 < pieces.size() && ts >= pieces[k + 1].t0) ++k;
    double px = pieces[k].x0;
    if (ts >= pieces[k].t0) {
      const Piece& p = pieces[k];
      px += p.sign * (ts - p.t0 >= testing::total(p.d) ? p.L : testing::position(p.d, kLaw, ts - p.t0));
    }
    link::FeedbackPacket packet;
    packet.time_stamp = ms;
    packet.tool_vector_actual = {px, 250.0, -40.0, 0.0, 0.0, 0.0};
    packet.speed_scaling = 1.0;
    w.append({record::RecordType::Received, 0, static_cast<std::int64_t>(ms) * 1000000, 0, ms / 8, 0,
              link::encode_feedback(packet)});
  }
  w.close();
  if (out) *out = pieces;
  return path;
}

}  // namespace

class LimitFitDialogTest : public QObject {
  Q_OBJECT
 private slots:
  void showsTheFitAndAppliesIt() {
    QTemporaryDir dir;
    const QString rec = writeRecording(dir.path(), 14);
    QVERIFY(!rec.isEmpty());
    const motion::MotionLimits inUse{450.0, 1000.0, 15000.0};
    gui::LimitFitDialog dialog(inUse, inUse);
    QVERIFY(dialog.loadRecording(rec));
    auto* table = dialog.findChild<QTableWidget*>(QStringLiteral("limitFitTable"));
    QVERIFY(table);
    for (int r = 0; r < 3; ++r) QVERIFY2(table->item(r, 4)->text().startsWith(QStringLiteral("identified")), qPrintable(table->item(r, 4)->text()));
    QCOMPARE(table->item(0, 1)->text(), QStringLiteral("450 mm/s"));
    QVERIFY2(table->item(0, 2)->text().startsWith(QStringLiteral("380 mm/s")), qPrintable(table->item(0, 2)->text()));
    // No vertical moves: the vertical rows say so, nothing is claimed.
    QCOMPARE(table->item(3, 2)->text(), QStringLiteral("–"));
    QVERIFY(dialog.summaryText().contains(QStringLiteral("14 level moves")));
    QVERIFY(!dialog.mergedVertical());
    const auto merged = dialog.mergedLevel();
    QVERIFY(merged);
    QVERIFY(std::abs(merged->max_velocity / kLaw.F - 1.0) < 0.005);
    QVERIFY(std::abs(merged->max_acceleration / kLaw.a - 1.0) < 0.005);
    QVERIFY(std::abs(merged->max_jerk / kLaw.J - 1.0) < 0.005);
    QSignalSpy spy(&dialog, &gui::LimitFitDialog::applyRequested);
    dialog.show();
    QVERIFY(QTest::qWaitForWindowExposed(&dialog));
    if (qEnvironmentVariableIsSet("PICKLINE_SCREENSHOT_DIR"))
      dialog.grab().save(QDir(qEnvironmentVariable("PICKLINE_SCREENSHOT_DIR")).filePath(QStringLiteral("limit-fit-dialog.png")));
    auto* apply = dialog.findChild<QPushButton*>(QStringLiteral("limitFitApply"));
    QVERIFY(apply && apply->isEnabled());
    apply->click();
    QCOMPARE(spy.count(), 1);
    QCOMPARE(spy.at(0).at(0).value<motion::MotionLimits>(), *merged);
  }

  // A selected move over its fit: the plots show the fitted S-curve (its duration the reference
  // S-curve's of the move's true length and limits), the plan of the limits in use pinned, and the
  // samples' mean speeds, which lie on the fitted curve; t = 0 is the move's true start.
  void drawsTheFitOverTheSamplesOfASelectedMove() {
    QTemporaryDir dir;
    std::vector<Piece> pieces;
    const QString rec = writeRecording(dir.path(), 14, &pieces);
    const motion::MotionLimits inUse{450.0, 1000.0, 15000.0};
    gui::LimitFitDialog dialog(inUse, inUse);
    QVERIFY(dialog.loadRecording(rec));
    QCOMPARE(dialog.moveCount(), 14);
    QCOMPARE(dialog.selectedMove(), 0);  // the first is shown at once
    auto* plot = dialog.plot();
    using Q = widgets::ProfilePlotWidget::Quantity;
    for (int k : {0, 5, 13}) {
      QVERIFY(dialog.selectMove(k));
      const Piece& p = pieces[static_cast<std::size_t>(k)];
      QVERIFY(std::abs(dialog.moves()[static_cast<std::size_t>(k)].distance - p.L) < 1e-6);
      const double T = testing::total(p.d);
      QCOMPARE(plot->data().moves.size(), std::size_t{1});
      QVERIFY2(std::abs(plot->data().moves[0].profile.duration - T) < 2e-3 * T,
               qPrintable(QStringLiteral("%1 vs %2").arg(plot->data().moves[0].profile.duration).arg(T)));
      QVERIFY2(std::abs(dialog.selectedStart() - p.t0) < 1e-3, qPrintable(QString::number(dialog.selectedStart() - p.t0)));
      QVERIFY(plot->hasPinned());
      QCOMPARE(plot->pinnedData().moves[0].profile.input.limits, inUse);
      const auto& speed = plot->liveSeries(Q::Velocity);
      QVERIFY(speed.size() >= static_cast<std::size_t>(T / 0.008));
      double worst = 0.0;
      for (std::size_t i = 0; i < speed.size(); ++i) {
        const QPointF s = speed.samples()[i];
        if (s.x() < 0.004 || s.x() > T - 0.004) continue;  // the curve is drawn over [0, T]
        worst = std::max(worst, std::abs(s.y() - plot->valueAt(Q::Velocity, s.x())));
      }
      QVERIFY2(worst < 3.0, qPrintable(QStringLiteral("move %1: measured speed %2 mm/s off the fit").arg(k).arg(worst)));
      QVERIFY(plot->liveSeries(Q::Position).size() > speed.size());
    }
    QVERIFY(!dialog.selectMove(14));
    dialog.resize(1200, 640);
    dialog.show();
    QVERIFY(QTest::qWaitForWindowExposed(&dialog));
    if (qEnvironmentVariableIsSet("PICKLINE_SCREENSHOT_DIR"))
      dialog.grab().save(QDir(qEnvironmentVariable("PICKLINE_SCREENSHOT_DIR")).filePath(QStringLiteral("limit-fit-dialog-move.png")));
  }

  void noFeedbackIsSaidAndApplyStaysOff() {
    QTemporaryDir dir;
    const QString path = QDir(dir.path()).filePath(QStringLiteral("empty.plrec"));
    record::RecordingWriter w;
    QVERIFY(w.open(path.toStdString()));
    w.append({record::RecordType::LinkName, 0, 0, 0, 0, 0, "encoder"});
    w.close();
    gui::LimitFitDialog dialog({}, {});
    QVERIFY(!dialog.loadRecording(path));
    QVERIFY(dialog.summaryText().contains(QStringLiteral("no Dobot feedback")));
    QVERIFY(!dialog.findChild<QPushButton*>(QStringLiteral("limitFitApply"))->isEnabled());
    QVERIFY(!dialog.loadRecording(QDir(dir.path()).filePath(QStringLiteral("missing.plrec"))));
    QVERIFY(dialog.summaryText().startsWith(QStringLiteral("Cannot read the recording")));
  }
};


QTEST_MAIN(LimitFitDialogTest)
#include "limit_fit_dialog_test.moc"
