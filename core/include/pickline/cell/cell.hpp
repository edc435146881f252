#pragma once
//! \file The cell model: robot, motion limits and heights, conveyor I, camera, pick window,
//! conveyor II with its place points, and the pick strategy. One versioned JSON file
//! (docs/cell-format.md); load/save in cell_json.hpp. The default-constructed Cell *is* the
//! built-in default cell (the paper's Figure 1 layout with Table 1 (a) parameters), also shipped
//! as resources/default_cell.json.
//!
//! Frame: every coordinate is in the cell frame (z up, conveyor I's surface at
//! conveyor.surface_z); cell/frames.hpp names the frames and converts between them, and
//! cell/pick_problem.hpp maps a cell and a state to the pick prediction. Units: mm, s, rad.

#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "pickline/camera/calibration.hpp"
#include "pickline/common/validation.hpp"
#include "pickline/kinematics/joint_feasibility.hpp"
#include "pickline/kinematics/scara.hpp"
#include "pickline/motion/scurve.hpp"
#include "pickline/path/blended_door_path.hpp"
#include "pickline/path/door_path.hpp"
#include "pickline/pick/prediction.hpp"
#include "pickline/pick/prediction_input.hpp"
#include "pickline/pick/tracking_prediction.hpp"

namespace pickline::cell {

//! Version written by save and the newest one load accepts (load also reads older versions and
//! migrates them: docs/cell-format.md, "Versions").
inline constexpr int kCellFormatVersion = 4;
//! Value of the "format" member that identifies a cell file.
inline constexpr std::string_view kCellFormatName = "pickline-cell";

//! Heights and corner arcs of the door path (paper Figure 3), plus the vertical-axis limits.
struct Heights {
  double up_height{80.0};    //!< L_up: lift after the grip [mm], in [1e-3, 1000]
  double down_height{80.0};  //!< L_down: descent onto the workpiece [mm], in [1e-3, 1000]
  double arc_radius{0.0};     //!< corner arc radius r [mm], in [0, min(L_up, L_down)]
  //! Limits of the vertical moves; empty = the level limits (paper: one set of limits).
  std::optional<motion::MotionLimits> vertical_limits;
  //! Door-path model of the pick and place moves (format version 4): sequential (the paper's
  //! Figure 3, eq. (1)) or blended (Jump with the arch heights below; path/blended_door_path.hpp,
  //! which has no corner arcs: arc_radius is not used then).
  path::DoorKind door{path::DoorKind::Sequential};
  //! Pick move arch (version 4): start height above the point the move leaves (a place point),
  //! end height above the belt [mm], each in (0, L_down] (the pick move's top is L_down above the
  //! belt); a start height above the move's rise is clamped to it.
  path::ArchHeights pick_arch{20.0, 20.0};
  //! Place move arch (version 4): start height above the belt, end height above the place point
  //! [mm], each in (0, L_up] (the place move's top is L_up above the belt); an end height above the
  //! move's descent is clamped to it.
  path::ArchHeights place_arch{20.0, 20.0};
  bool operator==(const Heights&) const = default;
};

//! Direction in which a belt moves, along the cell's x axis.
enum class BeltDirection {
  PositiveX,  //!< moves towards +x (the paper's convention)
  NegativeX,  //!< moves towards -x
};

//! "+x" or "-x".
[[nodiscard]] std::string_view to_string(BeltDirection direction) noexcept;

//! Conveyor I, carrying the workpieces past the camera into the pick window.
struct ConveyorIn {
  double speed{100.0};       //!< v_c [mm/s], in [1e-3, 5000] and < /motion/max_velocity
  double belt_width{200.0};  //!< usable width across the belt [mm], in [1e-3, 5000]
  double center_y{400.0};    //!< y of the belt's centre line [mm], |.| <= 1e6
  double surface_z{0.0};     //!< z of the belt surface = tool z at a pick [mm], |.| <= 1e6
  double entry_x{-1200.0};   //!< x where workpieces enter the belt (upstream end) [mm], |.| <= 1e6
  BeltDirection direction{BeltDirection::PositiveX};  //!< direction of travel
  bool operator==(const ConveyorIn&) const = default;
};

//! The camera above conveyor I.
struct Camera {
  double fov_x_min{-900.0};        //!< field of view along the belt, lower x [mm]
  double fov_x_max{-700.0};        //!< field of view along the belt, upper x [mm], > fov_x_min
  double frame_rate{30.0};         //!< frames per second [1/s], in [1e-3, 10000]
  double detection_latency{0.05};  //!< image capture to position available [s], in [0, 10]
  double miss_probability{0.0};    //!< chance a workpiece is never detected [-], in [0, 1]
  //! The belt camera's calibration (pixel -> board -> belt; `pickline-cli calibrate --cell`),
  //! file member /camera/calibration (docs/vision.md); none until the camera is calibrated.
  std::optional<camera::Calibration> calibration;
  bool operator==(const Camera&) const = default;
};

//! The pick window along conveyor I (cell x). The pick area is this window intersected with
//! the robot's workspace annulus.
struct PickWindow {
  double x_min{-350.0};  //!< upstream/downstream bound with the smaller x [mm]
  double x_max{350.0};   //!< bound with the larger x [mm], > x_min
  bool operator==(const PickWindow&) const = default;
};

//! A place point on conveyor II / the pallet.
struct PlacePoint {
  double x{0.0};  //!< [mm]
  double y{0.0};  //!< [mm]
  double z{0.0};  //!< tool z when the workpiece is released [mm]
  bool operator==(const PlacePoint&) const = default;
};

//! Conveyor II with the pallet. The place points are fixed stations in the cell frame: the pallet
//! is indexed between cycles, so its motion does not enter the robot's timing.
struct ConveyorOut {
  double speed{50.0};        //!< belt speed [mm/s], in [0, 5000] (informational, see above)
  double belt_width{100.0};  //!< [mm], in [1e-3, 5000]
  double center_y{200.0};    //!< y of the belt's centre line [mm]
  BeltDirection direction{BeltDirection::PositiveX};  //!< direction of travel
  //! Place points, used round-robin; at least one, at most 1000.
  std::vector<PlacePoint> place_points{PlacePoint{-150.0, 200.0, 0.0}, PlacePoint{-50.0, 200.0, 0.0},
                                       PlacePoint{50.0, 200.0, 0.0}, PlacePoint{150.0, 200.0, 0.0}};
  bool operator==(const ConveyorOut&) const = default;
};

//! Which detected workpiece the robot picks next.
enum class SchedulingPolicy {
  Fifo,              //!< first detected first
  EarliestDeadline,  //!< the one that leaves the pick area first
  ShortestTime,      //!< the one with the shortest predicted pick time T_total
  //! The first pick of the best sequence over the next `strategy.horizon` detections (most picks,
  //! then the earliest finish; sim/horizon_sequencing.hpp, docs/horizon-sequencing.md)
  Horizon,
};

//! Most detections a horizon decision looks at (/strategy/horizon).
inline constexpr int kMaxHorizon = 10;

//! "fifo", "edf", "stf" or "horizon".
[[nodiscard]] std::string_view to_string(SchedulingPolicy policy) noexcept;

//! Pick strategy: prediction method, scheduling policy, joint-limit handling, elbow rule, dwells.
struct PickStrategy {
  pick::Method method{pick::Method::Proposed};      //!< prediction method
  SchedulingPolicy policy{SchedulingPolicy::Fifo};  //!< scheduling policy
  kinematics::JointLimitHandling joint_limit_handling{
      kinematics::JointLimitHandling::SlowDown};                     //!< reject or slow down
  kinematics::ElbowRule elbow_rule{kinematics::ElbowRule::Nearest};  //!< elbow choice
  double grip_time{0.05};       //!< vacuum grip dwell at the pick point [s], in [0, 10]
  double release_time{0.05};    //!< release dwell at the place point [s], in [0, 10]
  double sample_period{0.001};  //!< T_s for the joint-feasibility sampling [s], in [1e-5, 0.1]
  int horizon{6};  //!< detections the horizon policy sequences per decision [-], in [1, kMaxHorizon]
  //! Static (the paper's pick at rest) or tracking (meet, follow, leave: docs/tracking-pick.md) (format version 4)
  pick::PickMode pick_mode{pick::PickMode::Static};
  bool operator==(const PickStrategy&) const = default;
};

//! One more robot on the same conveyor I (docs/multi-robot.md): a copy of this cell's robot, pick
//! window and place points shifted along the cell's x axis. Belt, camera and strategy are shared.
struct LineRobot {
  double offset_x{0.0};  //!< shift of base, pick window and place points along cell x [mm], |.| <= 1e6
  bool operator==(const LineRobot&) const = default;
};

//! Several robots along one belt (sim/multi_robot.hpp). `simulate --robots N` uses `robots` when
//! it lists N robots, else N copies of the cell spaced `pitch` apart downstream.
struct Line {
  double pitch{800.0};            //!< spacing of robot copies along the belt [mm], in [1, 1e5]
  std::vector<LineRobot> robots;  //!< robots listed in the file (0 to 4; the first is usually offset 0)
  bool operator==(const Line&) const = default;
};

//! The whole cell. Default-constructed = the built-in default cell.
struct Cell {
  int version{kCellFormatVersion};                                  //!< file format version (always the current one)
  std::string name{"default: paper Figure 1 layout, Table 1 (a)"};  //!< free text
  kinematics::ScaraParameters robot;                                //!< SCARA geometry and joint limits
  motion::MotionLimits motion{450.0, 1000.0,
                              15000.0};  //!< level-move F [mm/s], a_max [mm/s^2], J_max [mm/s^3]
  Heights heights;                       //!< L_up, L_down, arc radius, vertical limits
  ConveyorIn conveyor;                   //!< conveyor I
  Camera camera;                         //!< camera on conveyor I
  PickWindow pick_window;                //!< pick window along conveyor I
  ConveyorOut output;                    //!< conveyor II / pallet with place points
  PickStrategy strategy;                 //!< method, policy, joint-limit handling
  Line line;                             //!< several robots on the belt (format version 3)

  //! Checks everything: each value against its range in the field table (cell_fields.hpp), then
  //! the rules across members. `field` is the JSON pointer of the offending value (e.g.
  //! "/robot/link_lengths/0"); label, unit, range and value are set (common/validation.hpp).
  [[nodiscard]] Validation validate() const;
  bool operator==(const Cell&) const = default;
};

//! The built-in default cell (same as `Cell{}`; resources/default_cell.json is its saved form).
[[nodiscard]] Cell default_cell();

//! Vertical limits in effect: heights.vertical_limits or, when empty, the level limits.
[[nodiscard]] motion::MotionLimits vertical_limits(const Cell& cell) noexcept;

//! Belt y range [mm]: center_y -/+ belt_width / 2.
struct BeltSpan {
  double y_min{0.0};  //!< [mm]
  double y_max{0.0};  //!< [mm]
};
[[nodiscard]] BeltSpan belt_span(const ConveyorIn& conveyor) noexcept;

//! The door-path limits of the cell: level = motion, vertical = heights.vertical_limits.
[[nodiscard]] path::DoorPathLimits door_path_limits(const Cell& cell);

//! Heights of one door move (P4.z = P1.z + up - down, see path/door_path.hpp).
struct MoveHeights {
  double up{0.0};    //!< rise from the start point [mm]
  double down{0.0};  //!< descent onto the target [mm]
};

//! Pick move from a tool height `start_z` [mm] (cell frame) onto the belt: down = L_down (approach
//! onto the workpiece), up = L_down + surface_z - start_z (to the approach height).
[[nodiscard]] MoveHeights pick_move_heights(const Cell& cell, double start_z) noexcept;
//! Pick move from a place point: pick_move_heights(cell, from.z).
[[nodiscard]] MoveHeights pick_move_heights(const Cell& cell, const PlacePoint& from) noexcept;

//! Place move, belt -> place point: up = L_up (lift after the grip),
//! down = L_up + surface_z - place.z.
[[nodiscard]] MoveHeights place_move_heights(const Cell& cell, const PlacePoint& to) noexcept;

//! Arch of the pick move from a tool height `start_z` [mm] (blended door): heights.pick_arch with
//! the start height clamped to the move's rise (pick_move_heights(cell, start_z).up).
[[nodiscard]] path::ArchHeights pick_move_arch(const Cell& cell, double start_z) noexcept;
//! Arch of the place move to `to` (blended door): heights.place_arch with the end height clamped
//! to the move's descent (place_move_heights(cell, to).down).
[[nodiscard]] path::ArchHeights place_move_arch(const Cell& cell, const PlacePoint& to) noexcept;

}  // namespace pickline::cell
