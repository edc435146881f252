// Closed loop, summary: the figures of a `pickline-cli run` from its per-workpiece records, and
// their JSON form (the one text `run` prints and issue 10's `replay` must reproduce).

#include <algorithm>
#include <limits>
#include <cmath>
#include <map>
#include <nlohmann/json.hpp>
#include <numeric>

#include "pickline/sim/closed_loop.hpp"

namespace pickline::sim {

namespace {

using ordered = nlohmann::ordered_json;

ErrorStatistics statistics_of(const std::vector<double>& values) {
  ErrorStatistics s;
  s.count = values.size();
  if (values.empty()) return s;
  s.mean = std::accumulate(values.begin(), values.end(), 0.0) / static_cast<double>(values.size());
  s.p95 = percentile(values, 0.95);
  s.max = *std::max_element(values.begin(), values.end());
  return s;
}

ordered number(double v) { return std::isfinite(v) ? ordered(v) : ordered(nullptr); }

ordered stats_json(const ErrorStatistics& s) {
  ordered j;
  j["mean"] = number(s.mean);
  j["p95"] = number(s.p95);
  j["max"] = number(s.max);
  j["count"] = s.count;
  return j;
}

}  // namespace

std::string_view to_string(RunMissCause cause) noexcept {
  switch (cause) {
    case RunMissCause::NotDetected:
      return "not_detected";
    case RunMissCause::Unreachable:
      return "unreachable";
    case RunMissCause::JointLimit:
      return "joint_limit";
    case RunMissCause::LeftWhileBusy:
      return "left_while_busy";
    case RunMissCause::GripMissed:
      return "grip_missed";
    case RunMissCause::Refused:
      return "refused";
    case RunMissCause::LinkLost:
      return "link_lost";
    case RunMissCause::Alarm:
      return "alarm";
    case RunMissCause::Unfinished:
      return "unfinished";
  }
  return "unfinished";
}

RunMissCause run_cause(MissCause cause) noexcept {
  switch (cause) {
    case MissCause::NotDetected:
      return RunMissCause::NotDetected;
    case MissCause::UnreachableInTime:
      return RunMissCause::Unreachable;
    case MissCause::JointLimit:
      return RunMissCause::JointLimit;
    case MissCause::LeftWhileBusy:
      return RunMissCause::LeftWhileBusy;
  }
  return RunMissCause::Unreachable;
}

RunSummary summarize(const std::vector<RunRecord>& records, RunContext context) {
  RunSummary s;
  s.generated = records.size();
  std::vector<double> timing;
  std::vector<double> position;
  double bias = 0.0;
  // Per epoch: first arrival at the belt entry, last event (release end or drop).
  struct Span {
    double first{std::numeric_limits<double>::infinity()};
    double last{-std::numeric_limits<double>::infinity()};
  };
  std::map<std::size_t, Span> spans;
  for (const RunRecord& r : records) {
    if (r.detected) {
      ++s.detected;
      Span& sp = spans[r.epoch];
      sp.first = std::min(sp.first, r.arrival_time);
      sp.last = std::max(sp.last, r.arrival_time);
      if (r.decided) sp.last = std::max(sp.last, r.picked ? r.release_end : r.decision_time);
    }
    if (r.picked) {
      ++s.picked;
      if (r.measured) {
        timing.push_back(std::abs(r.timing_error) * 1e3);
        bias += r.timing_error * 1e3;
        position.push_back(r.position_error);
      } else {
        ++s.unmeasured_picks;
      }
    } else {
      ++s.miss_causes[static_cast<std::size_t>(r.cause)];
    }
  }
  s.missed = s.generated - s.picked;
  for (const auto& [epoch, sp] : spans)
    if (sp.last > sp.first) s.duration += sp.last - sp.first;
  s.picks_per_minute = s.duration > 0.0 ? static_cast<double>(s.picked) * 60.0 / s.duration : 0.0;
  s.timing_error_ms = statistics_of(timing);
  s.timing_bias_ms = timing.empty() ? 0.0 : bias / static_cast<double>(timing.size());
  s.position_error_mm = statistics_of(position);
  s.context = std::move(context);
  return s;
}

std::string run_summary_json(const RunSummary& s) {
  ordered j;
  j["generated"] = s.generated;
  j["detected"] = s.detected;
  j["picked"] = s.picked;
  j["missed"] = s.missed;
  ordered causes;
  for (std::size_t i = 0; i < kRunMissCauseCount; ++i)
    causes[std::string(to_string(static_cast<RunMissCause>(i)))] = s.miss_causes[i];
  j["miss_causes"] = causes;
  j["picks_per_min"] = number(s.picks_per_minute);
  j["duration_s"] = number(s.duration);
  j["pick_timing_error_ms"] = stats_json(s.timing_error_ms);
  j["pick_timing_bias_ms"] = number(s.timing_bias_ms);
  j["pick_position_error_mm"] = stats_json(s.position_error_mm);
  j["unmeasured_picks"] = s.unmeasured_picks;
  ordered alarms = ordered::array();
  for (const RunAlarm& a : s.context.alarms) {
    ordered x;
    x["time_s"] = number(a.time);
    x["epoch"] = a.epoch;
    x["id"] = a.id;
    x["servo"] = a.servo;
    x["text"] = a.text;
    alarms.push_back(x);
  }
  j["alarms"] = alarms;
  ordered refused = ordered::array();
  for (const RunRefusal& r : s.context.refusals) {
    ordered x;
    x["time_s"] = number(r.time);
    x["workpiece"] = r.workpiece ? ordered(*r.workpiece) : ordered(nullptr);
    x["command"] = r.command;
    x["error_id"] = r.error_id;
    x["message"] = r.message;
    refused.push_back(x);
  }
  j["refused"] = refused;
  j["reconnects"] = s.context.reconnects;
  j["malformed_detections"] = s.context.malformed_detections;
  j["duplicate_detections"] = s.context.duplicate_detections;
  j["chain_slips"] = s.context.chain_slips;
  j["belt_speed_mm_s"] = number(s.context.belt_speed);
  j["end"] = s.context.end;
  return j.dump(2) + "\n";
}

std::string run_record_json(const RunRecord& r) {
  ordered j;
  j["id"] = r.id;
  j["kind"] = r.kind;
  j["epoch"] = r.epoch;
  j["detected"] = r.detected;
  j["outcome"] = r.picked ? "picked" : (r.decided || !r.detected ? "missed" : "unfinished");
  j["cause"] = r.picked ? ordered(nullptr) : ordered(std::string(to_string(r.cause)));
  j["detection_time"] = number(r.detection_time);
  j["arrival_time"] = number(r.arrival_time);
  if (r.detected) {
    j["detection_x"] = number(r.detection_x);
    j["detection_y"] = number(r.detection_y);
  }
  j["decision_time"] = number(r.decision_time);
  if (r.place_index >= 0) {
    j["planned_pick_time"] = number(r.planned_pick_time);
    j["pick_x"] = number(r.pick_x);
    j["pick_y"] = number(r.pick_y);
    j["place_index"] = r.place_index;
  }
  if (r.measured) {
    j["measured_pick_time"] = number(r.measured_pick_time);
    j["tool_x"] = number(r.tool_x);
    j["tool_y"] = number(r.tool_y);
    j["piece_x"] = number(r.piece_x);
    j["piece_y"] = number(r.piece_y);
    j["timing_error_ms"] = number(r.timing_error * 1e3);
    j["position_error_mm"] = number(r.position_error);
  }
  if (r.error_id != 0) j["error_id"] = r.error_id;
  if (!r.message.empty()) j["message"] = r.message;
  return j.dump();
}

}  // namespace pickline::sim
