// `pickline-cli run`: the I/O and timing layer of closed-loop picking (docs/closed-loop.md).
//
// One time base, the controller's clock C (the feedback's TimeStamp): the wall clock maps to it
// through ClockSync (the freshest packets), the belt through BeltTrack (encoder readings
// stamped in C), a detection through its latched encoder count (exposure instant in C). The
// scheduler (core) decides in C; each committed cycle becomes a chain of controller commands
// whose start instants are planned in C. In queue timing the chain never runs dry (timed rests
// fill the gaps), so the controller's own queue times every move; the client only has to stay
// `lead` ahead. Every door move's start is measured from the feedback; a move that started off
// its plan shifts the rest of the chain (a slip). Picks are judged from the feedback's vacuum
// output and held input, their timing and position errors measured from the final descent.
#include "closed_loop_run.hpp"

#include <fmt/format.h>

#include <QCoreApplication>
#include <QEventLoop>
#include <QObject>
#include <QTimer>
#include <algorithm>
#include <cctype>
#include <atomic>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <deque>
#include <map>
#include <numbers>
#include <optional>
#include <set>
#include <span>
#include <nlohmann/json.hpp>
#include <vector>

#include "DetectionsSession.h"
#include "DobotSession.h"
#include "EncoderSession.h"
#include "LinkManager.h"
#include "pickline/link/clock_sync.hpp"
#include "pickline/sim/pick_scheduler.hpp"
#include "run_control.hpp"
#include "run_hooks.hpp"

namespace pickline::cellrun {

namespace {

using comms::monotonicNs;

std::atomic<int> g_signal{0};
extern "C" void onSignal(int sig) { g_signal.store(sig); }

double wallNow() { return static_cast<double>(monotonicNs()) * 1e-9; }

std::string quoted(const std::string& text) { return nlohmann::json(text).dump(); }

//! Wait(ms) in the controller's motion queue (docs/closed-loop.md): a rest the controller times.
link::DobotCall waitCall(double ms) {
  link::DobotCall c;
  c.command = link::DobotCommand::Wait;
  c.wait_ms = std::clamp(ms, 0.0, link::kMaxWaitMs);
  return c;
}

//! How late a move may start and still be found in the feedback [s, controller time]: no other
//! move rises from the same point within it (the next one from a place point is a cycle away).
constexpr double kLateStart = 3.0;

enum class Role { Filler, Hold, Home, PickJump, VacuumOn, Grip, PlaceJump, VacuumOff, Release, Recovery };

const char* roleName(Role r) {
  switch (r) {
    case Role::Filler: return "filler";
    case Role::Hold: return "hold";
    case Role::Home: return "home";
    case Role::PickJump: return "pick";
    case Role::VacuumOn: return "vacuum_on";
    case Role::Grip: return "grip";
    case Role::PlaceJump: return "place";
    case Role::VacuumOff: return "vacuum_off";
    case Role::Release: return "release";
    case Role::Recovery: return "recovery";
  }
  return "?";
}

// One command of the chain with its planned controller-time start.
struct Item {
  Role role{Role::Filler};
  bool rest{false};  // a timed rest (Wait): in send timing it is not sent
  link::DobotCall call;
  double start{0.0};     // planned start [s, C] (shifted when a slip is measured)
  double duration{0.0};  // [s]
  int cycle{-1};         // index into cycles, or -1
  std::optional<path::DoorPath> door;  // Jumps: the sequential door path (a blended move's twin: same rise and descent)
  path::Point3 target;                 // Jumps: target [cell]
  quint64 request{0};
  bool sent{false};
  bool confirmed{false};
  bool startMeasured{false};  // Jumps: the feedback showed its start (or gave up)
  bool timed{false};          // send timing: sent to start at `start` on arrival (not queued behind)
  [[nodiscard]] double end() const { return start + duration; }
};

// A committed cycle and what the feedback showed of it.
struct LiveCycle {
  sim::PickCycle plan;  // as planned (the record keeps the planned pick instant)
  std::size_t record{0};
  double pickStart{0.0};  // expected start of the pick Jump [C] (shifted with slips)
  double pickTime{0.0};   // expected pick instant [C]
  double placeEnd{0.0};   // expected arrival at the place point [C]
  double releaseEnd{0.0};
  bool arrivalMeasured{false};
  std::optional<sim::MeasuredInstant> arrival;
  bool vacuumOn{false};   // its vacuum-on was seen executed (the feedback's DO rising edge)
  bool held{false};       // the held input was high while its vacuum was on
  bool vacuumOff{false};  // its vacuum-off was seen executed
  bool released{false};   // held, then let go (the vacuum went off)
  bool resolved{false};
};

class ClosedLoop {
 public:
  explicit ClosedLoop(const RunConfig& config);
  RunOutcome run();

 private:
  enum class State { Connecting, Preparing, Enabling, Homing, Running, Reconnecting, Done };

  // time
  [[nodiscard]] double ctrlNow() const { return m_clock.remote_at(wallNow()); }
  [[nodiscard]] double ctrlAt(qint64 ns) const { return m_clock.remote_at(static_cast<double>(ns) * 1e-9); }
  // The belt model is kept against K * the wall clock (the controller's clock without its offset),
  // so that a later, better offset estimate applies to the readings already taken.
  [[nodiscard]] double scaledLocal(qint64 ns) const { return m_k * static_cast<double>(ns) * 1e-9; }
  [[nodiscard]] double beltTimeAt(double travel) const { return m_belt.time_at(travel) + m_clock.offset(); }
  [[nodiscard]] bool timeValid() const { return m_clock.samples() >= 8 && m_belt.samples() >= 8; }

  // frames
  [[nodiscard]] link::CartesianPose toBase(const path::Point3& p, double phi) const;
  [[nodiscard]] sim::ToolSample toCell(const link::CartesianPose& b, double t) const;

  // inputs
  void onFeedback(const comms::DobotFeedbackSample& s);
  void onEncoder(const comms::EncoderSample& s);
  void onDetection(const comms::DetectionSample& s);
  void processDetection(const comms::DetectionSample& s);
  void onReply(quint64 id, link::DobotCommand command, const link::DobotReply& reply);
  void onFailed(quint64 id, link::DobotCommand command, int errorId, const QString& message);
  void onModeChanged(qint64 mode);
  void onAlarms(const std::vector<link::DobotAlarm>& alarms);
  void onConnectionChange();

  // control
  void tick();
  void prepare();
  void decide();
  void appendCycle(const sim::PickCycle& c);
  void appendRest(Role role, double duration, int cycle);
  void appendJump(Role role, const path::DoorPath& door, const std::optional<path::BlendedDoorPath>& blended,
                  const path::Point3& target, double phi, int arch, int cycle);
  void appendVacuum(bool on, int cycle);
  void dispatch();
  void measureStarts(double horizon);
  [[nodiscard]] std::span<const sim::ToolSample> samplesBetween(double t0, double t1) const;
  void resolveCycles(double horizon);
  void applyShift(std::size_t fromItem, double delta);
  void resolve(LiveCycle& c, bool picked, sim::RunMissCause cause, const std::string& message);
  void loseRobot(const std::string& why);
  // Records a refusal at controller time `now` (summary, stderr, `refused` event); returns the
  // workpiece of its cycle.
  std::optional<std::uint64_t> recordRefusal(double now, const Item& refused, int errorId, const std::string& text,
                                             bool alarm);
  void recoverAfterRefusal(const Item& refused, int errorId, const QString& message);
  void settleRefusal();
  void dropScheduler(const std::vector<sim::SchedulerDrop>& drops,
                     std::optional<sim::RunMissCause> override = std::nullopt, const std::string& message = {});
  void startHoming();
  [[nodiscard]] double sendLead() const;
  [[nodiscard]] std::string callText(const link::DobotCall& call) const;
  void finish(const std::string& end, int exitCode, const std::string& error);
  [[nodiscard]] bool allLinksUp() const;
  struct HomeMove {
    path::DoorPath door;                          // the sequential door path
    std::optional<path::BlendedDoorPath> blended;  // blended cell: the executed move
  };
  [[nodiscard]] HomeMove homePath(const path::Point3& from, std::size_t place) const;
  void event(const std::string& json);
  void warn(const std::string& text);
  // The GUI's Dashboard (docs/dashboard.md): operator requests, the alarm hold, the status.
  void takeRequests(const std::vector<RunRequest>& requests);
  void abortCycles(sim::RunMissCause cause, const std::string& why);
  void restartLine(const std::string& why);
  void sendStatus(double wall);
  [[nodiscard]] LineState lineState() const;

  const RunConfig m_config;
  const cell::Cell& m_cell;
  const double m_k;  // time scale
  comms::LinkManager m_manager;
  std::unique_ptr<comms::DobotSession> m_robot;
  std::unique_ptr<comms::EncoderSession> m_encoder;
  std::unique_ptr<comms::DetectionsSession> m_detections;
  QObject m_ctx;
  QEventLoop m_loop;
  QTimer m_timer;
  QTimer m_sendTimer;  // send timing: fires at the instant a timed command must leave
  std::FILE* m_events{nullptr};

  link::ClockSync m_clock;
  link::BeltTrack m_belt;
  sim::PickScheduler m_scheduler;

  State m_state{State::Connecting};
  double m_stateSince{0.0};      // wall
  double m_linksDownSince{-1.0};  // wall; -1 = all up
  double m_startWall{0.0};
  quint64 m_pendingRequest{0};   // Enabling / Homing: the request awaited
  bool m_pendingOk{false};
  double m_lastFeedbackC{-1e300};
  double m_horizon{-1e300};  // newest feedback time [C]
  std::int64_t m_mode{0};
  double m_modeSince{0.0};
  bool m_alarmStop{false};
  double m_alarmSeenWall{0.0};
  bool m_rateChecked{false};
  double m_rateStartLocal{-1.0};
  double m_rateFirstLocal{-1.0};
  double m_rateStartRemote{0.0};

  RunTiming m_timing{RunTiming::Queue};
  int m_enableAttempts{0};
  double m_sendBias{0.0};  // send timing: mean measured start error of timed sends [s, C]
  double m_lastEnableWall{0.0};
  path::Point3 m_lastQueuedTarget;  // target of the last Jump the controller accepted [cell]
  std::deque<Item> m_chain;
  double m_chainEnd{0.0};  // planned end of the last item [C]
  std::vector<LiveCycle> m_cycles;
  std::size_t m_firstOpen{0};  // cycles before it are resolved
  int m_consecutiveRefusals{0};
  // A refused command is judged with the controller's state that follows it: the refusal waits
  // for the next feedback packet (8 ms). If that packet shows an alarm (RobotMode 9), the refusal
  // was the alarm's (a Wait or Jump in flight when the alarm came) and the alarm handling takes
  // over; otherwise the line recovers from the refusal (recoverAfterRefusal). Without the wait, a
  // refusal that overtakes the feedback's mode 9 made the loop send recovery moves into the alarm
  // and end the run as "refused" before the alarm's texts arrived.
  struct HeldRefusal {
    Item item;
    int errorId{0};
    QString message;
    quint64 afterSequence{0};  // the feedback packet count when the refusal came
    double wall{0.0};          // when it came [s, wall]
  };
  std::optional<HeldRefusal> m_heldRefusal;
  quint64 m_feedbackSequence{0};

  std::vector<sim::ToolSample> m_samples;
  struct Bits {
    double t;
    std::uint64_t di;
    std::uint64_t dout;
  };
  std::deque<Bits> m_bits;
  // The vacuum edges in the feedback belong to the cycles in the order their vacuum-on commands
  // were queued (one robot, one queue): cycles whose DO(on) the controller accepted, not yet seen.
  std::deque<int> m_vacuumOrder;
  int m_vacuumCycle{-1};  // the cycle whose vacuum is on now
  bool m_prevVacuum{false};

  std::vector<sim::RunRecord> m_records;
  std::vector<sim::Workpiece> m_pieces;  // per record: the workpiece model (cell frame, C)
  std::map<std::pair<std::size_t, std::uint64_t>, std::size_t> m_recordOf;
  std::map<std::size_t, std::set<std::uint64_t>> m_idsSeen;  // per detection epoch
  std::size_t m_detectionEpoch{0};
  bool m_detectionsConnectedOnce{false};
  std::uint64_t m_maxIdSeen{0};
  bool m_anyId{false};
  std::vector<comms::DetectionSample> m_waitingDetections;  // until the time base is valid
  std::size_t m_robotEpoch{0};
  bool m_robotConnectedOnce{false};

  sim::RunContext m_context;
  int m_linkMask{-1};  // issue 10: last links state reported by the "links" event
  bool m_paused{false};     // line pause (RunRequest::Pause)
  bool m_alarmHeld{false};  // holdOnAlarm: the line waits for the alarm to be cleared
  double m_lastStatusWall{-1e300};
  double m_lastTickWall{0.0};
  RunOutcome m_outcome;
  bool m_finished{false};
};

ClosedLoop::ClosedLoop(const RunConfig& config)
    : m_config(config),
      m_cell(m_config.cell),
      m_k(config.timeScale),
      // About two seconds of wall time of 8 ms packets at any time scale: a client stalled for a
      // while receives a burst of late packets, and the fastest one from before must still count.
      m_clock(config.timeScale, static_cast<std::size_t>(std::clamp(256.0 * config.timeScale, 256.0, 65536.0))),
      m_belt(config.cell.conveyor.speed, 400, 50.0),
      // The controller link executes door moves (Jump) only: a tracking cell is planned as static
      // here (pickline-cli run refuses it; docs/tracking-pick.md section 9).
      m_scheduler([&] {
        cell::Cell c = config.cell;
        c.strategy.pick_mode = pick::PickMode::Static;
        return c;
      }()) {
  if (m_config.hooks) m_config.hooks->attach(m_manager);  // issue 10 hook: before any link exists
  comms::DobotSessionConfig rc;
  rc.host = m_config.robotHost;
  rc.dashboardPort = m_config.dashboardPort;
  rc.motionPort = m_config.motionPort;
  rc.feedbackPort = m_config.feedbackPort;
  rc.backoff.max_delay = 1.0;
  m_robot = std::make_unique<comms::DobotSession>(m_manager, rc);
  m_robot->setAlarmTable(m_config.alarmTable);

  comms::EncoderSessionConfig ec;
  ec.link.host = m_config.encoderHost;
  ec.link.port = m_config.encoderPort;
  ec.link.pollPeriodMs = 5;
  ec.link.backoff.max_delay = 1.0;
  ec.scale.counts_per_mm = m_config.countsPerMm;
  m_encoder = std::make_unique<comms::EncoderSession>(m_manager, ec);

  comms::DetectionsSessionConfig dc;
  dc.link.host = m_config.detectionsHost;
  dc.link.port = m_config.detectionsPort;
  dc.link.backoff.max_delay = 1.0;
  m_detections = std::make_unique<comms::DetectionsSession>(m_manager, dc);

  if (!m_config.eventsPath.empty()) m_events = std::fopen(m_config.eventsPath.c_str(), "w");

  QObject::connect(m_robot.get(), &comms::DobotSession::feedbackReceived, &m_ctx,
                   [this](const comms::DobotFeedbackSample& s) { onFeedback(s); });
  QObject::connect(m_robot.get(), &comms::DobotSession::replyReceived, &m_ctx,
                   [this](quint64 id, link::DobotCommand c, const link::DobotReply& r, double) { onReply(id, c, r); });
  QObject::connect(m_robot.get(), &comms::DobotSession::requestFailed, &m_ctx,
                   [this](quint64 id, link::DobotCommand c, int e, const QString& m) { onFailed(id, c, e, m); });
  QObject::connect(m_robot.get(), &comms::DobotSession::robotModeChanged, &m_ctx,
                   [this](qint64 mode, link::RobotCondition) { onModeChanged(mode); });
  QObject::connect(m_robot.get(), &comms::DobotSession::alarmsChanged, &m_ctx,
                   [this](const std::vector<link::DobotAlarm>& a) { onAlarms(a); });
  QObject::connect(m_robot.get(), &comms::DobotSession::connectionChanged, &m_ctx,
                   [this](bool) { onConnectionChange(); });
  QObject::connect(m_encoder.get(), &comms::EncoderSession::sampleReceived, &m_ctx,
                   [this](const comms::EncoderSample& s) { onEncoder(s); });
  QObject::connect(m_detections.get(), &comms::DetectionsSession::detectionReceived, &m_ctx,
                   [this](const comms::DetectionSample& s) { onDetection(s); });
  QObject::connect(m_detections.get(), &comms::DetectionsSession::malformedLine, &m_ctx,
                   [this](const link::DetectionFault&) { ++m_context.malformed_detections; });
  for (comms::LinkInterface* l :
       {static_cast<comms::LinkInterface*>(m_encoder->link()), static_cast<comms::LinkInterface*>(m_detections->link()),
        static_cast<comms::LinkInterface*>(m_robot->feedbackLink())}) {
    QObject::connect(l, &comms::LinkInterface::connected, &m_ctx, [this] { onConnectionChange(); });
    QObject::connect(l, &comms::LinkInterface::disconnected, &m_ctx, [this] { onConnectionChange(); });
  }
  QObject::connect(m_detections->link(), &comms::LinkInterface::connected, &m_ctx, [this] {
    if (m_detectionsConnectedOnce) ++m_detectionEpoch;
    m_detectionsConnectedOnce = true;
  });
  QObject::connect(m_robot->feedbackLink(), &comms::LinkInterface::connected, &m_ctx, [this] {
    // A new feedback connection may come from a restarted controller: a new clock.
    m_clock.reset();
    m_belt.reset();
    m_horizon = -1e300;
  });
  if (m_config.hooks) {  // issue 10 hook: the recorder sees each timer fire before the loop does
    m_config.hooks->watchTimer(0, m_timer);
    m_config.hooks->watchTimer(1, m_sendTimer);
  }
  m_sendTimer.setTimerType(Qt::PreciseTimer);
  m_sendTimer.setSingleShot(true);
  QObject::connect(&m_sendTimer, &QTimer::timeout, &m_ctx, [this] { dispatch(); });
  m_timer.setTimerType(Qt::PreciseTimer);
  m_timer.setInterval(1);
  QObject::connect(&m_timer, &QTimer::timeout, &m_ctx, [this] { tick(); });
}

link::CartesianPose ClosedLoop::toBase(const path::Point3& p, double phi) const {
  const auto& b = m_cell.robot.base;
  const double c = std::cos(b.yaw);
  const double s = std::sin(b.yaw);
  const double dx = p.x - b.x;
  const double dy = p.y - b.y;
  return {c * dx + s * dy, -s * dx + c * dy, p.z - b.z, phi - b.yaw};
}

sim::ToolSample ClosedLoop::toCell(const link::CartesianPose& p, double t) const {
  const auto& b = m_cell.robot.base;
  const double c = std::cos(b.yaw);
  const double s = std::sin(b.yaw);
  return {t, b.x + c * p.x - s * p.y, b.y + s * p.x + c * p.y, p.z + b.z};
}

void ClosedLoop::event(const std::string& json) {
  // issue 10 hook: the clock is read whether or not a hook listens (a replay reads the same clock).
  const double wall = wallNow();
  if (m_config.hooks) m_config.hooks->event(json, wall);
  if (!m_events) return;
  std::fputs(json.c_str(), m_events);
  std::fputc('\n', m_events);
  std::fflush(m_events);
}

void ClosedLoop::warn(const std::string& text) {
  fmt::print(stderr, "warning: {}\n", text);
  std::fflush(stderr);
}

bool ClosedLoop::allLinksUp() const {
  return m_robot->isConnected() && m_encoder->link()->isUp() && m_detections->link()->isUp();
}

// ---- inputs ----------------------------------------------------------------------------------

void ClosedLoop::onFeedback(const comms::DobotFeedbackSample& s) {
  const double c = static_cast<double>(s.packet.time_stamp) * 1e-3;
  if (m_clock.valid() && c < m_lastFeedbackC - 1.0) {
    // The controller's clock went back: a restarted controller.
    m_clock.reset();
    m_belt.reset();
    m_horizon = -1e300;
  }
  m_lastFeedbackC = c;
  // The configured time scale against the controller's clock, over a second of wall time
  // (starting half a second after the first packet: a simulator may catch up after its start).
  const double local = static_cast<double>(s.receivedNs) * 1e-9;
  if (!m_rateChecked) {
    if (m_rateFirstLocal < 0.0) m_rateFirstLocal = local;
    if (local - m_rateFirstLocal < 0.5) {
      // not yet
    } else if (m_rateStartLocal < 0.0 || c < m_rateStartRemote) {
      m_rateStartLocal = local;
      m_rateStartRemote = c;
    } else if (local - m_rateStartLocal >= 1.0) {
      m_rateChecked = true;
      const double measured = (c - m_rateStartRemote) / (local - m_rateStartLocal);
      if (std::abs(measured / m_k - 1.0) > 0.1) {
        finish("time_scale_mismatch", 2,
               fmt::format("--time-scale: {:g} does not match the controller's clock (it runs {:.3g} times "
                           "faster than the wall clock)",
                           m_k, measured));
        return;
      }
    }
  }
  m_clock.add(static_cast<double>(s.receivedNs) * 1e-9, c);
  m_mode = s.state.mode;
  m_feedbackSequence = s.sequence;
  m_horizon = std::max(m_horizon, c);
  m_samples.push_back(toCell(s.state.tool, c));
  m_bits.push_back({c, s.state.digital_inputs, s.state.digital_outputs});
  // Keep about a minute of controller time.
  if (m_samples.size() > 16384) m_samples.erase(m_samples.begin(), m_samples.begin() + 8192);
  while (m_bits.size() > 16384) m_bits.pop_front();

  // The vacuum and held bits: edges attributed to the cycles in queue order.
  const std::uint64_t doBit = 1ull << (m_config.vacuumDo - 1);
  const std::uint64_t diBit = 1ull << (m_config.heldDi - 1);
  const bool vac = (s.state.digital_outputs & doBit) != 0;
  const bool held = (s.state.digital_inputs & diBit) != 0;
  if (vac && !m_prevVacuum) {
    m_vacuumCycle = -1;
    if (!m_vacuumOrder.empty()) {
      m_vacuumCycle = m_vacuumOrder.front();
      m_vacuumOrder.pop_front();
      m_cycles[static_cast<std::size_t>(m_vacuumCycle)].vacuumOn = true;
    }
  }
  if (vac && held && m_vacuumCycle >= 0) m_cycles[static_cast<std::size_t>(m_vacuumCycle)].held = true;
  if (!vac && m_prevVacuum) {
    if (m_vacuumCycle >= 0) {
      LiveCycle& lc = m_cycles[static_cast<std::size_t>(m_vacuumCycle)];
      lc.vacuumOff = true;
      lc.released = lc.held;
    }
    m_vacuumCycle = -1;
  }
  m_prevVacuum = vac;
  if (m_heldRefusal && s.sequence > m_heldRefusal->afterSequence) settleRefusal();
}

void ClosedLoop::onEncoder(const comms::EncoderSample& s) {
  if (!m_clock.valid()) return;
  // The count was read somewhere between the poll's request and its reply: a bracketed reading.
  const bool bracketed = s.requestNs > 0 && s.replyNs >= s.requestNs;
  const bool kept = bracketed ? m_belt.add(scaledLocal(s.requestNs), scaledLocal(s.replyNs), s.positionMm)
                              : m_belt.add(scaledLocal(s.timeNs), s.positionMm);
  if (!kept) warn("encoder: the belt position jumped, belt model restarted");
  if (timeValid() && !m_waitingDetections.empty()) {
    auto waiting = std::move(m_waitingDetections);
    m_waitingDetections.clear();
    for (const auto& d : waiting) processDetection(d);
  }
}

void ClosedLoop::onDetection(const comms::DetectionSample& s) {
  if (!timeValid()) {
    m_waitingDetections.push_back(s);
    return;
  }
  processDetection(s);
}

void ClosedLoop::processDetection(const comms::DetectionSample& s) {
  const link::Detection& d = s.detection;
  const auto key = std::make_pair(m_detectionEpoch, d.id);
  if (m_recordOf.count(key)) {
    ++m_context.duplicate_detections;
    return;
  }
  const auto kind = sim::workpiece_kind_from_string(d.kind);
  sim::RunRecord r;
  r.id = d.id;
  r.kind = d.kind;
  r.epoch = m_detectionEpoch;
  r.detected = true;
  const auto& conv = m_cell.conveyor;
  const bool plus = conv.direction == cell::BeltDirection::PositiveX;
  // Belt frame (origin on the centre line at the entry, x downstream) -> cell frame.
  const double x = plus ? conv.entry_x + d.x : conv.entry_x - d.x;
  const double y = plus ? conv.center_y + d.y : conv.center_y - d.y;
  const double phi = plus ? d.angle : d.angle + std::numbers::pi;
  r.detection_x = x;  // issue 10: the history's detection position
  r.detection_y = y;
  // Exposure instant from the latched count, the arrival at the entry from the travel since.
  const double exposure = beltTimeAt(m_encoder->positionOfRawCount(d.encoder_count));
  r.detection_time = std::max(ctrlAt(s.receivedNs), exposure);
  r.arrival_time = exposure - d.x / conv.speed;
  sim::Workpiece w;
  w.id = m_records.size();
  w.kind = kind.value_or(sim::WorkpieceKind::WhiteRound);
  w.arrival_time = r.arrival_time;
  w.y = y;
  w.orientation = phi;
  w.detected = true;
  w.detection_time = r.detection_time;
  (void)x;
  m_recordOf[key] = m_records.size();
  m_idsSeen[m_detectionEpoch].insert(d.id);
  m_maxIdSeen = m_anyId ? std::max(m_maxIdSeen, d.id) : d.id;
  m_anyId = true;
  m_records.push_back(r);
  m_pieces.push_back(w);
  if (!kind) {
    // A kind the planner does not know: not picked (its symmetry and size are unknown).
    sim::RunRecord& rr = m_records.back();
    rr.decided = true;
    rr.cause = sim::RunMissCause::Unreachable;
    rr.message = "unknown workpiece kind '" + d.kind + "'";
    rr.decision_time = r.detection_time;
    event(sim::run_record_json(rr));
    return;
  }
  m_scheduler.add(w);
}

void ClosedLoop::onReply(quint64 id, link::DobotCommand, const link::DobotReply& reply) {
  if (id == m_pendingRequest) m_pendingOk = reply.error_id == 0;
  for (Item& it : m_chain) {
    if (it.request != id) continue;
    if (reply.error_id == 0) {
      it.confirmed = true;
      if (it.door) m_lastQueuedTarget = it.target;
      if (it.role == Role::VacuumOn && it.cycle >= 0) m_vacuumOrder.push_back(it.cycle);
    }
    break;
  }
  dispatch();
}

void ClosedLoop::onFailed(quint64 id, link::DobotCommand command, int errorId, const QString& message) {
  if (id == m_pendingRequest) {
    m_pendingRequest = 0;
    if (errorId != 0) {
      m_context.refusals.push_back({ctrlNow(), std::nullopt,
                                    std::string(link::command_name(command)), errorId, message.toStdString()});
      warn(fmt::format("{} refused: {}", link::command_name(command), message.toStdString()));
    }
  }
  for (std::size_t i = 0; i < m_chain.size(); ++i) {
    if (m_chain[i].request != id) continue;
    if (errorId == 0) {
      // Not sent, no reply, or the connection went: the outcome of the chain is unknown.
      if (m_state == State::Running) loseRobot("robot request failed: " + message.toStdString());
      return;
    }
    // Later commands of the same stretch refused after it: dropped with it when it settles.
    if (m_heldRefusal) return;
    m_heldRefusal = HeldRefusal{m_chain[i], errorId, message, m_feedbackSequence, wallNow()};
    return;
  }
}

void ClosedLoop::settleRefusal() {
  const HeldRefusal h = std::move(*m_heldRefusal);
  m_heldRefusal.reset();
  if (m_alarmStop || m_mode == static_cast<std::int64_t>(link::RobotMode::Error)) {
    // The alarm's refusal: recorded; the alarm stops (or holds) the line and accounts the cycles.
    recordRefusal(ctrlNow(), h.item, h.errorId, h.message.toStdString() + " (the robot is in alarm)", true);
    return;
  }
  recoverAfterRefusal(h.item, h.errorId, h.message);
}

void ClosedLoop::onModeChanged(qint64 mode) {
  m_mode = mode;
  // issue 10 hook: the robot mode of the dashboard and the MQTT state (one event per change).
  event(fmt::format(R"({{"event":"robot_mode","mode":{}}})", mode));
  if (mode == static_cast<qint64>(link::RobotMode::Error) &&
      (m_state == State::Running || m_state == State::Homing || m_state == State::Enabling)) {
    // An alarm stops the line: nothing more is sent; the texts come with alarmsChanged.
    m_alarmStop = true;
    m_alarmSeenWall = wallNow();
  }
}

void ClosedLoop::onAlarms(const std::vector<link::DobotAlarm>& alarms) {
  for (const auto& a : alarms) {
    m_context.alarms.push_back({ctrlNow(), m_robotEpoch, a.id, a.servo, a.text});
    warn(fmt::format("alarm {}: {}", a.id, a.text));
    event(fmt::format(R"({{"event":"alarm","id":{},"text":{}}})", a.id, quoted(a.text)));
  }
  if (!alarms.empty() && m_alarmStop && !m_config.holdOnAlarm) finish("alarm", 1, "line stopped by an alarm: " + alarms.front().text);
}

void ClosedLoop::onConnectionChange() {
  const bool up = allLinksUp();
  // issue 10 hook: one event per change of the links' states (history link_events).
  const int mask = (m_robot->isConnected() ? 1 : 0) | (m_encoder->link()->isUp() ? 2 : 0) |
                   (m_detections->link()->isUp() ? 4 : 0);
  if (mask != m_linkMask) {
    m_linkMask = mask;
    event(fmt::format(R"({{"event":"links","robot":{},"encoder":{},"detections":{}}})", (mask & 1) != 0,
                      (mask & 2) != 0, (mask & 4) != 0));
  }
  if (!up && m_linksDownSince < 0.0) m_linksDownSince = wallNow();
  if (up) m_linksDownSince = -1.0;
  const bool robotUp = m_robot->isConnected();
  if (!robotUp && m_state != State::Connecting && m_state != State::Reconnecting && m_state != State::Done)
    loseRobot("robot link lost");
  if (up && (m_state == State::Connecting || m_state == State::Reconnecting)) {
    if (m_state == State::Reconnecting) {
      ++m_context.reconnects;
      event(fmt::format(R"({{"event":"reconnected","reconnects":{}}})", m_context.reconnects));
      warn("all links are back: restarting the line");
    }
    if (m_robotConnectedOnce) ++m_robotEpoch;
    m_robotConnectedOnce = true;
    m_state = State::Preparing;
    m_stateSince = wallNow();
  }
}


// ---- control ---------------------------------------------------------------------------------

double ClosedLoop::sendLead() const {
  // One-way latency (half the motion port's round trip) plus half the controller's read period
  // (the simulator reads its sockets every millisecond of wall time), in controller time.
  const double rttMs = m_robot->motionLink() ? m_robot->motionLink()->statistics().rttMeanMs : 0.0;
  return m_k * (0.5e-3 + 0.5e-3 * (rttMs > 0.0 ? rttMs : 0.5));
}

std::string ClosedLoop::callText(const link::DobotCall& call) const {
  return link::encode_request(link::encode_call(call));
}

ClosedLoop::HomeMove ClosedLoop::homePath(const path::Point3& from, std::size_t place) const {
  const auto& to = m_cell.output.place_points[place];
  // The place arch: zLimit = surface + L_up (docs/closed-loop.md, section 3).
  const double top = m_cell.conveyor.surface_z + m_cell.heights.up_height;
  path::DoorPathInput d;
  d.start = from;
  d.target_x = to.x;
  d.target_y = to.y;
  d.up_height = std::max(top - from.z, 1e-3);
  d.down_height = std::max(top - to.z, 1e-3);
  d.blend_radius = m_cell.heights.arc_radius;
  d.shrink_blend_to_fit = true;
  d.limits = cell::door_path_limits(m_cell);
  HomeMove move;
  move.door = path::plan_door_path(d).path;
  if (m_cell.heights.door == path::DoorKind::Blended) {
    // The controller's place arch (index --place-arch: StartHeight = /heights/place_arch/start_height,
    // zLimit = the same top, EndHeight = .../end_height), clamped to this move's rise and descent
    // as the controller clamps them (docs/robot-sim.md, section 5).
    path::BlendedDoorInput b;
    b.start = from;
    b.target_x = to.x;
    b.target_y = to.y;
    b.up_height = d.up_height;
    b.down_height = d.down_height;
    b.arch.start_height = std::clamp(m_cell.heights.place_arch.start_height, 0.0, b.up_height);
    b.arch.end_height = std::clamp(m_cell.heights.place_arch.end_height, 0.0, b.down_height);
    b.limits = d.limits;
    if (auto plan = path::plan_blended_door_path(b); plan.ok()) move.blended = std::move(plan.path);
  }
  return move;
}

void ClosedLoop::dropScheduler(const std::vector<sim::SchedulerDrop>& drops,
                               std::optional<sim::RunMissCause> override, const std::string& message) {
  for (const auto& d : drops) {
    sim::RunRecord& r = m_records[d.workpiece];
    if (r.decided) continue;
    r.decided = true;
    r.picked = false;
    r.cause = override.value_or(sim::run_cause(d.cause));
    r.decision_time = d.time;
    if (!message.empty()) r.message = message;
    event(sim::run_record_json(r));
  }
}

void ClosedLoop::resolve(LiveCycle& c, bool picked, sim::RunMissCause cause, const std::string& message) {
  if (c.resolved) return;
  c.resolved = true;
  sim::RunRecord& r = m_records[c.record];
  r.decided = true;
  r.picked = picked;
  if (!picked) r.cause = cause;
  if (!message.empty()) r.message = message;
  if (c.arrival) {
    const sim::Workpiece& w = m_pieces[c.record];
    const path::Point3 at = sim::belt_position(m_cell.conveyor, w, c.arrival->time);
    r.measured = true;
    r.measured_pick_time = c.arrival->time;
    r.tool_x = c.arrival->x;
    r.tool_y = c.arrival->y;
    r.piece_x = at.x;
    r.piece_y = at.y;
    r.timing_error = c.arrival->time - c.plan.pick_time;
    r.position_error = std::hypot(r.tool_x - at.x, r.tool_y - at.y);
  }
  if (picked) m_consecutiveRefusals = 0;
  event(sim::run_record_json(r));
}

void ClosedLoop::loseRobot(const std::string& why) {
  warn(why);
  event(fmt::format(R"({{"event":"link_lost","reason":{}}})", quoted(why)));
  // Cycles not yet resolved: their outcome cannot be known any more.
  for (LiveCycle& c : m_cycles)
    if (!c.resolved) resolve(c, false, sim::RunMissCause::LinkLost, why);
  // The waiting pieces: the robot cannot serve them; a restarted controller comes with a new belt
  // (the simulator), a real line carries them past meanwhile.
  dropScheduler(m_scheduler.drop_all(sim::MissCause::LeftWhileBusy, ctrlNow()), sim::RunMissCause::LinkLost, why);
  m_chain.clear();
  m_heldRefusal.reset();
  m_vacuumOrder.clear();
  m_vacuumCycle = -1;
  m_prevVacuum = false;
  m_pendingRequest = 0;
  m_alarmStop = false;
  // A new connection may reach a restarted controller: a new clock and a new belt. Detections
  // wait until both are known again.
  m_clock.reset();
  m_belt.reset();
  m_horizon = -1e300;
  m_state = State::Reconnecting;
  m_stateSince = wallNow();
}

void ClosedLoop::finish(const std::string& end, int exitCode, const std::string& error) {
  if (m_finished) return;
  m_finished = true;
  m_state = State::Done;
  m_timer.stop();
  const sim::RunMissCause cause = end == "alarm"         ? sim::RunMissCause::Alarm
                                  : end == "link_failed" ? sim::RunMissCause::LinkLost
                                                         : sim::RunMissCause::Unfinished;
  for (LiveCycle& c : m_cycles)
    if (!c.resolved) {
      // What the feedback already showed still counts.
      if (c.released)
        resolve(c, true, sim::RunMissCause::Unfinished, "");
      else
        resolve(c, false, cause, end);
    }
  for (sim::RunRecord& r : m_records)
    if (!r.decided && r.detected) {
      r.cause = cause;
      r.message = end;
      event(sim::run_record_json(r));
    }
  // Ids the camera skipped within each of its connections: generated, not detected.
  for (const auto& [epoch, ids] : m_idsSeen) {
    if (ids.empty()) continue;
    const std::uint64_t lo = *ids.begin();
    const std::uint64_t hi = *ids.rbegin();
    if (hi - lo > 10'000'000) continue;  // a camera that does not number consecutively
    for (std::uint64_t id = lo; id <= hi; ++id) {
      if (ids.count(id)) continue;
      sim::RunRecord r;
      r.id = id;
      r.epoch = epoch;
      r.detected = false;
      r.decided = true;
      r.cause = sim::RunMissCause::NotDetected;
      m_records.push_back(r);
      event(sim::run_record_json(r));
    }
  }
  m_context.belt_speed = m_belt.measured_speed();
  m_context.end = end;
  m_outcome.summary = sim::summarize(m_records, m_context);
  m_outcome.exitCode = exitCode;
  m_outcome.error = error;
  event(fmt::format(R"({{"event":"end","end":{}}})", quoted(end)));
  if (m_config.hooks) {
    // The last tick's clock: no extra clock read (a replay must read the clock where the recording did).
    if (m_config.statusPeriodMs > 0.0) sendStatus(m_lastTickWall);
    m_config.hooks->finished(m_outcome);  // issue 10 hook
  }
  m_loop.exit(exitCode);
}

// ---- the Dashboard's control (docs/dashboard.md) ---------------------------------------------

void ClosedLoop::takeRequests(const std::vector<RunRequest>& requests) {
  for (const RunRequest r : requests) {
    event(fmt::format(R"({{"event":"request","request":"{}"}})", requestName(r)));
    switch (r) {
      case RunRequest::Stop:
        finish("stopped", 0, "");
        return;
      case RunRequest::Pause:
        if (!m_paused) event(R"({"event":"paused"})");
        m_paused = true;
        break;
      case RunRequest::Continue:
        if (m_paused) event(R"({"event":"resumed"})");
        m_paused = false;
        break;
      case RunRequest::ClearError:
        if (m_robot->isConnected()) (void)m_robot->clearError();
        break;
      case RunRequest::ResetRobot:
        if (!m_robot->isConnected()) break;
        (void)m_robot->resetRobot();
        // The controller drops its queue: the cycles in it cannot complete.
        if (m_state == State::Running || m_state == State::Homing) {
          abortCycles(sim::RunMissCause::Alarm, "operator reset");
          restartLine("operator reset");
        }
        break;
    }
  }
}

void ClosedLoop::abortCycles(sim::RunMissCause cause, const std::string& why) {
  for (LiveCycle& c : m_cycles)
    if (!c.resolved) {
      if (c.released)
        resolve(c, true, sim::RunMissCause::Unfinished, "");  // the feedback already showed it placed
      else
        resolve(c, false, cause, why);
    }
  m_chain.clear();
  m_heldRefusal.reset();
  m_vacuumOrder.clear();
  m_vacuumCycle = -1;
  m_prevVacuum = false;
  m_pendingRequest = 0;
}

void ClosedLoop::restartLine(const std::string& why) {
  warn(why + ": restarting the line");
  m_enableAttempts = 0;
  m_state = State::Preparing;
  m_stateSince = wallNow();
}

LineState ClosedLoop::lineState() const {
  if (m_finished) return LineState::Done;
  if (m_alarmStop) return LineState::Alarm;
  switch (m_state) {
    case State::Connecting: return LineState::Connecting;
    case State::Reconnecting: return LineState::Reconnecting;
    case State::Preparing:
    case State::Enabling:
    case State::Homing: return LineState::Preparing;
    case State::Running: return m_paused ? LineState::Paused : LineState::Running;
    case State::Done: return LineState::Done;
  }
  return LineState::Done;
}

void ClosedLoop::sendStatus(double wall) {
  // Reads no clock of its own: `wall` is the tick's (a replay answers every clock read of the
  // loop's thread from the recording, and the recording has no read here).
  m_lastStatusWall = wall;
  RunStatus st;
  st.wallS = wall;
  st.timeValid = timeValid();
  st.controllerS = m_clock.valid() ? m_clock.remote_at(wall) : 0.0;
  st.line = lineState();
  st.robotMode = m_robot->hasFeedback() ? m_mode : 0;
  const auto mode = static_cast<link::RobotMode>(st.robotMode);
  st.robotEnabled = mode == link::RobotMode::Enable || mode == link::RobotMode::Running || mode == link::RobotMode::Pause;
  const auto now = static_cast<qint64>(wall * 1e9);
  auto health = [now](comms::LinkInterface* l) {
    LinkHealth h;
    if (!l) return h;
    const comms::LinkStatistics s = l->statistics();
    h.connected = l->isUp();
    h.lastMessageAgeMs = s.lastMessageAgeMs(now);
    h.messages = s.chunksReceived;
    return h;
  };
  // The robot's feedback streams every 8 ms; the dashboard and motion ports only answer requests:
  // their age says nothing about health. The robot's age is the feedback's, connected all three.
  st.robot = health(m_robot->feedbackLink());
  st.robot.connected = m_robot->isConnected();
  st.encoder = health(m_encoder->link());
  st.detections = health(m_detections->link());
  st.beltSpeed = m_belt.samples() >= 8 ? m_belt.measured_speed() : 0.0;
  st.detectionsWaiting = m_scheduler.undecided() + m_waitingDetections.size();
  st.cyclesOpen = m_cycles.size() - m_firstOpen;
  for (const auto& a : m_robot->alarms()) {
    st.alarms.push_back({a.id, a.servo, a.text});
    std::string lower = a.text;
    std::transform(lower.begin(), lower.end(), lower.begin(), [](unsigned char c) { return std::tolower(c); });
    if (a.id == 1000 || lower.find("emergency") != std::string::npos) st.emergencyStop = true;
  }
  m_config.hooks->status(st);
}

void ClosedLoop::tick() {
  if (m_finished) return;
  const double wall = wallNow();
  m_lastTickWall = wall;
  const int live = m_config.installSignalHandlers ? g_signal.load() : 0;
  if (const int sig = m_config.hooks ? m_config.hooks->stopSignal(live) : live; sig != 0) {
    finish("stopped", 0, "");
    return;
  }
  if (m_config.control || m_config.hooks) {
    // issue 10 hook: the operator's requests go through the hooks (recorded; a replay's come
    // from its recording), so a recorded Dashboard run replays with its Pause, Stop, ...
    std::vector<RunRequest> requests;
    if (m_config.control) requests = m_config.control->take();
    if (m_config.hooks) m_config.hooks->requests(requests);
    if (!requests.empty()) takeRequests(requests);
    if (m_finished) return;
  }
  if (m_config.hooks && m_config.statusPeriodMs > 0.0 && (wall - m_lastStatusWall) * 1e3 >= m_config.statusPeriodMs)
    sendStatus(wall);
  if (m_config.timeoutS > 0.0 && wall - m_startWall > m_config.timeoutS) {
    finish("timeout", 1, fmt::format("--timeout: the run did not complete within {:g} s", m_config.timeoutS));
    return;
  }
  if (m_linksDownSince >= 0.0 && wall - m_linksDownSince > m_config.linkTimeoutS) {
    std::string down;
    auto note = [&](comms::LinkInterface* l, const char* name) {
      if (l && !l->isUp()) down += std::string(down.empty() ? "" : ", ") + name;
    };
    note(m_robot->dashboardLink(), "robot dashboard");
    note(m_robot->motionLink(), "robot motion");
    note(m_robot->feedbackLink(), "robot feedback");
    note(m_encoder->link(), "encoder");
    note(m_detections->link(), "detections");
    finish("link_failed", 1,
           fmt::format("link failed for good: {} down for more than {:g} s (--link-timeout)", down,
                       m_config.linkTimeoutS));
    return;
  }
  if (m_alarmStop && m_config.holdOnAlarm) {
    // The Dashboard's alarm hold: what was in the controller's queue is gone (an alarm clears it);
    // the line waits until the alarm is cleared (ClearError from the Dashboard or the pendant).
    if (!m_alarmHeld) {
      m_alarmHeld = true;
      abortCycles(sim::RunMissCause::Alarm, "line stopped by an alarm");
      event(R"({"event":"alarm_hold"})");
    }
    if (m_mode != static_cast<std::int64_t>(link::RobotMode::Error) && wall - m_alarmSeenWall > 0.05) {
      m_alarmStop = false;
      m_alarmHeld = false;
      event(R"({"event":"alarm_cleared"})");
      restartLine("alarm cleared");
    }
    return;
  }
  if (m_alarmStop) {
    // Nothing more is sent; the alarm texts normally follow within a round trip.
    if (wall - m_alarmSeenWall > 1.0)
      finish("alarm", 1,
             "line stopped by an alarm (RobotMode 9)" +
                 (m_context.alarms.empty() ? std::string() : ": " + m_context.alarms.back().text));
    return;
  }
  switch (m_state) {
    case State::Reconnecting:
      // A request failure without a lost connection (a timeout) also restarts the line.
      if (allLinksUp() && wall - m_stateSince > 0.2) onConnectionChange();
      return;
    case State::Connecting:
    case State::Done:
      return;
    case State::Preparing:
      prepare();
      return;
    case State::Enabling:
      if (m_pendingOk && m_mode == static_cast<std::int64_t>(link::RobotMode::Enable)) {
        m_pendingOk = false;
        startHoming();
      } else if (m_pendingRequest == 0 && !m_pendingOk && wall - m_lastEnableWall > 0.5) {
        prepare();  // the enable failed or was lost: try again
      }
      return;
    case State::Homing:
    case State::Running:
      break;
  }
  if (m_heldRefusal) {
    // Nothing new is planned while a refusal waits for the feedback; no packet for 0.5 s (the
    // feedback link is stalling): judge it with the last state seen.
    if (wall - m_heldRefusal->wall > 0.5) settleRefusal();
  } else {
    decide();
  }
  dispatch();
  measureStarts(m_horizon);
  resolveCycles(m_horizon);
  if (m_config.count > 0 && m_anyId && m_maxIdSeen + 1 >= m_config.count) {
    const bool allDecided = std::all_of(m_records.begin(), m_records.end(),
                                        [](const sim::RunRecord& r) { return r.decided || !r.detected; });
    const bool allResolved =
        std::all_of(m_cycles.begin(), m_cycles.end(), [](const LiveCycle& c) { return c.resolved; });
    if (allDecided && allResolved && m_scheduler.undecided() == 0) finish("completed", 0, "");
  }
}

void ClosedLoop::prepare() {
  if (m_clock.samples() < 32 || m_belt.samples() < 8 || m_samples.empty()) return;
  if (m_mode == static_cast<std::int64_t>(link::RobotMode::Error)) {
    // An alarm is active at the start: the session asks GetErrorID; stop with its text.
    m_alarmStop = true;
    m_alarmSeenWall = wallNow();
    return;
  }
  if (m_mode == static_cast<std::int64_t>(link::RobotMode::Enable)) {
    startHoming();
    return;
  }
  if (m_enableAttempts >= 5) {
    finish("refused", 1, "EnableRobot() failed 5 times");
    return;
  }
  ++m_enableAttempts;
  if (m_mode == static_cast<std::int64_t>(link::RobotMode::Running)) (void)m_robot->resetRobot();
  m_pendingOk = false;
  m_pendingRequest = m_robot->enableRobot();
  m_lastEnableWall = wallNow();
  m_state = State::Enabling;
  m_stateSince = wallNow();
}

void ClosedLoop::startHoming() {
  // The pieces of a previous controller session are gone (loseRobot); the robot starts where the
  // offline simulation starts: at the first place point, q4 in the middle of its range.
  m_scheduler.reset_robot(0);
  const sim::SchedulerRobot& home = m_scheduler.robot();
  const sim::ToolSample& now = m_samples.back();
  const HomeMove move = homePath({now.x, now.y, now.z}, 0);
  m_chain.clear();
  m_vacuumOrder.clear();
  m_vacuumCycle = -1;
  m_chainEnd = ctrlNow() + sendLead();
  appendJump(Role::Home, move.door, move.blended, home.point, home.rotation, m_config.placeArch, -1);
  m_state = State::Running;
  m_stateSince = wallNow();
  event(fmt::format(R"({{"event":"started","epoch":{},"timing":"{}"}})", m_robotEpoch,
                    m_timing == RunTiming::Queue ? "queue" : "send"));
  dispatch();
}

void ClosedLoop::appendRest(Role role, double duration, int cycle) {
  if (!(duration > 0.0)) return;
  Item it;
  it.role = role;
  it.rest = true;
  it.start = m_chainEnd;
  it.duration = duration;
  it.cycle = cycle;
  if (m_timing == RunTiming::Queue) {
    it.call = waitCall(duration * 1e3);
  } else {
    it.sent = true;
    it.confirmed = true;
  }
  m_chainEnd = it.end();
  m_chain.push_back(std::move(it));
}

void ClosedLoop::appendJump(Role role, const path::DoorPath& door, const std::optional<path::BlendedDoorPath>& blended,
                            const path::Point3& target, double phi, int arch, int cycle) {
  Item it;
  it.role = role;
  it.call.command = link::DobotCommand::Jump;
  it.call.target = toBase(target, phi);
  it.call.options.arch = arch;
  it.start = m_chainEnd;
  // A blended cell's Jump executes the blended path (the controller's arch at `arch` holds the
  // cell's arch heights): its duration; the sequential twin measures the start (same rise).
  it.duration = blended ? blended->times.t_total : door.times.t_total;
  it.cycle = cycle;
  it.door = door;
  it.target = target;
  m_chainEnd = it.end();
  m_chain.push_back(std::move(it));
}

void ClosedLoop::appendVacuum(bool on, int cycle) {
  Item it;
  it.role = on ? Role::VacuumOn : Role::VacuumOff;
  it.call.command = link::DobotCommand::DO;
  it.call.index = m_config.vacuumDo;
  it.call.status = on;
  it.start = m_chainEnd;
  it.cycle = cycle;
  m_chain.push_back(std::move(it));
}

void ClosedLoop::appendCycle(const sim::PickCycle& c) {
  const int index = static_cast<int>(m_cycles.size());
  LiveCycle lc;
  lc.plan = c;
  lc.record = c.workpiece;
  lc.pickStart = c.decision_time + c.hold;
  lc.pickTime = c.pick_time;
  lc.placeEnd = c.place_end;
  lc.releaseEnd = c.release_end;
  sim::RunRecord& r = m_records[c.workpiece];
  r.decision_time = c.decision_time;
  r.planned_pick_time = c.pick_time;
  r.pick_x = c.pick_point.x;
  r.pick_y = c.pick_point.y;
  r.release_end = c.release_end;
  r.place_index = static_cast<int>(c.place_index);
  m_cycles.push_back(std::move(lc));
  // Send timing has no timed rest: the grip and release dwells cannot be held by the controller,
  // the place move follows the vacuum command at once (docs/closed-loop.md, section 4).
  const bool dwells = m_timing == RunTiming::Queue;
  appendRest(Role::Hold, c.hold, index);
  appendJump(Role::PickJump, c.pick_path, c.pick_blended, c.pick_point, c.pick_rotation, m_config.pickArch, index);
  const double pickStart = m_chain.back().start;
  const double pickEnd = m_chain.back().end();
  appendVacuum(true, index);
  if (dwells) appendRest(Role::Grip, m_cell.strategy.grip_time, index);
  appendJump(Role::PlaceJump, c.place_path, c.place_blended, c.place_point, c.place_rotation, m_config.placeArch, index);
  const double placeEnd = m_chain.back().end();
  appendVacuum(false, index);
  if (dwells) appendRest(Role::Release, m_cell.strategy.release_time, index);
  LiveCycle& live = m_cycles.back();
  live.pickStart = pickStart;
  live.pickTime = pickEnd;
  live.placeEnd = placeEnd;
  live.releaseEnd = m_chainEnd;
  r.release_end = m_chainEnd;
  event(fmt::format(R"({{"event":"commit","id":{},"decision_time":{},"pick_time":{},"pick_x":{},"pick_y":{},"place_index":{}}})",
                    r.id, c.decision_time, c.pick_time, c.pick_point.x, c.pick_point.y, c.place_index));
}

void ClosedLoop::decide() {
  if (m_state != State::Running) return;
  const double now = ctrlNow();
  const double lead = m_k * m_config.leadMs * 1e-3;
  // The queue must not have run dry: a command that reaches an idle controller starts when it
  // arrives, not at the end of the chain.
  const double earliest = now + sendLead();
  if (m_paused) {
    // Line pause: nothing new is committed; whatever is waiting passes unpicked.
    dropScheduler(m_scheduler.drop_all(sim::MissCause::LeftWhileBusy, now), std::nullopt, "line paused");
  }
  for (int guard = 0; guard < 64 && m_chainEnd - now <= lead; ++guard) {
    if (m_chainEnd < earliest) m_chainEnd = earliest;
    sim::SchedulerStep step = m_scheduler.step(m_chainEnd);
    dropScheduler(step.dropped);
    if (step.cycle) {
      appendCycle(*step.cycle);
      continue;
    }
    if (m_scheduler.queued() > 0 || !step.dropped.empty()) continue;
    // Nothing to pick now: the robot rests at its place point.
    if (m_timing == RunTiming::Queue) {
      appendRest(Role::Filler, std::max(0.25 * lead, 0.02), -1);
    } else {
      m_chainEnd = now + lead;
      break;
    }
  }
}

void ClosedLoop::dispatch() {
  if (m_state != State::Running || m_alarmStop || m_heldRefusal) return;
  const double now = ctrlNow();
  if (m_timing == RunTiming::Queue) {
    // Pipelined per port: commands of one socket keep their order on the wire, so the motion
    // commands (Wait, Jump) of a stretch go out back to back; a command of the other port waits
    // until everything before it has been queued (its reply), because the controller reads the
    // two sockets independently (docs/robot-sim.md, section 4). A refused Jump is always the last
    // motion command of its stretch (a DO follows it), so nothing after it has been sent.
    bool waiting[2] = {false, false};
    for (Item& it : m_chain) {
      const int port = link::command_port(it.call.command) == link::DobotPort::Motion ? 1 : 0;
      if (it.sent) {
        if (!it.confirmed) waiting[port] = true;
        continue;
      }
      if (waiting[1 - port]) return;
      if (it.rest && (it.role == Role::Hold || it.role == Role::Filler)) {
        // The queue ran dry (a late client): the controller starts this rest when it arrives, not
        // at its planned start. Shorten it by the lateness so that what follows keeps its instant.
        const double arrival = now + sendLead();
        if (arrival > it.start) {
          const double late = arrival - it.start;
          const double rest = std::max(it.end() - arrival, 0.0);
          event(fmt::format(R"({{"event":"queue_dry","role":"{}","late_s":{},"rest_s":{}}})", roleName(it.role),
                            late, rest));
          it.start = it.end() - rest;
          it.duration = rest;
          it.call = waitCall(rest * 1e3);
        }
      }
      it.request = m_robot->send(it.call);
      it.sent = true;
      waiting[port] = true;
    }
    return;
  }
  for (std::size_t i = 0; i < m_chain.size(); ++i) {
    Item& it = m_chain[i];
    if (it.sent) {
      if (!it.confirmed && !it.rest) return;  // strictly in order: wait for its reply
      continue;
    }
    // A command that follows a rest (or an idle robot) must leave just in time.
    const bool timed = i == 0 || m_chain[i - 1].rest || m_chain[i - 1].end() < now;
    const double sendAt = it.start - std::max(0.0, sendLead() + m_sendBias);
    if (timed && now < sendAt) {
      // Leave at the instant, not at the next 1 ms tick.
      const int ms = static_cast<int>(std::floor((sendAt - now) / m_k * 1e3));
      if (ms < 20 && !m_sendTimer.isActive()) m_sendTimer.start(std::max(ms, 0));
      return;
    }
    it.timed = timed;
    it.request = m_robot->send(it.call);
    it.sent = true;
    return;
  }
}

void ClosedLoop::applyShift(std::size_t from, double delta) {
  // A move that started off its plan moves everything queued behind it; in send timing a command
  // sent to start at its own instant (after a rest) is not behind it, and neither is what follows.
  std::size_t j = from;
  for (; j < m_chain.size(); ++j) {
    if (j > from && m_timing == RunTiming::Send && m_chain[j - 1].rest) break;
    m_chain[j].start += delta;
  }
  if (j == m_chain.size()) m_chainEnd += delta;
  // The expectations of the cycles follow their commands.
  for (std::size_t k = from; k < j; ++k) {
    const Item& it = m_chain[k];
    if (it.cycle < 0) continue;
    LiveCycle& c = m_cycles[static_cast<std::size_t>(it.cycle)];
    if (c.resolved) continue;
    if (it.role == Role::PickJump) {
      c.pickStart = it.start;
      c.pickTime = it.end();
    } else if (it.role == Role::PlaceJump) {
      c.placeEnd = it.end();
      c.releaseEnd = it.end() + (m_timing == RunTiming::Queue ? m_cell.strategy.release_time : 0.0);
    }
  }
}

std::span<const sim::ToolSample> ClosedLoop::samplesBetween(double t0, double t1) const {
  const auto lo = std::lower_bound(m_samples.begin(), m_samples.end(), t0,
                                   [](const sim::ToolSample& s, double t) { return s.t < t; });
  const auto hi = std::upper_bound(lo, m_samples.end(), t1,
                                   [](double t, const sim::ToolSample& s) { return t < s.t; });
  return {lo, hi};
}

void ClosedLoop::measureStarts(double horizon) {
  for (std::size_t i = 0; i < m_chain.size(); ++i) {
    Item& it = m_chain[i];
    if (!it.door || !it.confirmed || it.startMeasured) continue;
    const double rise = it.door->times.t_up;
    if (horizon < it.start + std::min(0.3, rise) + 0.02) continue;
    const auto m = sim::measure_door_start(*it.door, it.start,
                                           samplesBetween(it.start - 0.5, it.start + rise + kLateStart), kLateStart);
    if (!m) {
      // A move that starts up to kLateStart late (a queue that ran dry) is still found; after
      // that, nothing to measure: keep the plan.
      if (horizon > it.start + rise + kLateStart) it.startMeasured = true;
      continue;
    }
    it.startMeasured = true;
    const double delta = m->time - it.start;
    // Send timing: learn how early or late a timed command starts (latency the round trip does not
    // show, e.g. a controller that reads its sockets at a fixed period).
    if (it.timed && it.role == Role::PickJump && std::abs(delta) < 0.25)
      m_sendBias = 0.8 * m_sendBias + 0.2 * delta;
    if (std::abs(delta) > 1e-3) {
      if (it.role != Role::Home) {
        ++m_context.chain_slips;
        event(fmt::format(R"({{"event":"slip","role":"{}","delta_s":{}}})", roleName(it.role), delta));
      }
      applyShift(i, delta);
    }
  }
  // Forget what the controller has done and the feedback has shown.
  while (!m_chain.empty()) {
    const Item& f = m_chain.front();
    if (!f.confirmed || f.end() > horizon - 2.0 || (f.door && !f.startMeasured)) break;
    m_chain.pop_front();
  }
}

void ClosedLoop::resolveCycles(double horizon) {
  for (std::size_t i = m_firstOpen; i < m_cycles.size(); ++i) {
    LiveCycle& c = m_cycles[i];
    if (c.resolved) continue;
    if (!c.arrivalMeasured && horizon > c.pickTime + 0.05) {
      const double down = c.plan.pick_path.times.t_down;
      c.arrival = sim::measure_door_arrival(c.plan.pick_path, c.pickTime,
                                            samplesBetween(c.pickTime - down - 0.5, c.pickTime + 0.5), 0.5);
      c.arrivalMeasured = true;
    }
    if (c.released) {
      resolve(c, true, sim::RunMissCause::Unfinished, "");
    } else if (c.vacuumOff) {
      resolve(c, false, sim::RunMissCause::GripMissed, "the held input stayed low while the vacuum was on");
    } else if (horizon > c.releaseEnd + kLateStart + 1.0) {
      // Far past its plan (beyond any late start that is still measured): what the feedback showed.
      resolve(c, false, sim::RunMissCause::GripMissed,
              !c.vacuumOn ? "the vacuum output was never seen on"
                          : (c.held ? "held but the vacuum never went off" : "the held input stayed low"));
    }
  }
  while (m_firstOpen < m_cycles.size() && m_cycles[m_firstOpen].resolved) ++m_firstOpen;
}

std::optional<std::uint64_t> ClosedLoop::recordRefusal(double now, const Item& refused, int errorId,
                                                       const std::string& text, bool alarm) {
  std::optional<std::uint64_t> wp;
  if (refused.cycle >= 0) wp = m_records[m_cycles[static_cast<std::size_t>(refused.cycle)].record].id;
  m_context.refusals.push_back({now, wp, callText(refused.call), errorId, text});
  warn(fmt::format("controller refused {} (error id {}): {}", callText(refused.call), errorId, text));
  event(fmt::format(R"({{"event":"refused","command":{},"error_id":{},"workpiece":{}{}}})",
                    quoted(callText(refused.call)), errorId, wp ? std::to_string(*wp) : "null",
                    alarm ? R"(,"alarm":true)" : ""));
  return wp;
}

void ClosedLoop::recoverAfterRefusal(const Item& refused, int errorId, const QString& message) {
  const double now = ctrlNow();
  recordRefusal(now, refused, errorId, message.toStdString(), false);
  const int cycleIndex = refused.cycle;
  if (++m_consecutiveRefusals >= 3) {
    finish("refused", 1, fmt::format("the controller refused 3 commands in a row, the last: {} (error id {})",
                                     callText(refused.call), errorId));
    return;
  }
  // Nothing after the refused command was sent (the chain goes out strictly in order): drop it.
  std::size_t at = 0;
  while (at < m_chain.size() && m_chain[at].request != refused.request) ++at;
  m_chain.erase(m_chain.begin() + static_cast<std::ptrdiff_t>(at), m_chain.end());
  m_chainEnd = m_chain.empty() ? now + sendLead() : std::max(m_chain.back().end(), now + sendLead());
  if (cycleIndex < 0) {
    finish("refused", 1, fmt::format("the controller refused the move to the first place point: {} (error id {})",
                                     callText(refused.call), errorId));
    return;
  }
  LiveCycle& c = m_cycles[static_cast<std::size_t>(cycleIndex)];
  sim::RunRecord& r = m_records[c.record];
  r.error_id = errorId;
  resolve(c, false, sim::RunMissCause::Refused, message.toStdString());
  // Where the robot will be: the target of the last Jump the controller accepted.
  // The next cycle places at the place point after this cycle's: a place point the controller
  // refuses is skipped, not retried at once.
  const std::size_t home = c.plan.from_place;
  const std::size_t next = (c.plan.place_index + 1) % m_cell.output.place_points.size();
  const auto& hp = m_cell.output.place_points[home];
  const path::Point3 at_point = m_lastQueuedTarget;
  if (std::hypot(at_point.x - hp.x, at_point.y - hp.y) < 0.5 && std::abs(at_point.z - hp.z) < 0.5) {
    m_scheduler.reset_robot(home, next);
  } else {
    // Holding (or about to hold) the workpiece at the pick point: let it go and return.
    appendVacuum(false, -1);
    m_scheduler.reset_robot(home, next);
    const sim::SchedulerRobot& back = m_scheduler.robot();
    const HomeMove move = homePath(at_point, home);
    appendJump(Role::Recovery, move.door, move.blended, back.point, back.rotation, m_config.placeArch, -1);
  }
  dispatch();
}

RunOutcome ClosedLoop::run() {
  m_timing = m_config.timing;
  m_startWall = wallNow();
  m_linksDownSince = m_startWall;
  if (m_config.installSignalHandlers) {
    std::signal(SIGINT, onSignal);
    std::signal(SIGTERM, onSignal);
  }
  m_robot->connectSession();
  m_encoder->connectSession();
  m_detections->connectSession();
  m_timer.start();
  if (m_config.hooks && m_config.hooks->drivesLoop()) {
    // issue 10 hook: a replay runs the loop from the recording (docs/recording.md).
    m_config.hooks->drive([this](int id) {
      if (id == 0) {
        tick();
      } else {
        m_sendTimer.stop();
        dispatch();
      }
    });
    if (!m_finished) finish("recording_ended", 1, "the recording ends before the run did (orphaned by a crash?)");
  } else if (!m_finished) {
    (void)m_loop.exec();
  }
  m_timer.stop();
  if (m_events) std::fclose(m_events);
  return m_outcome;
}

}  // namespace

RunOutcome runClosedLoop(const RunConfig& config) {
  ClosedLoop loop(config);
  return loop.run();
}

}  // namespace pickline::cellrun
