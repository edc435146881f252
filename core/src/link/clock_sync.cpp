// The controller's clock from time-stamped packets (sliding-window maximum of remote - rate *
// local) and the belt's travel against it (mean intercept at the nominal speed).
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

bool BeltTrack::add(double t, double s) {
  if (!std::isfinite(t) || !std::isfinite(s)) return true;
  bool kept = true;
  if (valid() && std::abs(s - position_at(t)) > jump_) {
    reset();
    kept = false;
  }
  readings_.emplace_back(t, s);
  sum_residual_ += s - speed_ * t;
  if (readings_.size() > capacity_) {
    const auto [t0, s0] = readings_.front();
    sum_residual_ -= s0 - speed_ * t0;
    readings_.pop_front();
  }
  return kept;
}

double BeltTrack::position_at(double t) const noexcept {
  if (readings_.empty()) return 0.0;
  return sum_residual_ / static_cast<double>(readings_.size()) + speed_ * t;
}

double BeltTrack::time_at(double s) const noexcept {
  if (readings_.empty()) return 0.0;
  return (s - sum_residual_ / static_cast<double>(readings_.size())) / speed_;
}

double BeltTrack::measured_speed() const noexcept {
  const std::size_t n = readings_.size();
  if (n < 2) return 0.0;
  double mt = 0.0;
  double ms = 0.0;
  for (const auto& [t, s] : readings_) {
    mt += t;
    ms += s;
  }
  mt /= static_cast<double>(n);
  ms /= static_cast<double>(n);
  double stt = 0.0;
  double sts = 0.0;
  for (const auto& [t, s] : readings_) {
    stt += (t - mt) * (t - mt);
    sts += (t - mt) * (s - ms);
  }
  return stt > 0.0 ? sts / stt : 0.0;
}

double BeltTrack::residual_rms() const noexcept {
  if (readings_.empty()) return 0.0;
  double sum = 0.0;
  for (const auto& [t, s] : readings_) {
    const double r = s - position_at(t);
    sum += r * r;
  }
  return std::sqrt(sum / static_cast<double>(readings_.size()));
}

void BeltTrack::reset() noexcept {
  if (!readings_.empty()) ++restarts_;
  readings_.clear();
  sum_residual_ = 0.0;
}

}  // namespace pickline::link
