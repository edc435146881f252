// The Dashboard's counters from the loop's event lines and status (docs/dashboard.md).
#include "run_counters.hpp"

#include <algorithm>
#include <functional>
#include <nlohmann/json.hpp>
#include <optional>

namespace pickline::cellrun {

namespace {

double numberOr(const nlohmann::json& j, const char* key, double fallback) {
  const auto it = j.find(key);
  return it != j.end() && it->is_number() ? it->get<double>() : fallback;
}

std::optional<sim::RunMissCause> causeFrom(const nlohmann::json& j) {
  const auto it = j.find("cause");
  if (it == j.end() || !it->is_string()) return std::nullopt;
  const std::string text = it->get<std::string>();
  for (std::size_t i = 0; i < sim::kRunMissCauseCount; ++i)
    if (sim::to_string(static_cast<sim::RunMissCause>(i)) == text) return static_cast<sim::RunMissCause>(i);
  return std::nullopt;
}

}  // namespace

RunCounters::RunCounters(double windowS, std::size_t trendPoints)
    : m_windowS(std::clamp(windowS, 1e-3, 1e6)), m_trendPoints(std::max<std::size_t>(trendPoints, 2)) {}

void RunCounters::setWindowExit(double exitDistanceMm, double beltSpeed) {
  m_exitDistance = exitDistanceMm;
  m_beltSpeed = beltSpeed;
}

void RunCounters::beginRun() {
  if (m_shiftStart >= 0.0) m_shiftSpanBefore += std::max(m_now - m_shiftStart, 0.0);
  m_shiftStart = -1.0;
  m_recent.clear();
  m_exits.clear();
  m_lastPick = -1.0;
  m_now = 0.0;
  m_end.clear();
  m_hasStatus = false;
}

void RunCounters::resetShift() {
  beginRun();
  m_shift = PickCounts{};
  m_shiftSpanBefore = 0.0;
  m_left = 0;
  m_detected = 0;
  m_cycle.clear();
  m_timing.clear();
  m_position.clear();
  std::erase_if(m_alarms, [](const AlarmEntry& a) { return a.cleared(); });
}

void RunCounters::push(std::deque<TrendPoint>& trend, TrendPoint p) {
  trend.push_back(p);
  while (trend.size() > m_trendPoints) trend.pop_front();
}

bool RunCounters::addEvent(std::string_view text) {
  const auto j = nlohmann::json::parse(text, nullptr, false);
  if (j.is_discarded() || !j.is_object()) return false;
  ++m_events;
  if (const auto e = j.find("event"); e != j.end()) {
    if (e->is_string() && *e == "end") m_end = j.value("end", std::string());
    return true;
  }
  const auto outcome = j.find("outcome");
  if (outcome == j.end() || !outcome->is_string()) return true;
  const bool detected = j.value("detected", false);
  if (detected) ++m_detected;
  if (*outcome == "picked") {
    const bool measured = j.contains("measured_pick_time") && j.at("measured_pick_time").is_number();
    const double t = measured ? j.at("measured_pick_time").get<double>() : numberOr(j, "planned_pick_time", m_now);
    ++m_shift.picked;
    m_recent.push_back({t, true, sim::RunMissCause::Unfinished});
    // Cycle time: from one pick instant to the next (the robot's rate while it picks).
    if (m_lastPick >= 0.0 && t > m_lastPick) push(m_cycle, {t, t - m_lastPick});
    m_lastPick = std::max(m_lastPick, t);
    if (measured) {
      push(m_timing, {t, numberOr(j, "timing_error_ms", 0.0)});
      push(m_position, {t, numberOr(j, "position_error_mm", 0.0)});
    }
    return true;
  }
  // missed (or unfinished at the end of the run): a miss by its cause.
  const sim::RunMissCause cause = causeFrom(j).value_or(sim::RunMissCause::Unfinished);
  ++m_shift.missed;
  ++m_shift.missCauses[static_cast<std::size_t>(cause)];
  const double t = detected ? numberOr(j, "decision_time", m_now) : m_now;
  m_recent.push_back({t, false, cause});
  // When it leaves the pick window: its arrival at the belt entry plus the travel to the exit.
  if (detected && m_beltSpeed > 0.0) {
    m_exits.push_back(numberOr(j, "arrival_time", t) + m_exitDistance / m_beltSpeed);
    std::push_heap(m_exits.begin(), m_exits.end(), std::greater<>());
  } else {
    ++m_left;  // an id gap: generated, never reported, long gone
  }
  advance(m_now);
  return true;
}

void RunCounters::advance(double now) {
  while (!m_exits.empty() && m_exits.front() <= now) {
    std::pop_heap(m_exits.begin(), m_exits.end(), std::greater<>());
    m_exits.pop_back();
    ++m_left;
  }
  // Outcomes arrive roughly in time order; keep a margin of one window behind.
  while (!m_recent.empty() && m_recent.front().t < now - 2.0 * m_windowS) m_recent.pop_front();
}

void RunCounters::addStatus(const RunStatus& status, double utc) {
  m_status = status;
  m_hasStatus = true;
  if (status.timeValid && status.controllerS > 0.0) {
    if (m_shiftStart < 0.0) m_shiftStart = status.controllerS;
    m_now = std::max(m_now, status.controllerS);
    advance(m_now);
  }
  const double span = m_shiftSpanBefore + (m_shiftStart >= 0.0 ? std::max(m_now - m_shiftStart, 0.0) : 0.0);
  m_shift.spanS = span;
  m_shift.picksPerMinute = span > 0.0 ? static_cast<double>(m_shift.picked) / span * 60.0 : 0.0;
  // Alarms: a new active one is raised now; an active one no longer in the list is cleared now.
  for (const ActiveAlarm& a : status.alarms) {
    const bool known = std::any_of(m_alarms.begin(), m_alarms.end(), [&](const AlarmEntry& e) {
      return !e.cleared() && e.id == a.id && e.servo == a.servo;
    });
    if (!known) m_alarms.push_back({a.id, a.servo, a.text, utc, 0.0, 0.0});
  }
  for (AlarmEntry& e : m_alarms) {
    if (e.cleared()) continue;
    const bool active = std::any_of(status.alarms.begin(), status.alarms.end(),
                                    [&](const ActiveAlarm& a) { return a.id == e.id && a.servo == e.servo; });
    if (!active) e.clearedUtc = utc;
  }
}

bool RunCounters::acknowledge(std::size_t index, double utc) {
  if (index >= m_alarms.size() || m_alarms[index].acknowledged()) return false;
  m_alarms[index].acknowledgedUtc = utc;
  return true;
}

PickCounts RunCounters::window() const {
  PickCounts c;
  const double from = m_now - m_windowS;
  for (const Outcome& o : m_recent) {
    if (o.t < from || o.t > m_now + 1e-9) continue;
    if (o.picked) {
      ++c.picked;
    } else {
      ++c.missed;
      ++c.missCauses[static_cast<std::size_t>(o.cause)];
    }
  }
  c.spanS = m_shiftStart >= 0.0 ? std::min(m_windowS, std::max(m_now - m_shiftStart, 0.0)) : 0.0;
  c.picksPerMinute = c.spanS > 0.0 ? static_cast<double>(c.picked) / c.spanS * 60.0 : 0.0;
  return c;
}

}  // namespace pickline::cellrun
