#pragma once
//! \file Typed Dobot commands (4-axis subset) in both directions: a DobotCall is encoded to a
//! request by the client and parsed from a request by the simulator, with one table of parameter
//! types and ranges (spec sections 3 and 5), so both sides refuse the same things with the same
//! protocol error id (-10000 unknown command, -20000 parameter count, -3000n type of parameter
//! n, -4000n range of parameter n).
//!
//! Units: a DobotCall holds core units (mm, rad); the wire carries mm and degrees. Joint 3 of a
//! SCARA (M1 Pro) is the prismatic Z axis in mm (an assumption: the spec writes "°" for every
//! joint because it is written for the 6-axis CR; docs/link-protocols.md).

#include <array>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "pickline/link/dobot_text.hpp"

namespace pickline::link {

//! The commands Pickline speaks. Port: dashboard (29999) or motion (30003), see command_port().
enum class DobotCommand {
  EnableRobot,    //!< dashboard: EnableRobot() / EnableRobot(load) / EnableRobot(load,cx,cy,cz)
  DisableRobot,   //!< dashboard
  ClearError,     //!< dashboard
  ResetRobot,     //!< dashboard: stop the current action
  RobotMode,      //!< dashboard: returns {mode}
  GetPose,        //!< dashboard: GetPose() or GetPose(user,tool), returns {x,y,z,r}
  GetAngle,       //!< dashboard: returns {j1,j2,j3,j4}
  GetErrorID,     //!< dashboard: returns {[[controller ids],[servo 1 ids],...]}
  EmergencyStop,  //!< dashboard
  SpeedFactor,    //!< dashboard: global speed ratio [%]
  SpeedL,         //!< dashboard: Cartesian speed ratio [%] (MovL, Jump, Arc)
  AccL,           //!< dashboard: Cartesian acceleration ratio [%]
  SpeedJ,         //!< dashboard: joint speed ratio [%] (MovJ, JointMovJ)
  AccJ,           //!< dashboard: joint acceleration ratio [%]
  Arch,           //!< dashboard: index 0..9 of the Jump arch parameters (StartHeight, zLimit, EndHeight)
  CP,             //!< dashboard: continuous-path ratio [%]
  DO,             //!< dashboard: DO(index,status), queued digital output
  DI,             //!< dashboard: DI(index), returns {0|1}
  Continue,       //!< dashboard: restart a stopped queue (in the clients, not in the spec)
  MovJ,           //!< motion: point to point to a Cartesian target
  MovL,           //!< motion: straight line to a Cartesian target
  JointMovJ,      //!< motion: point to point to a joint target
  Jump,           //!< motion: the door move (up, across, down) with the Arch parameters
  Sync,           //!< motion: replies once every queued command has been executed
  Wait,           //!< motion: Wait(ms), a timed rest in the motion queue (Pickline extension, see the docs)
};

//! Number of commands in DobotCommand.
inline constexpr std::size_t kDobotCommandCount = 25;

//! Longest Wait(ms) [ms] (one minute: a longer rest is a chain of them).
inline constexpr double kMaxWaitMs = 60000.0;

//! Which server port a command belongs to.
enum class DobotPort {
  Dashboard,  //!< 29999, request/reply one by one
  Motion,     //!< 30003, queued motion commands
};

//! Canonical spelling, e.g. "GetErrorID".
[[nodiscard]] std::string_view command_name(DobotCommand command) noexcept;
//! Command from its name, case-insensitively ("enablerobot" works); nullopt if unknown.
[[nodiscard]] std::optional<DobotCommand> command_from_name(std::string_view name) noexcept;
//! The port the command is sent to.
[[nodiscard]] DobotPort command_port(DobotCommand command) noexcept;
//! MovJ, MovL, JointMovJ, Jump.
[[nodiscard]] bool is_motion(DobotCommand command) noexcept;

//! A Cartesian target or pose of a 4-axis arm in the robot's base (user) frame.
struct CartesianPose {
  double x{0.0};  //!< [mm]
  double y{0.0};  //!< [mm]
  double z{0.0};  //!< [mm]
  double r{0.0};  //!< tool rotation about the vertical [rad]
  bool operator==(const CartesianPose&) const = default;
};

//! Joint values of a 4-axis arm in core units.
struct JointPose {
  //! q1, q2 [rad], q3 [mm] (SCARA Z axis; [rad] for an all-revolute arm), q4 [rad].
  std::array<double, 4> q{0.0, 0.0, 0.0, 0.0};
  bool operator==(const JointPose&) const = default;
};

//! How joint 3 is written on the wire.
enum class ArmKind {
  Scara,        //!< M1 Pro: J3 is the Z stroke in mm (J1, J2, J4 in degrees)
  AllRevolute,  //!< MG400: every joint in degrees
};

//! Optional keyword parameters of a motion command (`User=1,SpeedL=60,...`); unset = omitted.
struct MotionOptions {
  std::optional<int> user;   //!< User=index, 0..9
  std::optional<int> tool;   //!< Tool=index, 0..9
  std::optional<int> speed;  //!< SpeedL=R (MovL, Jump) or SpeedJ=R (MovJ, JointMovJ), 1..100 [%]
  std::optional<int> acc;    //!< AccL=R or AccJ=R, 1..100 [%]
  std::optional<int> cp;     //!< CP=R, 1..100 [%] (not for Jump)
  std::optional<int> arch;   //!< Arch=index, 0..9 (Jump only; an assumption, see the docs)
  bool operator==(const MotionOptions&) const = default;
};

//! Payload of EnableRobot: none, the load, or the load and its eccentricity.
struct EnablePayload {
  double load{0.0};                             //!< load mass [kg], 0..max_load
  std::optional<std::array<double, 3>> center;  //!< centerX, Y, Z [mm], each in [-500, 500]
  bool operator==(const EnablePayload&) const = default;
};

//! One typed command. Only the members of its command are used (the others stay default).
struct DobotCall {
  DobotCommand command{DobotCommand::RobotMode};  //!< the command
  int ratio{0};                                   //!< SpeedFactor/SpeedL/AccL/SpeedJ/AccJ/CP ratio [%]
  int index{0};                                   //!< Arch index; DO/DI port index
  bool status{false};                             //!< DO: true = high level
  std::optional<EnablePayload> payload;           //!< EnableRobot
  std::optional<std::array<int, 2>> user_tool;    //!< GetPose(user,tool)
  CartesianPose target;                           //!< MovJ, MovL, Jump
  JointPose joints;                               //!< JointMovJ
  double wait_ms{0.0};                            //!< Wait: rest duration [ms], 0..kMaxWaitMs
  MotionOptions options;                          //!< MovJ, MovL, JointMovJ, Jump
  bool operator==(const DobotCall&) const = default;
};

//! Limits that depend on the robot model (the rest of the ranges are the spec's).
struct DobotRules {
  double max_load{1.5};         //!< largest EnableRobot load [kg] (M1 Pro 1.5, MG400 0.5), > 0
  ArmKind arm{ArmKind::Scara};  //!< how J3 is written
  int max_digital_output{16};   //!< largest built-in DO index (spec: 1..16; 100..1000 extended)
  int max_digital_input{32};    //!< largest built-in DI index (spec: 1..32; 100..1000 extended)
  bool operator==(const DobotRules&) const = default;
};

//! Result of checking or parsing a call: 0 and an empty message, or the protocol's error id
//! and a sentence naming the parameter, its allowed range and the value given.
struct DobotCheck {
  int error_id{0};      //!< 0, -10000, -20000, -3000n, -4000n
  std::string message;  //!< empty when error_id == 0
  [[nodiscard]] bool ok() const noexcept { return error_id == 0; }
};

//! Checks the ranges of `call` (the client calls this before sending; same ids as parse_call).
[[nodiscard]] DobotCheck check_call(const DobotCall& call, const DobotRules& rules = {});

//! The request text fields of `call` (degrees on the wire). Does not check ranges.
[[nodiscard]] DobotRequest encode_call(const DobotCall& call, const DobotRules& rules = {});

//! Server side: the typed call of a request received on `port`, or the error id the
//! controller replies with. A command of the other port is unknown there (-10000).
struct DobotCallParse {
  DobotCall call;    //!< valid when check.ok()
  DobotCheck check;  //!< 0 or the protocol error
};
[[nodiscard]] DobotCallParse parse_call(const DobotRequest& request, DobotPort port,
                                        const DobotRules& rules = {});

//! Conversions between core units and the wire (degrees; J3 in mm for a SCARA).
[[nodiscard]] std::array<double, 4> joints_to_wire(const JointPose& joints, ArmKind arm) noexcept;
[[nodiscard]] JointPose joints_from_wire(const std::array<double, 4>& wire, ArmKind arm) noexcept;

//! Typed return values of the dashboard replies (client side). Each fails with a reason when
//! the reply carries an error id or values of the wrong count or type.
[[nodiscard]] Parsed<int> parse_robot_mode_reply(const DobotReply& reply);
//! {x,y,z,r} or {x,y,z,rx,ry,rz} (then r = rz) in mm and degrees -> core units.
[[nodiscard]] Parsed<CartesianPose> parse_pose_reply(const DobotReply& reply);
//! {j1,j2,j3,j4} or six joints (the first four are used).
[[nodiscard]] Parsed<JointPose> parse_angle_reply(const DobotReply& reply, ArmKind arm = ArmKind::Scara);
//! {0} or {1}.
[[nodiscard]] Parsed<bool> parse_di_reply(const DobotReply& reply);

//! Server side: the values text of a pose / angle reply (mm and degrees).
[[nodiscard]] std::string format_pose_values(const CartesianPose& pose);
[[nodiscard]] std::string format_angle_values(const JointPose& joints, ArmKind arm = ArmKind::Scara);

}  // namespace pickline::link
