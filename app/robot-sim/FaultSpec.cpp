#include "FaultSpec.h"

#include <algorithm>
#include <cctype>
#include <cmath>

#include "pickline/link/dobot_text.hpp"

namespace pickline::robotsim {

const char* faultTargetName(FaultTarget target) noexcept {
  switch (target) {
    case FaultTarget::Dashboard: return "dashboard";
    case FaultTarget::Motion: return "motion";
    case FaultTarget::Feedback: return "feedback";
    case FaultTarget::Epson: return "epson";
    case FaultTarget::Encoder: return "encoder";
    case FaultTarget::Detections: return "detections";
    case FaultTarget::All: return "all";
  }
  return "?";
}

namespace {

std::string lower(std::string_view s) {
  std::string out(s);
  std::transform(out.begin(), out.end(), out.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return out;
}

struct Reader {
  const std::vector<std::string>& p;
  FaultParse& out;
  // Parameter n (1-based) as a number in [lo, hi]; false (and the error set) otherwise.
  bool number(std::size_t n, double lo, double hi, double& value) {
    const auto v = link::parse_number(p[n - 1]);
    if (!v) return fail(-30000 - static_cast<int>(n), "parameter " + std::to_string(n) + " must be a number, got '" + p[n - 1] + "'");
    if (!(*v >= lo && *v <= hi))
      return fail(-40000 - static_cast<int>(n), "parameter " + std::to_string(n) + " must be in [" + link::format_number(lo) +
                                                     ", " + link::format_number(hi) + "], got " + p[n - 1]);
    value = *v;
    return true;
  }
  bool integer(std::size_t n, int lo, int hi, int& value) {
    const auto v = link::parse_int(p[n - 1]);
    if (!v) return fail(-30000 - static_cast<int>(n), "parameter " + std::to_string(n) + " must be an integer, got '" + p[n - 1] + "'");
    if (*v < lo || *v > hi)
      return fail(-40000 - static_cast<int>(n), "parameter " + std::to_string(n) + " must be in [" + std::to_string(lo) + ", " +
                                                     std::to_string(hi) + "], got " + p[n - 1]);
    value = *v;
    return true;
  }
  bool count(std::size_t lo, std::size_t hi) {
    if (p.size() < lo || p.size() > hi)
      return fail(-20000, "SimFault(" + p[0] + ",...) takes " + std::to_string(lo - 1) +
                              (hi > lo ? " to " + std::to_string(hi - 1) : "") + " parameters after the kind, got " +
                              std::to_string(p.size() - 1));
    return true;
  }
  bool fail(int id, std::string message) {
    out.errorId = id;
    out.message = std::move(message);
    return false;
  }
};

}  // namespace

FaultParse parseFault(const std::vector<std::string>& params) {
  FaultParse out;
  if (params.empty()) {
    out.errorId = -20000;
    out.message = "SimFault needs a kind: drop, down, stall, refuse, alarm, estop, pause, latency, split, coalesce, clear";
    return out;
  }
  std::string text;
  for (std::size_t i = 0; i < params.size(); ++i) text += (i ? "," : "") + params[i];
  out.spec.text = text;
  Reader r{params, out};
  const std::string kind = lower(params[0]);
  FaultSpec& s = out.spec;
  constexpr double kMaxSeconds = 1e6;
  if (kind == "drop" || kind == "down") {
    s.kind = kind == "drop" ? FaultSpec::Kind::Drop : FaultSpec::Kind::Down;
    if (!r.count(3, 3)) return out;
    const std::string target = lower(params[1]);
    bool found = false;
    for (FaultTarget t : {FaultTarget::Dashboard, FaultTarget::Motion, FaultTarget::Feedback, FaultTarget::Epson,
                          FaultTarget::Encoder, FaultTarget::Detections, FaultTarget::All})
      if (target == faultTargetName(t)) {
        s.target = t;
        found = true;
      }
    if (!found) {
      r.fail(-40002, "parameter 2 must be dashboard, motion, feedback, epson, encoder, detections or all, got '" + params[1] + "'");
      return out;
    }
    r.number(3, 0.0, kMaxSeconds, s.seconds);
  } else if (kind == "stall") {
    s.kind = FaultSpec::Kind::Stall;
    if (r.count(2, 2)) r.number(2, 0.0, kMaxSeconds, s.seconds);
  } else if (kind == "refuse") {
    s.kind = FaultSpec::Kind::Refuse;
    if (!r.count(2, 3) || !r.number(2, 0.0, kMaxSeconds, s.seconds)) return out;
    s.id = -1;
    if (params.size() == 3) r.integer(3, -1000000, -1, s.id);
  } else if (kind == "alarm") {
    s.kind = FaultSpec::Kind::Alarm;
    if (!r.count(2, 3) || !r.integer(2, -1000000, 1000000, s.id)) return out;
    if (params.size() == 3) r.integer(3, 0, 6, s.servo);
  } else if (kind == "estop" || kind == "pause" || kind == "clear") {
    s.kind = kind == "estop" ? FaultSpec::Kind::Estop : kind == "pause" ? FaultSpec::Kind::Pause : FaultSpec::Kind::Clear;
    r.count(1, 1);
  } else if (kind == "latency") {
    s.kind = FaultSpec::Kind::Latency;
    if (!r.count(2, 3) || !r.number(2, 0.0, 60000.0, s.latencyMs)) return out;
    if (params.size() == 3 && r.number(3, 0.0, 60000.0, s.jitterMs) && s.jitterMs > s.latencyMs)
      r.fail(-40003, "parameter 3 (jitter) must not exceed the latency " + params[1] + " ms, got " + params[2]);
  } else if (kind == "split" || kind == "coalesce") {
    s.kind = kind == "split" ? FaultSpec::Kind::Split : FaultSpec::Kind::Coalesce;
    if (r.count(2, 2)) r.integer(2, 1, kind == "split" ? 65536 : 1000, s.count);
  } else {
    r.fail(-40001, "parameter 1 must be drop, down, stall, refuse, alarm, estop, pause, latency, split, coalesce or clear, got '" +
                       params[0] + "'");
  }
  return out;
}

FaultParse parseFault(std::string_view text) {
  std::vector<std::string> params;
  std::string cur;
  for (char c : text) {
    if (c == ',') {
      params.push_back(cur);
      cur.clear();
    } else if (c != ' ') {
      cur += c;
    }
  }
  params.push_back(cur);
  if (params.size() == 1 && params[0].empty()) params.clear();
  return parseFault(params);
}

}  // namespace pickline::robotsim
