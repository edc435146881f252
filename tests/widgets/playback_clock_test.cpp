// PlaybackClock: the playback time as a function of the wall clock (an injected one, so the
// expectations are exact: t = t_anchor + speed * (w - w_anchor), clamped / wrapped), speed
// changes without jumps, step and seek, the end; PlaybackBar: slider <-> time, buttons, speed box;
// and the real timer advancing the time while playing.
#include <QComboBox>
#include <QElapsedTimer>
#include <QLabel>
#include <QSignalSpy>
#include <QSlider>
#include <QToolButton>
#include <QtTest>
#include <cmath>

#include "pickline/widgets/PlaybackBar.h"
#include "pickline/widgets/PlaybackClock.h"

using pickline::widgets::PlaybackBar;
using pickline::widgets::PlaybackClock;

class PlaybackClockTest : public QObject {
  Q_OBJECT
 private slots:
  void timeIsTheAnchoredLinearMapOfTheWallClock() {
    double wall = 100.0;
    PlaybackClock c;
    c.setWallClock([&] { return wall; });
    c.setRange(1.0, 11.0);
    QCOMPARE(c.time(), 1.0);
    c.setSpeed(2.0);
    c.play();
    QVERIFY(c.isPlaying());
    wall = 100.5;
    c.tick();
    QCOMPARE(c.time(), 2.0);  // 1 + 2 * 0.5
    QCOMPARE(c.timeAtWall(101.0), 3.0);
    // A speed change re-anchors at the present time: no jump, then the new slope.
    wall = 101.0;
    c.setSpeed(0.5);
    QCOMPARE(c.time(), 3.0);
    wall = 103.0;
    c.tick();
    QCOMPARE(c.time(), 4.0);  // 3 + 0.5 * 2
    // Pause holds the time whatever the wall clock does; play continues from it.
    c.pause();
    wall = 200.0;
    c.tick();
    QCOMPARE(c.time(), 4.0);
    c.play();
    wall = 204.0;
    c.tick();
    QCOMPARE(c.time(), 6.0);
    // The end: clamped and stopped.
    QSignalSpy playing(&c, &PlaybackClock::playingChanged);
    wall = 300.0;
    c.tick();
    QCOMPARE(c.time(), 11.0);
    QVERIFY(!c.isPlaying());
    QCOMPARE(playing.count(), 1);
    // Play at the end starts over.
    c.play();
    QCOMPARE(c.time(), 1.0);
  }

  void loopsWrapModuloTheRange() {
    double wall = 0.0;
    PlaybackClock c;
    c.setWallClock([&] { return wall; });
    c.setRange(2.0, 6.0);  // span 4
    c.setLoop(true);
    c.play();
    wall = 9.0;  // 2 + 9 = 11 -> 2 + (9 mod 4) = 3
    c.tick();
    QCOMPARE(c.time(), 3.0);
    QVERIFY(c.isPlaying());
    wall = 10.5;  // re-anchored at 3 when it wrapped: 3 + 1.5
    c.tick();
    QCOMPARE(c.time(), 4.5);
  }

  void stepSeekAndSpeedLimits() {
    double wall = 0.0;
    PlaybackClock c;
    c.setWallClock([&] { return wall; });
    c.setRange(0.0, 1.0);
    c.setStepSize(0.1);
    c.play();
    wall = 0.25;
    c.step(3);  // pauses (at 0.25) and moves by 3 steps
    QVERIFY(!c.isPlaying());
    QVERIFY(std::abs(c.time() - 0.55) < 1e-12);
    c.step(-10);
    QCOMPARE(c.time(), 0.0);  // clamped
    c.seek(5.0);
    QCOMPARE(c.time(), 1.0);
    c.seek(std::nan(""));
    QCOMPARE(c.time(), 1.0);  // ignored
    c.setSpeed(1e6);
    QCOMPARE(c.speed(), PlaybackClock::kMaxSpeed);
    c.setSpeed(0.0);
    QCOMPARE(c.speed(), PlaybackClock::kMinSpeed);
    // An empty range does not play.
    PlaybackClock e;
    e.setRange(3.0, 2.0);
    QCOMPARE(e.end(), 3.0);
    e.play();
    QVERIFY(!e.isPlaying());
  }

  void seekWhilePlayingContinuesFromTheNewTime() {
    double wall = 10.0;
    PlaybackClock c;
    c.setWallClock([&] { return wall; });
    c.setRange(0.0, 100.0);
    c.play();
    wall = 12.0;
    c.tick();
    QCOMPARE(c.time(), 2.0);
    c.seek(50.0);
    wall = 13.0;
    c.tick();
    QCOMPARE(c.time(), 51.0);
  }

  void barFollowsAndDrivesTheClock() {
    double wall = 0.0;
    PlaybackClock c;
    c.setWallClock([&] { return wall; });
    c.setRange(0.0, 8.0);
    PlaybackBar bar(&c);
    c.seek(2.0);
    QCOMPARE(bar.slider()->value(), PlaybackBar::kSliderSteps / 4);
    QVERIFY(bar.timeLabel()->text().contains(QStringLiteral("2.000")));
    bar.slider()->setValue(PlaybackBar::kSliderSteps * 3 / 4);
    QCOMPARE(c.time(), 6.0);
    bar.playButton()->click();
    QVERIFY(c.isPlaying());
    bar.playButton()->click();
    QVERIFY(!c.isPlaying());
    const int i = bar.speedBox()->findData(5.0);
    QVERIFY(i >= 0);
    bar.speedBox()->setCurrentIndex(i);
    QCOMPARE(c.speed(), 5.0);
    c.setSpeed(0.25);  // from elsewhere: the box follows
    QCOMPARE(bar.speedBox()->currentData().toDouble(), 0.25);
  }

  // The real (QElapsedTimer) wall clock and the QTimer: playing at 2x for about 0.3 s of wall
  // time advances the playback by about 0.6 s (the event loop runs meanwhile).
  void realTimerAdvancesTheTime() {
    PlaybackClock c;
    c.setRange(0.0, 100.0);
    c.setSpeed(2.0);
    QSignalSpy changed(&c, &PlaybackClock::timeChanged);
    QElapsedTimer wall;
    wall.start();
    c.play();
    QTest::qWait(300);
    c.pause();
    const double elapsed = static_cast<double>(wall.nsecsElapsed()) * 1e-9;
    QVERIFY2(changed.count() >= 3, qPrintable(QString::number(changed.count())));
    QVERIFY2(c.time() > 0.0 && c.time() <= 2.0 * elapsed + 1e-9,
             qPrintable(QStringLiteral("t = %1 after %2 s wall").arg(c.time()).arg(elapsed)));
    QVERIFY(c.time() >= 2.0 * 0.3 - 1e-9);
  }
};

QTEST_MAIN(PlaybackClockTest)
#include "playback_clock_test.moc"
