#pragma once
//! \file Two estimators of the closed loop that relate the client's clock to the cell's: the
//! controller's clock from time-stamped packets (ClockSync), and the belt's travel against that
//! clock from encoder readings when its nominal speed is known (BeltTrack). Plain C++: the
//! caller passes the times, nothing here reads a clock.
//!
//! Units: s, mm.

#include <cstddef>
#include <cstdint>
#include <deque>
#include <vector>

namespace pickline::link {

//! The remote clock as a function of the local one: remote = rate * local + offset, with a known
//! rate (the simulator's --time-scale K; 1 for a real controller) and the offset estimated from
//! packets stamped by the remote clock when sent and by the local clock when received. A
//! packet's (remote - rate * local) is the true offset minus rate * (its transport delay), so the
//! largest value over the recent packets - the one that travelled fastest - is the estimate
//! (biased by rate * the smallest delay, which loopback keeps at tens of microseconds).
class ClockSync {
 public:
  //! rate > 0; window = packets considered (the newest ones), >= 1.
  explicit ClockSync(double rate = 1.0, std::size_t window = 256);
  //! A packet sent at remote time `remote` [s] and received at local time `local` [s].
  void add(double local, double remote);
  //! At least one packet.
  [[nodiscard]] bool valid() const noexcept { return !window_.empty(); }
  //! The estimated offset [s] (0 when not valid).
  [[nodiscard]] double offset() const noexcept;
  //! The remote clock at local time `local` [s].
  [[nodiscard]] double remote_at(double local) const noexcept { return rate_ * local + offset(); }
  //! The local time at which the remote clock reads `remote` [s].
  [[nodiscard]] double local_at(double remote) const noexcept { return (remote - offset()) / rate_; }
  //! The rate the packets show: least-squares slope of remote over local in the window (0 with
  //! fewer than two packets). A check that the configured rate is right.
  [[nodiscard]] double measured_rate() const noexcept;
  [[nodiscard]] double rate() const noexcept { return rate_; }
  [[nodiscard]] std::size_t samples() const noexcept { return window_.size(); }
  //! Forgets every packet (a new connection, a restarted controller).
  void reset() noexcept;

 private:
  struct Packet {
    double local;
    double remote;
    double value;  // remote - rate * local
  };
  double rate_;
  std::size_t capacity_;
  std::deque<Packet> window_;
  std::deque<Packet> maxima_;  // decreasing values: the sliding-window maximum
};

//! Belt travel s [mm] against time t [s] for a belt at a known nominal speed v:
//! s(t) = intercept + v t, over the newest readings. A reading is either stamped with one time
//! (the intercept is then the mean of (s_i - v t_i), so timing noise averages out) or bracketed
//! by the instants its request left and its reply came back (the count was taken somewhere in
//! [t_lo, t_hi]): then each reading bounds the intercept to [s_i - v t_hi_i, s_i - v t_lo_i],
//! and the estimate is the middle of the intersection over the window - the fastest round trips
//! decide, whatever the delays' distribution (like ClockSync's fastest packet). A reading further
//! than `jump` from the model (a restarted counter, a slipped belt) restarts it.
//! measured_speed() is the least-squares slope of the readings (at their midpoints), to check v.
class BeltTrack {
 public:
  //! speed > 0 [mm/s]; window >= 1 readings; jump > 0 [mm].
  explicit BeltTrack(double speed = 100.0, std::size_t window = 400, double jump = 50.0);
  //! A reading: travel s [mm] at time t [s]. Returns false when it restarted the model.
  bool add(double t, double s);
  //! A reading taken at an unknown instant in [t_lo, t_hi] [s] (t_lo <= t_hi; swapped otherwise).
  bool add(double t_lo, double t_hi, double s);
  //! The intercept's bounds from the bracketed readings in the window: lower > upper when they
  //! contradict each other (a stale count); both 0 without bracketed readings.
  [[nodiscard]] double bracket_lower() const noexcept { return lo_max_.empty() ? 0.0 : lo_max_.front().second; }
  [[nodiscard]] double bracket_upper() const noexcept { return hi_min_.empty() ? 0.0 : hi_min_.front().second; }
  [[nodiscard]] bool valid() const noexcept { return !readings_.empty(); }
  //! Travel at time t [mm] (0 when not valid).
  [[nodiscard]] double position_at(double t) const noexcept;
  //! Time at which the belt had travelled s [mm].
  [[nodiscard]] double time_at(double s) const noexcept;
  [[nodiscard]] double speed() const noexcept { return speed_; }
  //! Least-squares slope of the readings [mm/s]; 0 with fewer than two distinct times.
  [[nodiscard]] double measured_speed() const noexcept;
  //! Root mean square of the readings' residuals against the model [mm].
  [[nodiscard]] double residual_rms() const noexcept;
  [[nodiscard]] std::size_t samples() const noexcept { return readings_.size(); }
  //! Restarts (how many times so far: restarts()).
  void reset() noexcept;
  [[nodiscard]] std::size_t restarts() const noexcept { return restarts_; }

 private:
  struct Reading {
    double t_lo;
    double t_hi;
    double s;
    std::uint64_t seq;
  };
  [[nodiscard]] double intercept() const noexcept;
  double speed_;
  std::size_t capacity_;
  double jump_;
  std::deque<Reading> readings_;
  double sum_residual_{0.0};  // sum of s - v * midpoint
  std::size_t bracketed_{0};  // readings in the window with t_hi > t_lo
  std::uint64_t next_seq_{0};
  std::deque<std::pair<std::uint64_t, double>> lo_max_;  // sliding maximum of s - v t_hi
  std::deque<std::pair<std::uint64_t, double>> hi_min_;  // sliding minimum of s - v t_lo
  std::size_t restarts_{0};
};

}  // namespace pickline::link
