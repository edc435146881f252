#include "CellRunner.h"

#include <QDateTime>
#include <QMetaObject>
#include <nlohmann/json.hpp>

#include "pickline/record/recording.hpp"
#include "pickline/sim/closed_loop.hpp"
#include "LinkTypes.h"
#include "run_journal.hpp"

namespace pickline::gui {

namespace {

// The loop's hooks on its thread: everything goes to the runner on the GUI thread, queued.
class ForwardHooks : public cellrun::RunHooks {
 public:
  explicit ForwardHooks(CellRunner* runner) : m_runner(runner) {}
  void event(const std::string& json, double) override {
    const QByteArray line = QByteArray::fromStdString(json);
    QMetaObject::invokeMethod(m_runner, [r = m_runner, line] { emit r->eventLine(line); }, Qt::QueuedConnection);
  }
  void status(const cellrun::RunStatus& status) override {
    QMetaObject::invokeMethod(m_runner, [r = m_runner, status] { emit r->statusChanged(status); },
                              Qt::QueuedConnection);
  }

 private:
  CellRunner* m_runner;
};

}  // namespace

CellRunner::CellRunner(QObject* parent) : QObject(parent) { qRegisterMetaType<cellrun::RunStatus>(); }

CellRunner::~CellRunner() {
  if (m_control) m_control->post(cellrun::RunRequest::Stop);
  joinThread();
}

void CellRunner::joinThread() {
  if (m_thread.joinable()) m_thread.join();
}

bool CellRunner::start(cellrun::RunConfig config, const QString& recordPath) {
  if (m_running) return false;
  m_replay = false;
  return launch(std::move(config), nullptr, recordPath);
}

bool CellRunner::startReplay(const QString& path, double speed, QString* error) {
  if (m_running) {
    if (error) *error = tr("a run is active");
    return false;
  }
  if (!(speed >= 0.1 && speed <= 50.0)) {
    if (error) *error = tr("replay speed: must be in [0.1, 50], got %1").arg(speed);
    return false;
  }
  record::Recording rec;
  std::string why;
  if (record::read_recording(path.toStdString(), rec, &why) != record::ReadStatus::Ok) {
    if (error) *error = QString::fromStdString(why);
    return false;
  }
  const auto header = nlohmann::json::parse(rec.header_json(), nullptr, false);
  if (header.is_discarded() || !header.is_object() || !header.contains("run")) {
    if (error) *error = tr("'%1' has no readable header record").arg(path);
    return false;
  }
  cellrun::RunConfig config;
  if (!cellrun::runConfigFromJson(header.at("run"), config, &why)) {
    if (error) *error = QString::fromStdString(why);
    return false;
  }
  m_replay = true;
  return launch(std::move(config), std::make_shared<cellrun::RunReplayer>(std::move(rec), speed), QString());
}

bool CellRunner::launch(cellrun::RunConfig config, std::shared_ptr<cellrun::RunHooks> extra, const QString& recordPath) {
  if (m_running) return false;
  joinThread();
  m_control = std::make_shared<cellrun::RunControl>();
  auto list = std::make_shared<cellrun::RunHookList>();
  // A replay drives the loop from the recording (the Dashboard offers only Stop: an operator
  // request that is not in the recording would make the replay differ from it, docs/dashboard.md).
  if (extra) list->add(extra);
  if (config.hooks) list->add(config.hooks);
  if (m_monitor) list->add(m_monitor);
  list->add(std::make_shared<ForwardHooks>(this));
  config.hooks = list;
  config.control = m_control;
  config.installSignalHandlers = false;
  if (!extra) config.holdOnAlarm = true;  // a replay keeps its header's (the recorded run's) choice
  config.statusPeriodMs = m_statusPeriodMs;
  m_recordPath = recordPath;
  m_cell = config.cell;
  m_running = true;
  emit runStarted();
  m_thread = std::thread([this, config = std::move(config), path = recordPath.toStdString()]() mutable {
    cellrun::RunOutcome out;
    bool ran = true;
    if (!path.empty()) {
      // `run --record`'s recorder, made on the loop's thread: its Qt context (the links' signal
      // tap, its timer and link-state connections) must live where the loop runs. The header
      // holds the final settings (holdOnAlarm included), so the replay decides the same way.
      cellrun::RunAnchor anchor;
      anchor.utc = static_cast<double>(QDateTime::currentMSecsSinceEpoch()) * 1e-3;
      anchor.wall = static_cast<double>(comms::rawMonotonicNs()) * 1e-9;
      auto recorder = std::make_shared<cellrun::RunRecorder>(path, config, anchor);
      std::string why;
      if (recorder->open(&why)) {
        auto withRecorder = std::make_shared<cellrun::RunHookList>();
        withRecorder->add(recorder);  // first, as in `run --record`: it sees every hook point before the others
        withRecorder->add(config.hooks);
        config.hooks = withRecorder;
      } else {
        ran = false;
        out.exitCode = 1;
        out.error = why;
      }
    }
    if (ran) out = cellrun::runClosedLoop(config);
    config.hooks.reset();  // the recorder (if any) closes its file here, on the loop's thread
    const QString summary = ran ? QString::fromStdString(sim::run_summary_json(out.summary)) : QString();
    const int code = out.exitCode;
    const QString error = QString::fromStdString(out.error);
    QMetaObject::invokeMethod(
        this,
        [this, summary, code, error] {
          m_running = false;
          emit runFinished(summary, code, error);
        },
        Qt::QueuedConnection);
  });
  return true;
}

void CellRunner::request(cellrun::RunRequest r) {
  if (m_running && m_control) m_control->post(r);
}

bool CellRunner::stopAndWait(int timeoutMs) {
  if (!m_thread.joinable()) return true;
  if (m_control) m_control->post(cellrun::RunRequest::Stop);
  (void)timeoutMs;  // the loop takes the request within its 1 ms tick; a replay ends with its input
  joinThread();
  m_running = false;
  return true;
}

}  // namespace pickline::gui
