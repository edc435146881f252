// Belt, encoder, workpieces, detections and the pick judge (docs/robot-sim.md, sections 6, 7).
#include "BeltWorld.h"

#include <algorithm>
#include <cmath>

#include "pickline/kinematics/scara.hpp"
#include "pickline/link/detections.hpp"

namespace pickline::robotsim {

using nlohmann::ordered_json;

namespace {
constexpr double kPi = 3.14159265358979323846;
}

BeltWorld::BeltWorld(WorldConfig config, GroundTruthLog& log) : m_config(std::move(config)), m_log(log) {
  m_dir = m_config.cell.conveyor.direction == cell::BeltDirection::PositiveX ? 1.0 : -1.0;
  if (m_config.count > 0) {
    sim::WorkpieceStream stream = sim::generate_workpieces(m_config.cell, m_config.stream, m_config.count, m_config.seed);
    if (!stream.ok()) {
      m_error = stream.error;
      return;
    }
    m_pieces = std::move(stream.workpieces);
  }
  m_state.assign(m_pieces.size(), State::Upstream);
  m_detectionOrder.resize(m_pieces.size());
  for (std::size_t i = 0; i < m_pieces.size(); ++i) m_detectionOrder[i] = i;
  std::stable_sort(m_detectionOrder.begin(), m_detectionOrder.end(), [this](std::size_t a, std::size_t b) {
    return m_pieces[a].detection_time < m_pieces[b].detection_time;
  });
  const kinematics::Workspace ws = kinematics::workspace(m_config.cell.robot);
  m_reachLimit = m_dir * m_config.cell.robot.base.x + ws.r_max + m_config.tolerance + 1.0;
}

void BeltWorld::startStream(double t0) {
  if (m_streamStart) return;
  m_streamStart = t0;
  m_log.write(t0, "stream_start", {{"count", m_pieces.size()}, {"seed", m_config.seed},
                                   {"stream", std::string(sim::to_string(m_config.stream.kind))},
                                   {"rate_per_min", m_config.stream.rate}});
}

path::Point3 BeltWorld::beltPosition(std::size_t i, double t) const {
  const double x = m_config.cell.conveyor.entry_x + m_dir * m_config.cell.conveyor.speed * (t - arrivalOf(i));
  return {x, m_pieces[i].y, m_config.cell.conveyor.surface_z};
}

std::int64_t BeltWorld::encoderCount(double t) const noexcept {
  return m_config.encoderStart + std::llround(m_config.countsPerMm * m_config.cell.conveyor.speed * t);
}

std::uint32_t BeltWorld::encoderRaw(double t) const noexcept {
  const auto count = static_cast<std::uint64_t>(encoderCount(t));
  return m_config.registers.counter_bits == 16 ? static_cast<std::uint32_t>(count & 0xFFFFU)
                                               : static_cast<std::uint32_t>(count & 0xFFFFFFFFULL);
}

void BeltWorld::step(double t, std::vector<DueDetection>& due) {
  if (!m_streamStart) return;
  const auto& conveyor = m_config.cell.conveyor;
  while (m_nextArrival < m_pieces.size() && arrivalOf(m_nextArrival) <= t) {
    const std::size_t i = m_nextArrival++;
    const sim::Workpiece& w = m_pieces[i];
    m_state[i] = State::OnBelt;
    m_log.write(arrivalOf(i), "workpiece",
                {{"id", w.id}, {"kind", std::string(sim::shape_of(w.kind).name)}, {"arrival_t", arrivalOf(i)},
                 {"y", w.y}, {"orientation", w.orientation}, {"detected", w.detected},
                 {"exposure_t", *m_streamStart + w.detection_time - m_config.cell.camera.detection_latency},
                 {"detection_t", *m_streamStart + w.detection_time}});
  }
  while (m_nextDetection < m_detectionOrder.size()) {
    const std::size_t i = m_detectionOrder[m_nextDetection];
    const sim::Workpiece& w = m_pieces[i];
    const double dueAt = *m_streamStart + w.detection_time;
    if (dueAt > t) break;
    ++m_nextDetection;
    if (!w.detected) continue;
    const double exposure = dueAt - m_config.cell.camera.detection_latency;
    DueDetection d;
    d.id = w.id;
    d.exposure = exposure;
    d.xBelt = conveyor.speed * (exposure - arrivalOf(i));
    d.yBelt = m_dir * (w.y - conveyor.center_y);
    double angle = m_dir > 0.0 ? w.orientation : w.orientation - kPi;
    angle = std::remainder(angle, 2.0 * kPi);
    if (angle >= kPi) angle -= 2.0 * kPi;
    d.angleDeg = angle * 180.0 / kPi;
    d.encoderRaw = encoderRaw(exposure);
    link::Detection det;
    det.id = w.id;
    det.kind = std::string(sim::shape_of(w.kind).name);
    det.x = d.xBelt;
    det.y = d.yBelt;
    det.angle = angle;
    det.encoder_count = static_cast<std::int64_t>(d.encoderRaw);
    d.line = link::format_detection_line(det);
    ++m_detected;
    if (detectionClients > 0) ++m_detectionsSent;
    std::string shown = d.line;
    if (!shown.empty() && shown.back() == '\n') shown.pop_back();
    m_log.write(dueAt, "detection", {{"id", w.id}, {"line", shown}, {"x_belt", d.xBelt}, {"y_belt", d.yBelt},
                                     {"angle_deg", d.angleDeg}, {"encoder_count", d.encoderRaw},
                                     {"exposure_t", exposure}, {"clients", detectionClients}});
    due.push_back(std::move(d));
  }
  // Workpieces passing the downstream end of the pick window (all move at one speed: in order).
  const double windowEnd = std::max(m_dir * m_config.cell.pick_window.x_min, m_dir * m_config.cell.pick_window.x_max);
  while (m_nextLeave < m_nextArrival && m_dir * beltPosition(m_nextLeave, t).x > windowEnd) {
    const std::size_t i = m_nextLeave++;
    if (m_state[i] == State::OnBelt) {
      ++m_left;
      m_log.write(t, "left", {{"id", i}});
    }
  }
  while (m_scanStart < m_nextArrival &&
         (m_state[m_scanStart] != State::OnBelt || m_dir * beltPosition(m_scanStart, t).x > m_reachLimit))
    ++m_scanStart;
}

void BeltWorld::toolMoved(const kinematics::Pose& tool, double) { m_tool = tool; }

void BeltWorld::vacuumChanged(bool on, const kinematics::Pose& tool, bool atRest, double t) {
  m_tool = tool;
  const ordered_json toolJson = {{"x", tool.x}, {"y", tool.y}, {"z", tool.z}};
  if (on) {
    if (m_held) return;
    std::optional<std::size_t> nearest;
    double best = 0.0;
    path::Point3 bestPos;
    for (std::size_t i = m_scanStart; i < m_nextArrival; ++i) {
      if (m_state[i] != State::OnBelt) continue;
      const path::Point3 p = beltPosition(i, t);
      const double d = std::hypot(p.x - tool.x, p.y - tool.y);
      if (!nearest || d < best) {
        nearest = i;
        best = d;
        bestPos = p;
      }
    }
    const double tol = m_config.tolerance;
    const bool atSurface = std::abs(tool.z - m_config.cell.conveyor.surface_z) <= tol;
    ordered_json j;
    j["id"] = nearest ? static_cast<long long>(*nearest) : -1LL;
    const char* reason = nullptr;
    if (!nearest) reason = "no_workpiece";
    else if (!atRest) reason = "moving";
    else if (!atSurface) reason = "not_at_surface";
    else if (best > tol) reason = "too_far";
    j["outcome"] = reason ? "miss" : "held";
    if (reason) j["reason"] = reason;
    j["tool"] = toolJson;
    if (nearest) {
      j["workpiece"] = {{"x", bestPos.x}, {"y", bestPos.y}};
      j["distance"] = best;
      j["kind"] = std::string(sim::shape_of(m_pieces[*nearest].kind).name);
    } else {
      j["workpiece"] = nullptr;
      j["distance"] = nullptr;
    }
    m_log.write(t, "pick", j);
    if (reason) {
      ++m_missedPicks;
      return;
    }
    m_held = *nearest;
    m_state[*nearest] = State::Held;
    ++m_picked;
    return;
  }
  if (!m_held) return;
  const std::size_t id = *m_held;
  m_held.reset();
  const auto& points = m_config.cell.output.place_points;
  int bestIndex = -1;
  double best = 0.0;
  for (std::size_t k = 0; k < points.size(); ++k) {
    const double d = std::sqrt((points[k].x - tool.x) * (points[k].x - tool.x) +
                               (points[k].y - tool.y) * (points[k].y - tool.y) +
                               (points[k].z - tool.z) * (points[k].z - tool.z));
    if (bestIndex < 0 || d < best) {
      bestIndex = static_cast<int>(k);
      best = d;
    }
  }
  const bool placed = bestIndex >= 0 && best <= m_config.tolerance;
  m_state[id] = placed ? State::Placed : State::Dropped;
  if (placed) ++m_placed;
  else ++m_dropped;
  m_log.write(t, "place", {{"id", id}, {"outcome", placed ? "placed" : "dropped"}, {"place_index", bestIndex},
                           {"tool", toolJson}, {"distance", best}, {"at_rest", atRest}});
}

ordered_json BeltWorld::summary() const {
  std::size_t onBelt = 0;
  for (std::size_t i = 0; i < m_nextArrival; ++i)
    if (m_state[i] == State::OnBelt) ++onBelt;
  return {{"generated", m_nextArrival}, {"detected", m_detected}, {"detections_sent", m_detectionsSent},
          {"picked", m_picked}, {"placed", m_placed}, {"dropped", m_dropped}, {"missed_picks", m_missedPicks},
          {"left", m_left}, {"on_belt", onBelt}, {"holding", m_held.has_value()}};
}

}  // namespace pickline::robotsim
