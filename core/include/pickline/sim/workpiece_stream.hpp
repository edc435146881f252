#pragma once
//! \file The workpiece stream of the line simulation: the paper's five kinds (Table 3), the
//! arrival process at conveyor I's entry, each workpiece's y, orientation and camera detection.
//!
//! This is the one definition of "the workpieces of a seed": the line simulation, the robot
//! controller simulator and the camera simulator all call generate_workpieces(), so one seed
//! gives the same workpieces everywhere. Every random draw comes from a counter-based generator
//! (splitmix64 of seed, attribute stream, index), so a draw never depends on the order in which
//! the workpieces are consumed, nor on any robot decision. docs/simulation.md has the model.
//!
//! Frame: the cell frame (z up, conveyor I along x). Units: mm, s, rad; rates in workpieces/min.

#include <array>
#include <cstdint>
#include <optional>
#include <string_view>
#include <vector>

#include "pickline/cell/cell.hpp"
#include "pickline/common/validation.hpp"
#include "pickline/path/door_path.hpp"

namespace pickline::sim {

//! The paper's five workpiece kinds (Table 3).
enum class WorkpieceKind {
  WhiteRound,    //!< white round sheet, diameter 70 mm
  GreenRound,    //!< green round sheet, diameter 20 mm
  PcbCable,      //!< soft PCB cable, 100 mm x 12 mm
  RedSquare,     //!< red square sheet, side 20 mm
  BlueTriangle,  //!< blue triangle sheet, side 35 mm
};

//! Number of workpiece kinds.
inline constexpr std::size_t kWorkpieceKindCount = 5;

//! Size and symmetry of one kind.
struct WorkpieceShape {
  WorkpieceKind kind{WorkpieceKind::WhiteRound};  //!< the kind
  std::string_view name;     //!< "white_round", "green_round", "pcb_cable", "red_square", "blue_triangle"
  std::string_view label;    //!< Table 3's name, e.g. "White round sheet"
  double length{0.0};        //!< largest dimension [mm] (diameter, cable length, side)
  double width{0.0};         //!< smaller dimension [mm] (= length for round and square sheets)
  double circumradius{0.0};  //!< radius of the circle around the centre enclosing the piece [mm]
  double symmetry{0.0};      //!< rotation that maps the piece onto itself [rad]; 0 = any (round)
};

//! Table 3 of the paper, in enum order.
[[nodiscard]] const std::array<WorkpieceShape, kWorkpieceKindCount>& workpiece_shapes() noexcept;
//! Shape of one kind.
[[nodiscard]] const WorkpieceShape& shape_of(WorkpieceKind kind) noexcept;
//! Kind from its name (WorkpieceShape::name); nullopt if unknown.
[[nodiscard]] std::optional<WorkpieceKind> workpiece_kind_from_string(std::string_view name) noexcept;

//! Arrival process at the belt's entry.
enum class StreamKind {
  Regular,  //!< constant spacing 60 / rate seconds
  Poisson,  //!< exponential gaps with mean 60 / rate seconds
  Burst,    //!< bursts of burst_size workpieces burst_spacing apart; bursts arrive as a Poisson
            //!< process with rate / burst_size bursts per minute (same mean rate)
};

//! "regular", "poisson", "burst".
[[nodiscard]] std::string_view to_string(StreamKind kind) noexcept;
//! Inverse of to_string(StreamKind); nullopt for an unknown name.
[[nodiscard]] std::optional<StreamKind> stream_kind_from_string(std::string_view name) noexcept;

//! The workpiece stream.
struct StreamConfig {
  StreamKind kind{StreamKind::Regular};  //!< arrival process
  double rate{10.0};                     //!< mean arrival rate [workpieces/min], in (0, 60000]
  int burst_size{5};                     //!< workpieces per burst (Burst only), in [1, 1000]
  double burst_spacing{0.2};             //!< gap inside a burst [s] (Burst only), in [0, 60]
  //! Kinds drawn uniformly for each workpiece; non-empty. Default: all five.
  std::vector<WorkpieceKind> kinds{WorkpieceKind::WhiteRound, WorkpieceKind::GreenRound,
                                   WorkpieceKind::PcbCable, WorkpieceKind::RedSquare,
                                   WorkpieceKind::BlueTriangle};

  //! Checks every field; the message names the field and its range.
  [[nodiscard]] Validation validate() const;
  bool operator==(const StreamConfig&) const = default;
};

//! Largest number of workpieces generate_workpieces() makes.
inline constexpr std::size_t kMaxWorkpieces = 10'000'000;

//! One generated workpiece, as it lies on conveyor I and as the camera reports it.
struct Workpiece {
  std::size_t id{0};                              //!< 0-based, in arrival order
  WorkpieceKind kind{WorkpieceKind::WhiteRound};  //!< kind
  double arrival_time{0.0};  //!< time its centre passes conveyor.entry_x [s]; the first is at 0
  double y{0.0};             //!< y of its centre, cell frame [mm] (constant: the belt moves along x)
  double orientation{0.0};   //!< rotation about the vertical, cell frame [rad], in [-pi, pi)
  bool detected{false};      //!< the camera reports it (not lost by the miss draw, not between frames)
  //! When its position reaches the controller: frame time + detection latency [s]. For a piece
  //! that is not detected, the time the report would have come (the simulation drops it then).
  double detection_time{0.0};
  bool operator==(const Workpiece&) const = default;
};

//! Result of generate_workpieces().
struct WorkpieceStream {
  Validation error;                   //!< invalid cell, stream or count (field + message), else empty
  std::vector<Workpiece> workpieces;  //!< in id (= arrival) order

  [[nodiscard]] bool ok() const noexcept { return error.ok(); }
};

//! The workpieces of one seed: `count` in [1, kMaxWorkpieces] arrivals of `stream` on the cell's
//! conveyor I, with kinds, y, orientation and the camera's detection. Validates the cell (errors
//! named by the cell file's pointer, e.g. "/conveyor/speed"), the stream ("stream.") and the
//! count ("count") first; never throws.
[[nodiscard]] WorkpieceStream generate_workpieces(const cell::Cell& cell, const StreamConfig& stream,
                                                  std::size_t count, std::uint64_t seed);

//! Position of the workpiece's centre on conveyor I at time t [s] (cell frame, z = the belt
//! surface): x = entry_x + d v_c (t - arrival_time) with d = +1 for a +x belt, -1 for a -x belt.
//! Defined for every t (before the arrival it is upstream of the entry).
[[nodiscard]] path::Point3 belt_position(const cell::ConveyorIn& conveyor, const Workpiece& workpiece,
                                         double t) noexcept;

}  // namespace pickline::sim
