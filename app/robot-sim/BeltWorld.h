#pragma once
// The plant around the simulated robot: conveyor I with its encoder, the workpieces of the seeded
// stream (core/sim's generate_workpieces, the same as the line simulation's), the camera's
// detection lines, and the judge of every pick and place. Plain C++ (no Qt): the servers publish
// what it produces. docs/robot-sim.md, sections 6 and 7.
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "GroundTruthLog.h"
#include "RobotController.h"
#include "pickline/cell/cell.hpp"
#include "pickline/link/encoder.hpp"
#include "pickline/sim/workpiece_stream.hpp"

namespace pickline::robotsim {

struct WorldConfig {
  cell::Cell cell;                       //!< conveyor, camera, place points, robot (reach)
  sim::StreamConfig stream;              //!< arrival process
  std::size_t count{200};                //!< workpieces (0 = none)
  std::uint64_t seed{1};                 //!< random seed
  double countsPerMm{100.0};             //!< encoder counts per mm [1/mm], > 0
  std::int64_t encoderStart{0};          //!< count at t = 0
  link::EncoderRegisters registers;      //!< counter width (wrap-around)
  double tolerance{2.0};                 //!< pick and place tolerance [mm]
};

//! A detection that became due: the line and what it says.
struct DueDetection {
  std::size_t id{0};
  std::string line;  //!< with its LF
  double exposure{0.0};
  double xBelt{0.0}, yBelt{0.0}, angleDeg{0.0};
  std::uint32_t encoderRaw{0};
};

class BeltWorld final : public VacuumHandler {
 public:
  BeltWorld(WorldConfig config, GroundTruthLog& log);
  //! Empty when the stream is valid, else the reason (field and range).
  [[nodiscard]] const Validation& error() const noexcept { return m_error; }

  //! The first workpiece enters the belt at simulated time t0 [s] (called once).
  void startStream(double t0);
  [[nodiscard]] bool streamStarted() const noexcept { return m_streamStart.has_value(); }
  //! Advances to simulated time t [s]: arrivals, detections due (appended), workpieces leaving.
  void step(double t, std::vector<DueDetection>& due);

  //! Continuous encoder count at t [s] (no wrap).
  [[nodiscard]] std::int64_t encoderCount(double t) const noexcept;
  //! The counter as the registers hold it (modulo 2^bits).
  [[nodiscard]] std::uint32_t encoderRaw(double t) const noexcept;

  // VacuumHandler
  void vacuumChanged(bool on, const kinematics::Pose& tool, bool atRest, double t) override;
  void toolMoved(const kinematics::Pose& tool, double t) override;
  [[nodiscard]] bool holding() const override { return m_held.has_value(); }

  //! Counters for the summary line.
  [[nodiscard]] nlohmann::ordered_json summary() const;
  [[nodiscard]] const std::vector<sim::Workpiece>& workpieces() const noexcept { return m_pieces; }

 private:
  enum class State { Upstream, OnBelt, Held, Placed, Dropped };
  [[nodiscard]] double arrivalOf(std::size_t i) const { return *m_streamStart + m_pieces[i].arrival_time; }
  //! Centre of piece i on the belt at time t, cell frame.
  [[nodiscard]] path::Point3 beltPosition(std::size_t i, double t) const;

  WorldConfig m_config;
  GroundTruthLog& m_log;
  Validation m_error;
  std::vector<sim::Workpiece> m_pieces;
  std::vector<State> m_state;
  std::vector<std::size_t> m_detectionOrder;  // indices by detection time
  std::optional<double> m_streamStart;
  std::size_t m_nextArrival{0}, m_nextDetection{0}, m_nextLeave{0}, m_scanStart{0};
  std::optional<std::size_t> m_held;
  kinematics::Pose m_tool;
  double m_dir{1.0};
  double m_reachLimit{0.0};  // belt coordinate beyond which no tool reaches a piece
  std::size_t m_detected{0}, m_detectionsSent{0}, m_picked{0}, m_placed{0}, m_dropped{0}, m_missedPicks{0}, m_left{0};

 public:
  //! Number of clients a detection reaches (set by the server before each step).
  int detectionClients{0};
};

}  // namespace pickline::robotsim
