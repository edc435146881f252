// Events of the closed loop -> history rows (docs/history.md, "What `run` writes").
#include "run_history.hpp"

#include <fmt/format.h>

#include <cstdio>
#include <nlohmann/json.hpp>

#include "closed_loop_run.hpp"
#include "pickline/sim/closed_loop.hpp"

namespace pickline::cli {

using nlohmann::json;

HistoryHooks::HistoryHooks(QString path, history::RunRow run, RunAnchor anchor, bool progress)
    : m_path(std::move(path)), m_run(std::move(run)), m_anchor(anchor), m_progress(progress) {}

HistoryHooks::~HistoryHooks() { stop(); }

bool HistoryHooks::start(const std::optional<history::ShiftPattern>& pattern, std::string* error) {
  if (pattern) {
    history::HistoryDatabase db;
    QString why;
    if (!db.open(m_path, &why) || !db.setShiftPattern(*pattern, &why)) {
      if (error) *error = "--history: " + why.toStdString();
      return false;
    }
  }
  history::HistoryWriter::Options o;
  o.flushMs = 250;
  if (m_progress)
    o.onBatch = [](const history::BatchReport& b) {
      // One line per committed batch: what a test compares with the file after a kill -9.
      std::fprintf(stderr, "history: batch %llu committed: picks %d [%s] alarms %d link_events %d; picks in total %llu\n",
                   static_cast<unsigned long long>(b.batch), b.picks, b.pickKeys.join(' ').toStdString().c_str(),
                   b.alarms, b.linkEvents, static_cast<unsigned long long>(b.totalPicks));
      std::fflush(stderr);
    };
  m_writer = std::make_unique<history::HistoryWriter>(m_path, o);
  QString why;
  if (!m_writer->start(&why)) {
    if (error) *error = "--history: " + why.toStdString();
    m_writer.reset();
    return false;
  }
  m_writer->beginRun(m_run);
  return true;
}

void HistoryHooks::link(double t, const char* l, const char* e, const QString& detail) {
  history::LinkEventRow r;
  r.utc = t;
  r.link = QString::fromLatin1(l);
  r.event = QString::fromLatin1(e);
  r.detail = detail;
  m_writer->addLinkEvent(m_run.uuid, r);
}

void HistoryHooks::event(const std::string& text, double wallS) {
  if (!m_writer) return;
  m_lastWall = wallS;
  const json j = json::parse(text, nullptr, false);
  if (j.is_discarded() || !j.is_object()) return;
  const double t = utc(wallS);
  auto str = [&](const char* k) { return j.contains(k) && j[k].is_string() ? QString::fromStdString(j[k].get<std::string>()) : QString(); };
  auto numOr = [&](const char* k, double fallback = 0.0) { return j.contains(k) && j[k].is_number() ? j[k].get<double>() : fallback; };
  if (j.contains("outcome")) {
    history::PickRow p;
    p.epoch = j.value("epoch", 0);
    p.workpieceId = j.value("id", std::uint64_t{0});
    p.kind = str("kind");
    p.detected = j.value("detected", false);
    p.detectionTime = numOr("detection_time");
    p.detectionX = numOr("detection_x");
    p.detectionY = numOr("detection_y");
    p.arrivalTime = numOr("arrival_time");
    p.decisionTime = numOr("decision_time");
    p.committed = j.contains("planned_pick_time");
    p.predictedPickTime = numOr("planned_pick_time");
    p.predictedX = numOr("pick_x");
    p.predictedY = numOr("pick_y");
    p.placeIndex = j.value("place_index", -1);
    p.measured = j.contains("measured_pick_time");
    p.executedPickTime = numOr("measured_pick_time");
    p.toolX = numOr("tool_x");
    p.toolY = numOr("tool_y");
    p.timingErrorMs = numOr("timing_error_ms");
    p.positionErrorMm = numOr("position_error_mm");
    p.outcome = str("outcome");
    p.cause = str("cause");
    p.message = str("message");
    p.errorId = j.value("error_id", 0);
    p.decidedUtc = t;
    m_writer->addPick(m_run.uuid, std::move(p));
    return;
  }
  const std::string ev = j.value("event", "");
  if (ev == "alarm") {
    history::AlarmRow a;
    a.utc = t;
    a.alarmId = j.value("id", 0);
    a.text = str("text");
    m_writer->addAlarm(m_run.uuid, a);
  } else if (ev == "started") {
    link(t, "line", "running", QStringLiteral("epoch %1").arg(j.value("epoch", 0)));
  } else if (ev == "link_lost") {
    link(t, "line", "lost", str("reason"));
  } else if (ev == "reconnected") {
    link(t, "line", "reconnected", QStringLiteral("reconnects %1").arg(j.value("reconnects", 0)));
  } else if (ev == "end") {
    link(t, "line", "stopped", str("end"));
  } else if (ev == "refused") {
    link(t, "robot", "refused", QStringLiteral("%1 (error id %2)").arg(str("command")).arg(j.value("error_id", 0)));
  } else if (ev == "links") {
    const int mask = (j.value("robot", false) ? 1 : 0) | (j.value("encoder", false) ? 2 : 0) | (j.value("detections", false) ? 4 : 0);
    const char* names[] = {"robot", "encoder", "detections"};
    for (int i = 0; i < 3; ++i) {
      const bool up = (mask >> i) & 1;
      const bool was = m_links >= 0 && ((m_links >> i) & 1);
      if (m_links < 0 ? up : up != was) link(t, names[i], up ? "up" : "down", QString());
    }
    m_links = mask;
  }
}

void HistoryHooks::finished(const RunOutcome& outcome) {
  if (!m_writer) return;
  m_writer->endRun(m_run.uuid, utc(m_lastWall), QString::fromStdString(outcome.summary.context.end),
                   QString::fromStdString(sim::run_summary_json(outcome.summary)));
  stop();
}

void HistoryHooks::stop() {
  if (!m_writer) return;
  m_writer->stop();
  const QString err = m_writer->error();
  if (!err.isEmpty()) {
    std::fprintf(stderr, "warning: --history: %s\n", err.toStdString().c_str());
    std::fflush(stderr);
  }
  m_writer.reset();
}

}  // namespace pickline::cli
