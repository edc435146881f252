// The controller's clock from time-stamped packets (sliding-window maximum of remote - rate *
// local) and the belt's travel against it (mean intercept at the nominal speed, or the middle of
// the intercept bounds of bracketed readings).
#include "pickline/link/clock_sync.hpp"

#include <algorithm>
#include <cmath>

namespace pickline::link {

ClockSync::ClockSync(double rate, std::size_t window)
    : rate_(rate > 0.0 && std::isfinite(rate) ? rate : 1.0), capacity_(std::max<std::size_t>(window, 1)) {}

void ClockSync::add(double local, double remote) {
  if (!std::isfinite(local) || !std::isfinite(remote)) return;
  const Packet p{local, remote, remote - rate_ * local};
  window_.push_back(p);
  while (!maxima_.empty() && maxima_.back().value <= p.value) maxima_.pop_back();
  maxima_.push_back(p);
  if (window_.size() > capacity_) {
    const Packet old = window_.front();
    window_.pop_front();
    if (!maxima_.empty() && maxima_.front().local == old.local && maxima_.front().remote == old.remote)
      maxima_.pop_front();
  }
}

double ClockSync::offset() const noexcept { return maxima_.empty() ? 0.0 : maxima_.front().value; }

double ClockSync::measured_rate() const noexcept {
  const std::size_t n = window_.size();
  if (n < 2) return 0.0;
  double ml = 0.0;
  double mr = 0.0;
  for (const Packet& p : window_) {
    ml += p.local;
    mr += p.remote;
  }
  ml /= static_cast<double>(n);
  mr /= static_cast<double>(n);
  double sll = 0.0;
  double slr = 0.0;
  for (const Packet& p : window_) {
    sll += (p.local - ml) * (p.local - ml);
    slr += (p.local - ml) * (p.remote - mr);
  }
  return sll > 0.0 ? slr / sll : 0.0;
}

void ClockSync::reset() noexcept {
  window_.clear();
  maxima_.clear();
}

BeltTrack::BeltTrack(double speed, std::size_t window, double jump)
    : speed_(speed > 0.0 && std::isfinite(speed) ? speed : 100.0),
      capacity_(std::max<std::size_t>(window, 1)),
      jump_(jump > 0.0 ? jump : 50.0) {}

bool BeltTrack::add(double t, double s) { return add(t, t, s); }

bool BeltTrack::add(double t_lo, double t_hi, double s) {
  if (!std::isfinite(t_lo) || !std::isfinite(t_hi) || !std::isfinite(s)) return true;
  if (t_hi < t_lo) std::swap(t_lo, t_hi);
  bool kept = true;
  if (valid() && (s - position_at(t_hi) > jump_ || position_at(t_lo) - s > jump_)) {
    reset();
    kept = false;
  }
  const Reading r{t_lo, t_hi, s, next_seq_++};
  readings_.push_back(r);
  sum_residual_ += s - speed_ * 0.5 * (t_lo + t_hi);
  if (t_hi > t_lo) {
    ++bracketed_;
    const double lo = s - speed_ * t_hi;
    const double hi = s - speed_ * t_lo;
    while (!lo_max_.empty() && lo_max_.back().second <= lo) lo_max_.pop_back();
    lo_max_.emplace_back(r.seq, lo);
    while (!hi_min_.empty() && hi_min_.back().second >= hi) hi_min_.pop_back();
    hi_min_.emplace_back(r.seq, hi);
  }
  if (readings_.size() > capacity_) {
    const Reading old = readings_.front();
    readings_.pop_front();
    sum_residual_ -= old.s - speed_ * 0.5 * (old.t_lo + old.t_hi);
    if (old.t_hi > old.t_lo) --bracketed_;
    if (!lo_max_.empty() && lo_max_.front().first == old.seq) lo_max_.pop_front();
    if (!hi_min_.empty() && hi_min_.front().first == old.seq) hi_min_.pop_front();
  }
  return kept;
}

double BeltTrack::intercept() const noexcept {
  if (readings_.empty()) return 0.0;
  if (bracketed_ > 0 && !lo_max_.empty() && !hi_min_.empty())
    return 0.5 * (lo_max_.front().second + hi_min_.front().second);
  return sum_residual_ / static_cast<double>(readings_.size());
}

double BeltTrack::position_at(double t) const noexcept {
  if (readings_.empty()) return 0.0;
  return intercept() + speed_ * t;
}

double BeltTrack::time_at(double s) const noexcept {
  if (readings_.empty()) return 0.0;
  return (s - intercept()) / speed_;
}

double BeltTrack::measured_speed() const noexcept {
  const std::size_t n = readings_.size();
  if (n < 2) return 0.0;
  double mt = 0.0;
  double ms = 0.0;
  for (const Reading& r : readings_) {
    mt += 0.5 * (r.t_lo + r.t_hi);
    ms += r.s;
  }
  mt /= static_cast<double>(n);
  ms /= static_cast<double>(n);
  double stt = 0.0;
  double sts = 0.0;
  for (const Reading& r : readings_) {
    const double t = 0.5 * (r.t_lo + r.t_hi);
    stt += (t - mt) * (t - mt);
    sts += (t - mt) * (r.s - ms);
  }
  return stt > 0.0 ? sts / stt : 0.0;
}

double BeltTrack::residual_rms() const noexcept {
  if (readings_.empty()) return 0.0;
  double sum = 0.0;
  for (const Reading& r : readings_) {
    const double e = r.s - position_at(0.5 * (r.t_lo + r.t_hi));
    sum += e * e;
  }
  return std::sqrt(sum / static_cast<double>(readings_.size()));
}

void BeltTrack::reset() noexcept {
  if (!readings_.empty()) ++restarts_;
  readings_.clear();
  sum_residual_ = 0.0;
  bracketed_ = 0;
  lo_max_.clear();
  hi_min_.clear();
}

}  // namespace pickline::link
