#include "pickline/widgets/PlaybackClock.h"

#include <QElapsedTimer>
#include <QTimer>
#include <algorithm>
#include <cmath>
#include <memory>

namespace pickline::widgets {

PlaybackClock::PlaybackClock(QObject* parent) : QObject(parent), m_timer(new QTimer(this)) {
  auto elapsed = std::make_shared<QElapsedTimer>();
  elapsed->start();
  m_wall = [elapsed] { return static_cast<double>(elapsed->nsecsElapsed()) * 1e-9; };
  m_timer->setInterval(16);
  m_timer->setTimerType(Qt::PreciseTimer);
  connect(m_timer, &QTimer::timeout, this, &PlaybackClock::tick);
}

PlaybackClock::~PlaybackClock() = default;

double PlaybackClock::wallNow() const { return m_wall ? m_wall() : 0.0; }

void PlaybackClock::anchor() {
  m_anchorTime = m_time;
  m_anchorWall = wallNow();
}

void PlaybackClock::setRange(double start, double end) {
  if (!std::isfinite(start) || !std::isfinite(end)) return;
  m_start = start;
  m_end = std::max(start, end);
  emit rangeChanged(m_start, m_end);
  setTime(std::clamp(m_time, m_start, m_end));
  anchor();
}

void PlaybackClock::setSpeed(double speed) {
  if (!std::isfinite(speed)) return;
  speed = std::clamp(speed, kMinSpeed, kMaxSpeed);
  if (speed == m_speed) return;
  if (m_playing) tick();  // the time so far at the old speed
  m_speed = speed;
  anchor();
  emit speedChanged(m_speed);
}

void PlaybackClock::setStepSize(double seconds) {
  if (std::isfinite(seconds) && seconds > 0.0) m_step = seconds;
}

void PlaybackClock::setLoop(bool loop) { m_loop = loop; }
void PlaybackClock::setTickInterval(int ms) { m_timer->setInterval(std::max(1, ms)); }

void PlaybackClock::setWallClock(std::function<double()> wall) {
  m_wall = std::move(wall);
  anchor();
}

double PlaybackClock::timeAtWall(double wall) const {
  if (!m_playing) return m_time;
  const double t = m_anchorTime + m_speed * (wall - m_anchorWall);
  const double span = m_end - m_start;
  if (t <= m_end) return std::max(t, m_start);
  if (!m_loop || !(span > 0.0)) return m_end;
  return m_start + std::fmod(t - m_start, span);
}

void PlaybackClock::play() {
  if (m_playing) return;
  if (!(m_end > m_start)) return;
  if (m_time >= m_end) setTime(m_start);  // play at the end starts over
  m_playing = true;
  anchor();
  m_timer->start();
  emit playingChanged(true);
}

void PlaybackClock::pause() {
  if (!m_playing) return;
  tick();
  m_playing = false;
  m_timer->stop();
  emit playingChanged(false);
}

void PlaybackClock::togglePlay() {
  if (m_playing)
    pause();
  else
    play();
}

void PlaybackClock::seek(double t) {
  if (!std::isfinite(t)) return;
  setTime(std::clamp(t, m_start, m_end));
  anchor();
}

void PlaybackClock::step(int n) {
  pause();
  seek(m_time + n * m_step);
}

void PlaybackClock::tick() {
  if (!m_playing) return;
  const double w = wallNow();
  const double t = timeAtWall(w);
  const bool wrapped = m_loop && m_anchorTime + m_speed * (w - m_anchorWall) > m_end;
  setTime(t);
  if (wrapped) anchor();
  if (!m_loop && t >= m_end) {
    m_playing = false;
    m_timer->stop();
    emit playingChanged(false);
  }
}

void PlaybackClock::setTime(double t) {
  if (t == m_time) return;
  m_time = t;
  emit timeChanged(m_time);
}

}  // namespace pickline::widgets
