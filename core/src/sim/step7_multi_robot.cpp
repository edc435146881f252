// Several robots on one belt (docs/multi-robot.md): one stream, one PickScheduler per robot, a
// claiming strategy. Decisions are taken in global time order (robots free at the same time in
// upstream order, balanced assignments before robot decisions at the same time), so the line is
// deterministic for a seed and one robot gives exactly the one-robot simulation.
#include "pickline/sim/multi_robot.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <numeric>
#include <queue>

#include "pickline/pick/pick_area.hpp"
#include "pickline/sim/horizon_sequencing.hpp"
#include "pickline/sim/pick_scheduler.hpp"
#include "sim_internal.hpp"

namespace pickline::sim {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

// Upstream end of the cell's pick window along the belt (belt frame x) [mm].
double window_upstream(const cell::Cell& c) {
  return c.conveyor.direction == cell::BeltDirection::PositiveX ? c.pick_window.x_min : -c.pick_window.x_max;
}

struct Offer {
  double avail{0.0};
  std::size_t id{0};
  bool operator>(const Offer& o) const { return avail != o.avail ? avail > o.avail : id > o.id; }
};

struct Robot {
  std::optional<PickScheduler> scheduler;
  detail::BeltFrame frame;
  pick::PickArea area;
  std::priority_queue<Offer, std::vector<Offer>, std::greater<>> offers;
  std::vector<char> fed;  // per piece: given to the scheduler
  double free_at{0.0};    // next decision (busy) or free since (idle) [s]
  bool idle{false};       // waits for an offer
  double busy{0.0};
  double backlog{0.0};  // balanced: estimated cycles of the pieces assigned to it, undecided [s]
  double cycle_sum{0.0};
  double lead{0.0};  // longest pick move: a door move across the workspace, rest to rest [s]
  RobotStatistics stats;
};

void drop_event(WorkpieceEvent& e, MissCause cause, double t) {
  e.outcome = Outcome::Missed;
  e.cause = cause;
  e.decision_time = t;
}

}  // namespace

std::string_view to_string(ClaimStrategy claim) noexcept {
  return claim == ClaimStrategy::Balanced ? "balanced" : "upstream";
}

std::optional<ClaimStrategy> claim_from_string(std::string_view name) noexcept {
  if (name == "upstream") return ClaimStrategy::UpstreamFirst;
  if (name == "balanced") return ClaimStrategy::Balanced;
  return std::nullopt;
}

cell::Cell shifted_cell(const cell::Cell& cell, double dx) {
  cell::Cell c = cell;
  c.robot.base.x += dx;
  c.pick_window.x_min += dx;
  c.pick_window.x_max += dx;
  for (auto& p : c.output.place_points) p.x += dx;
  return c;
}

LineCells line_cells(const cell::Cell& cell, std::size_t count) {
  LineCells out;
  const std::size_t listed = cell.line.robots.size();
  if (count < 1 || count > kMaxRobots) {
    out.error = Validation::invalid("robots", fmt::format("robots must be in [1, {}], got {}", kMaxRobots, count));
    return out;
  }
  if (listed > 0 && listed != count) {
    out.error = Validation::invalid(
        "/line/robots", fmt::format("/line/robots lists {} robots, {} asked for (ask for {} or remove the list "
                                    "to space copies by /line/pitch)",
                                    listed, count, listed));
    return out;
  }
  const double dir = cell.conveyor.direction == cell::BeltDirection::PositiveX ? 1.0 : -1.0;
  for (std::size_t k = 0; k < count; ++k) {
    const double dx = listed > 0 ? cell.line.robots[k].offset_x : dir * cell.line.pitch * static_cast<double>(k);
    cell::Cell c = shifted_cell(cell, dx);
    c.line.robots.clear();
    out.cells.push_back(std::move(c));
  }
  return out;
}

LineResult simulate_line(const std::vector<cell::Cell>& given, const SimulationConfig& config, ClaimStrategy claim) {
  LineResult out;
  if (given.empty() || given.size() > kMaxRobots) {
    out.error = Validation::invalid("robots", fmt::format("robots must hold 1 to {} cells, got {}", kMaxRobots, given.size()));
    return out;
  }
  for (std::size_t k = 0; k < given.size(); ++k) {
    Validation v = given[k].validate();
    if (v.ok()) v = detail::check_move_sampling(given[k]);
    if (!v.ok()) {
      v.field = fmt::format("robots[{}]{}", k, v.field);
      v.message = fmt::format("robot {}: {}", k, v.message);
      out.error = v;
      return out;
    }
    if (given[k].conveyor != given[0].conveyor || given[k].camera != given[0].camera) {
      out.error = Validation::invalid(fmt::format("robots[{}]/conveyor", k),
                                      fmt::format("robot {}: conveyor I and camera must equal robot 0's (one belt)", k));
      return out;
    }
  }
  if (auto v = config.validate(); !v.ok()) {
    out.error = v;
    return out;
  }
  // Upstream order.
  std::vector<std::size_t> order(given.size());
  std::iota(order.begin(), order.end(), std::size_t{0});
  std::stable_sort(order.begin(), order.end(),
                   [&](std::size_t a, std::size_t b) { return window_upstream(given[a]) < window_upstream(given[b]); });
  for (std::size_t k : order) out.cells.push_back(given[k]);
  const std::vector<cell::Cell>& cells = out.cells;
  const std::size_t nr = cells.size();

  auto stream = generate_workpieces(cells[0], config.stream, config.count, config.seed);
  if (!stream.ok()) {
    out.error = stream.error;
    return out;
  }
  const std::vector<Workpiece>& pieces = stream.workpieces;
  const std::size_t n = pieces.size();
  const cell::PickStrategy& strategy0 = cells[0].strategy;
  (void)strategy0;

  std::vector<WorkpieceEvent> events(n);
  std::vector<char> decided(n, 0);
  std::vector<int> picked_by(n, -1);
  std::vector<int> owner(n, -1);  // balanced: the robot it was assigned to
  std::vector<double> estimate(n, 0.0);
  std::vector<char> estimate_open(n, 0);

  std::vector<Robot> robots(nr);
  for (std::size_t k = 0; k < nr; ++k) {
    Robot& r = robots[k];
    r.scheduler.emplace(cells[k]);
    r.frame = detail::belt_frame(cells[k]);
    r.area = detail::pick_area(cells[k], r.frame);
    r.fed.assign(n, 0);
    r.idle = true;
    const auto& h = cells[k].heights;
    const double diameter = 2.0 * kinematics::workspace(cells[k].robot).r_max;
    r.lead = path::door_times(diameter, h.up_height, h.down_height, h.arc_radius, cell::door_path_limits(cells[k])).t_total;
  }
  // Time the piece enters robot k's pick area [s] (+inf: never).
  auto entry_time = [&](std::size_t k, const Workpiece& w) {
    const auto st = pick::area_stretches(robots[k].area, robots[k].frame.frame.y_to_belt(w.y));
    if (st.empty()) return kInf;
    return w.arrival_time + (st.items[0].x_begin - robots[k].frame.entry_x) / robots[k].frame.speed;
  };

  // Detected pieces in order of availability (ties by id), as the one-robot simulation feeds them.
  std::vector<std::size_t> arrivals;
  for (std::size_t i = 0; i < n; ++i) {
    auto& e = events[i];
    const auto& w = pieces[i];
    detail::init_event(e, i, w);
    if (!w.detected) {
      drop_event(e, MissCause::NotDetected, w.detection_time);
      decided[i] = 1;
    } else {
      arrivals.push_back(i);
    }
  }
  std::stable_sort(arrivals.begin(), arrivals.end(),
                   [&](std::size_t a, std::size_t b) { return pieces[a].detection_time < pieces[b].detection_time; });

  auto close_estimate = [&](std::size_t id) {
    if (!estimate_open[id]) return;
    estimate_open[id] = 0;
    robots[static_cast<std::size_t>(owner[id])].backlog -= estimate[id];
  };
  // Offers the piece to robot `from` at `avail` and down the chain: robot k + 1 gets it when it
  // leaves robot k's pick area (its path meets no area of robot k: as soon as robot k may).
  auto offer_chain = [&](std::size_t id, std::size_t from, double avail) {
    for (std::size_t k = from; k < nr; ++k) {
      robots[k].offers.push({avail, id});
      const double exit = detail::area_exit_time(robots[k].area, robots[k].frame, pieces[id]);
      if (std::isfinite(exit)) avail = std::max(avail, exit);
    }
  };
  auto line_decided = [&](std::size_t id, int except) {
    decided[id] = 1;
    close_estimate(id);
    for (std::size_t k = 0; k < nr; ++k)
      if (static_cast<int>(k) != except) robots[k].scheduler->withdraw(id);
  };

  std::size_t next_assign = 0;  // balanced: next piece of `arrivals` to assign
  if (claim == ClaimStrategy::UpstreamFirst) {
    for (std::size_t id : arrivals) offer_chain(id, 0, pieces[id].detection_time);
    next_assign = arrivals.size();
  }

  auto wake = [&](Robot& r) -> double {
    if (!r.idle) return r.free_at;
    while (!r.offers.empty() && (decided[r.offers.top().id] || r.fed[r.offers.top().id])) r.offers.pop();
    if (r.offers.empty()) return kInf;
    return std::max(r.free_at, r.offers.top().avail);
  };

  for (;;) {
    double t_best = kInf;
    std::optional<std::size_t> who;
    bool assign = false;
    if (next_assign < arrivals.size()) {
      t_best = pieces[arrivals[next_assign]].detection_time;
      assign = true;
    }
    for (std::size_t k = 0; k < nr; ++k) {
      const double t = wake(robots[k]);
      if (t < t_best) {
        t_best = t;
        who = k;
        assign = false;
      }
    }
    if (!std::isfinite(t_best)) break;

    if (assign) {
      // Balanced: the robot predicted to finish the piece first (free time + backlog, then the
      // pick prediction and the place move from where it will be); none: the most upstream.
      const std::size_t id = arrivals[next_assign++];
      const double t0 = t_best;
      std::size_t best = 0;
      double best_finish = kInf, best_start = t0;
      for (std::size_t k = 0; k < nr; ++k) {
        Robot& r = robots[k];
        const double start = std::max(t0, r.free_at) + r.backlog;
        const SchedulerRobot& sr = r.scheduler->robot();
        const HorizonModel model(cells[k], {pieces[id]}, sr.point, sr.joints, sr.next_place);
        const double f = model.finish(0, 0, start);
        if (f < best_finish) {
          best_finish = f;
          best = k;
          best_start = start;
        }
      }
      owner[id] = static_cast<int>(best);
      if (std::isfinite(best_finish)) {
        estimate[id] = best_finish - best_start;
        estimate_open[id] = 1;
        robots[best].backlog += estimate[id];
      }
      // The assigned robot gets it at once if it is the most upstream one; a robot further down
      // from the time it could start its longest pick move to the piece's area entry (it would
      // otherwise commit now and hold above its area while the piece travels to it).
      const double avail = best == 0 ? t0 : std::max(t0, entry_time(best, pieces[id]) - robots[best].lead);
      offer_chain(id, best, std::isfinite(avail) ? avail : t0);
      continue;
    }

    const std::size_t k = *who;
    Robot& r = robots[k];
    const double t = t_best;
    while (!r.offers.empty() && r.offers.top().avail <= t) {
      const Offer o = r.offers.top();
      r.offers.pop();
      if (decided[o.id] || r.fed[o.id]) continue;
      r.fed[o.id] = 1;
      Workpiece w = pieces[o.id];
      w.detection_time = o.avail;  // available to this robot from then on
      r.scheduler->add(w);
    }
    SchedulerStep s = r.scheduler->step(t);
    for (const auto& d : s.dropped) {
      if (decided[d.workpiece]) continue;
      if (k + 1 == nr) {
        drop_event(events[d.workpiece], d.cause, d.time);
        line_decided(d.workpiece, static_cast<int>(k));
      } else {
        ++r.stats.handed_on;
        if (owner[d.workpiece] == static_cast<int>(k)) close_estimate(d.workpiece);
        // The next robot may take it from now on (its standing offer may be later).
        robots[k + 1].offers.push({std::max(pieces[d.workpiece].detection_time, d.time), d.workpiece});
      }
    }
    if (s.cycle) {
      const PickCycle& c = *s.cycle;
      const std::size_t id = c.workpiece;
      WorkpieceEvent& e = events[id];
      detail::record_pick(e, c);
      picked_by[id] = static_cast<int>(k);
      line_decided(id, static_cast<int>(k));
      r.busy += c.busy;
      ++r.stats.picked;
      r.cycle_sum += e.cycle_time;
      r.free_at = c.release_end;
      r.idle = false;
    } else if (r.scheduler->queued() > 0 || !s.dropped.empty()) {
      r.free_at = t;  // decide again at the same time
      r.idle = false;
    } else {
      r.free_at = t;
      r.idle = true;
    }
  }

  double busy = 0.0;
  for (const auto& r : robots) busy += r.busy;
  out.stats = detail::statistics(events, decided, busy / static_cast<double>(nr));
  const double duration = out.stats.duration;
  for (auto& r : robots) {
    RobotStatistics rs = r.stats;
    rs.picks_per_minute = duration > 0.0 ? static_cast<double>(rs.picked) * 60.0 / duration : 0.0;
    rs.utilization = duration > 0.0 ? std::min(1.0, r.busy / duration) : 0.0;
    rs.cycle_mean = rs.picked > 0 ? r.cycle_sum / static_cast<double>(rs.picked) : 0.0;
    out.robots.push_back(rs);
  }
  out.picked_by = std::move(picked_by);
  if (config.record_events) out.events = std::move(events);
  return out;
}

ZeroMissRate zero_miss_rate(const std::vector<cell::Cell>& robots, const SimulationConfig& config,
                            ClaimStrategy claim, double step, double max_rate) {
  ZeroMissRate out;
  if (!(step > 0.0) || !(max_rate >= step) || !(max_rate <= 60000.0) || max_rate / step > 1e6) {
    out.error = Validation::invalid(
        "step", fmt::format("the rate step must be > 0 and max_rate in [step, 60000] with at most 1e6 steps "
                            "[1/min], got step {} and max_rate {}",
                            step, max_rate));
    return out;
  }
  SimulationConfig c = config;
  c.record_events = false;
  for (std::size_t k = 1;; ++k) {
    const double rate = step * static_cast<double>(k);
    if (rate > max_rate * (1.0 + 1e-12)) break;
    c.stream.rate = rate;
    const LineResult r = simulate_line(robots, c, claim);
    ++out.runs;
    if (!r.ok()) {
      out.error = r.error;
      return out;
    }
    if (r.stats.missed > 0) {
      out.first_miss = rate;
      break;
    }
    out.rate = rate;
  }
  return out;
}

}  // namespace pickline::sim
