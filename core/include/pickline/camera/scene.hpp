#pragma once
//! \file What is on the belt at time t: the scene a belt camera sees. One interface
//! (SceneProvider) so that the camera simulator, the vision benchmark and the line simulation can
//! share one seeded workpiece stream: line_stream() is the line simulation's own stream (same
//! seed, same workpieces as `pickline-cli simulate`), in the belt frame.
//! Times are the line simulation's time [s] (first arrival at t = 0); positions belt frame [mm].

#include <cstdint>
#include <optional>
#include <vector>

#include "pickline/camera/frames.hpp"
#include "pickline/cell/cell.hpp"
#include "pickline/sim/line_simulation.hpp"

namespace pickline::camera {

//! A workpiece on the belt at some instant.
struct ScenePiece {
  std::uint64_t id{0};                            //!< stream id (0-based, arrival order)
  sim::WorkpieceKind kind{sim::WorkpieceKind::WhiteRound};  //!< kind
  BeltPoint position;                             //!< centroid, belt frame [mm]
  double angle{0.0};                              //!< belt-frame angle [rad] (workpiece_geometry.hpp)
  bool operator==(const ScenePiece&) const = default;
};

//! A workpiece of a stream: when it enters the belt (belt x = 0) and where it lies across it.
struct StreamPiece {
  std::uint64_t id{0};                            //!< 0-based, arrival order
  sim::WorkpieceKind kind{sim::WorkpieceKind::WhiteRound};  //!< kind
  double entry_time{0.0};                         //!< its centre passes belt x = 0 [s]
  double y{0.0};                                  //!< belt y [mm]
  double angle{0.0};                              //!< belt-frame angle [rad]
  bool operator==(const StreamPiece&) const = default;
};

//! The scene at time t.
class SceneProvider {
 public:
  virtual ~SceneProvider() = default;
  //! Pieces whose outline may reach into belt x in [x_min, x_max] at time t [s], by id.
  [[nodiscard]] virtual std::vector<ScenePiece> pieces_at(double t, double x_min, double x_max) const = 0;
  //! Belt travel since t = 0 [mm] (what an encoder measures).
  [[nodiscard]] virtual double belt_travel(double t) const = 0;
  //! Belt speed [mm/s] at time t.
  [[nodiscard]] virtual double belt_speed(double t) const = 0;
};

//! A stream of pieces on a belt moving at constant speed: x(t) = speed * (t - entry_time).
class StreamScene final : public SceneProvider {
 public:
  //! `pieces` in any order (sorted here); speed [mm/s] > 0.
  StreamScene(std::vector<StreamPiece> pieces, double speed);
  [[nodiscard]] std::vector<ScenePiece> pieces_at(double t, double x_min, double x_max) const override;
  [[nodiscard]] double belt_travel(double t) const override { return speed_ * t; }
  [[nodiscard]] double belt_speed(double) const override { return speed_; }
  [[nodiscard]] const std::vector<StreamPiece>& pieces() const noexcept { return pieces_; }

 private:
  std::vector<StreamPiece> pieces_;  // by entry_time
  double speed_{100.0};
};

//! The line simulation's workpiece stream for this cell and config (kinds, arrival times, y,
//! orientation from the same seeded generator `sim::simulate` uses), in the belt frame. Workpieces
//! enter at belt x = 0 (cell x = conveyor.entry_x); y_belt = dir * (y_cell - center_y); the
//! simulation's orientation is taken as the belt-frame angle. An invalid config gives {}.
[[nodiscard]] std::vector<StreamPiece> line_stream(const cell::Cell& cell, const sim::SimulationConfig& config);

//! The belt encoder as a model: count = count0 + round(counts_per_mm * belt travel). Used where the
//! belt moves at a known constant speed (the camera simulator) instead of a live encoder link.
struct BeltEncoderModel {
  double counts_per_mm{10.0};  //!< [counts/mm], > 0
  double speed{100.0};         //!< belt speed [mm/s], > 0
  double t0{0.0};              //!< time at which the count is count0 [s]
  std::int64_t count0{0};      //!< [counts]
  //! Count latched at time t [s].
  [[nodiscard]] std::int64_t count_at(double t) const noexcept;
  bool operator==(const BeltEncoderModel&) const = default;
};

}  // namespace pickline::camera
