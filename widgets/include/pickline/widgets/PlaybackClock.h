#pragma once
//! \file The one playback time shared by the views (profile plots, 2D workspace, 3D cell): a
//! range [start, end] of playback time (the pick cycle's door-path time, or a line-simulation
//! run's simulation time), a speed (playback seconds per wall second), play / pause / seek / step.
//!
//! Time mapping while playing: t(w) = t_anchor + speed * (w - w_anchor), clamped to the range,
//! where w is the wall clock [s]; the anchor is re-set on play, seek and every speed change, so a
//! speed change never makes the time jump. At the end the clock stops (or, with looping, wraps to
//! the start: t = start + (t(w) - start) mod (end - start)). step(n) moves by n step sizes and
//! pauses. The clock ticks from a QTimer (~60 Hz by default) reading a monotonic wall clock;
//! tests inject their own wall clock (setWallClock) and call tick().
//!
//! Units: s.

#include <QObject>
#include <functional>

class QTimer;

namespace pickline::widgets {

class PlaybackClock : public QObject {
  Q_OBJECT
 public:
  //! Accepted speeds [playback s per wall s].
  static constexpr double kMinSpeed = 0.01;
  static constexpr double kMaxSpeed = 100.0;

  explicit PlaybackClock(QObject* parent = nullptr);
  ~PlaybackClock() override;

  //! The playable range [s]; end < start is treated as end = start. The time is clamped into it.
  void setRange(double start, double end);
  [[nodiscard]] double start() const { return m_start; }
  [[nodiscard]] double end() const { return m_end; }
  [[nodiscard]] double time() const { return m_time; }
  [[nodiscard]] bool isPlaying() const { return m_playing; }
  [[nodiscard]] double speed() const { return m_speed; }
  [[nodiscard]] double stepSize() const { return m_step; }
  [[nodiscard]] bool loops() const { return m_loop; }

  //! Speed in [kMinSpeed, kMaxSpeed] (clamped; not finite: ignored).
  void setSpeed(double speed);
  //! Size of one step() [s], > 0 (default 0.02 s).
  void setStepSize(double seconds);
  void setLoop(bool loop);
  //! Tick interval of the playing timer [ms] (default 16).
  void setTickInterval(int ms);

  //! The time the clock would show at wall time `wall` [s] if nothing else happened (pure).
  [[nodiscard]] double timeAtWall(double wall) const;

  //! The wall clock [s] (monotonic); default: a QElapsedTimer started with the clock.
  void setWallClock(std::function<double()> wall);

 public slots:
  void play();
  void pause();
  void togglePlay();
  //! Moves to t [s] (clamped); keeps playing if it was.
  void seek(double t);
  //! Moves by n steps (negative: back) and pauses.
  void step(int n = 1);
  void stepForward() { step(1); }
  void stepBack() { step(-1); }
  //! Reads the wall clock and updates the time (the timer calls it while playing).
  void tick();

 signals:
  void timeChanged(double t);
  void playingChanged(bool playing);
  void speedChanged(double speed);
  void rangeChanged(double start, double end);

 private:
  void setTime(double t);
  void anchor();
  [[nodiscard]] double wallNow() const;

  double m_start{0.0};
  double m_end{0.0};
  double m_time{0.0};
  double m_speed{1.0};
  double m_step{0.02};
  bool m_loop{false};
  bool m_playing{false};
  double m_anchorTime{0.0};
  double m_anchorWall{0.0};
  std::function<double()> m_wall;
  QTimer* m_timer{nullptr};
};

}  // namespace pickline::widgets
