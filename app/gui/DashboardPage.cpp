#include "DashboardPage.h"

#include <QCheckBox>
#include <QDir>
#include <QDoubleSpinBox>
#include <QFrame>
#include <QFutureWatcher>
#include <QSettings>
#include <QStandardPaths>
#include <QtConcurrent/QtConcurrentRun>
#include <QElapsedTimer>
#include <QFile>
#include <QFileInfo>
#include <QFileDialog>
#include <QGridLayout>
#include <QGroupBox>
#include <QHBoxLayout>
#include <QHeaderView>
#include <QLabel>
#include <QMessageBox>
#include <QPushButton>
#include <QSpinBox>
#include <QTableWidget>
#include <QTimer>
#include <QVBoxLayout>
#include <time.h>

#include <QCoreApplication>
#include <algorithm>
#include <cmath>

#include "CellRunner.h"
#include "LiveConnections.h"
#include "pickline/cell/cell.hpp"
#include "pickline/link/dobot_status.hpp"
#include "pickline/record/recording.hpp"
#include "pickline/widgets/TrendChart.h"

namespace pickline::gui {

namespace {

using cellrun::LineState;

// A stream that should never be quiet this long while connected: the robot's 8 ms feedback and
// the encoder's 5 ms poll. (The detections link is quiet whenever the belt is empty: only its
// connection counts.) [ms, wall]
constexpr double kSilentMs = 500.0;

// A recording modified less than this long ago may still be written by another run (its writer
// flushes every 100 ms): it is not offered as orphaned. [s]
constexpr qint64 kBusyRecordingS = 5;

const QString kKeyFolder = QStringLiteral("dashboard/recordingsFolder");
const QString kKeyRecord = QStringLiteral("dashboard/record");
const QString kKeyKept = QStringLiteral("dashboard/keptRecordings");

// One orphaned recording of the folder: its path and what the banner says about it.
struct Orphan {
  QString path;
  QString description;
};

// Off the GUI thread: check_recording reads every record (CRC) of each file.
QList<Orphan> findOrphans(const QString& folder, const QStringList& kept, const QString& current) {
  QList<Orphan> out;
  const QDir dir(folder);
  if (folder.isEmpty() || !dir.exists()) return out;
  const QDateTime now = QDateTime::currentDateTime();
  for (const QFileInfo& fi : dir.entryInfoList({QStringLiteral("*.plrec")}, QDir::Files, QDir::Name)) {
    const QString path = fi.absoluteFilePath();
    if (kept.contains(path) || path == current) continue;
    if (fi.lastModified().secsTo(now) < kBusyRecordingS) continue;
    const record::RecordingCheck c = record::check_recording(path.toStdString());
    if (c.state != record::RecordingState::Orphaned) continue;
    out.push_back({path, DashboardPage::tr("%1 s of traffic, %2 MB, %3 records, %4 end; last written %5")
                             .arg(c.duration_s, 0, 'f', 1)
                             .arg(static_cast<double>(c.file_bytes) / 1e6, 0, 'f', 1)
                             .arg(c.records)
                             .arg(QString::fromUtf8(record::to_string(c.end).data()))
                             .arg(fi.lastModified().toString(QStringLiteral("yyyy-MM-dd HH:mm:ss")))});
  }
  return out;
}

QString clock(double utc) {
  if (!(utc > 0.0)) return QStringLiteral("—");
  return QDateTime::fromMSecsSinceEpoch(static_cast<qint64>(utc * 1e3)).toString(QStringLiteral("HH:mm:ss"));
}

double utcNow() { return static_cast<double>(QDateTime::currentMSecsSinceEpoch()) * 1e-3; }

QString causeLabel(std::size_t i) {
  QString s = QString::fromUtf8(sim::to_string(static_cast<sim::RunMissCause>(i)).data());
  s.replace(QLatin1Char('_'), QLatin1Char(' '));
  return QStringLiteral("  missed: %1").arg(s);
}

struct ModeText {
  QString text;
  QString color;
};

ModeText modeText(const cellrun::RunStatus& s, bool hasStatus) {
  if (!hasStatus || s.robotMode == 0) return {DashboardPage::tr("no feedback"), QStringLiteral("#777777")};
  if (s.emergencyStop) return {DashboardPage::tr("E-STOP"), QStringLiteral("#8b0000")};
  switch (static_cast<link::RobotMode>(s.robotMode)) {
    case link::RobotMode::Init: return {DashboardPage::tr("initialising"), QStringLiteral("#777777")};
    case link::RobotMode::BrakeOpen: return {DashboardPage::tr("brake open"), QStringLiteral("#b8860b")};
    case link::RobotMode::Disabled: return {DashboardPage::tr("disabled"), QStringLiteral("#777777")};
    case link::RobotMode::Enable: return {DashboardPage::tr("enabled (idle)"), QStringLiteral("#1f5fa8")};
    case link::RobotMode::Backdrive: return {DashboardPage::tr("backdrive"), QStringLiteral("#b8860b")};
    case link::RobotMode::Running: return {DashboardPage::tr("running"), QStringLiteral("#1e8c3a")};
    case link::RobotMode::Recording: return {DashboardPage::tr("recording"), QStringLiteral("#b8860b")};
    case link::RobotMode::Error: return {DashboardPage::tr("ALARM"), QStringLiteral("#c0392b")};
    case link::RobotMode::Pause: return {DashboardPage::tr("paused"), QStringLiteral("#d68910")};
    case link::RobotMode::Jog: return {DashboardPage::tr("jog"), QStringLiteral("#b8860b")};
    default: break;
  }
  return {DashboardPage::tr("mode %1").arg(s.robotMode), QStringLiteral("#777777")};
}

QString lineText(LineState s) {
  switch (s) {
    case LineState::Connecting: return DashboardPage::tr("connecting");
    case LineState::Preparing: return DashboardPage::tr("preparing (enable, home)");
    case LineState::Running: return DashboardPage::tr("running");
    case LineState::Paused: return DashboardPage::tr("paused");
    case LineState::Alarm: return DashboardPage::tr("stopped by an alarm");
    case LineState::Reconnecting: return DashboardPage::tr("reconnecting");
    case LineState::Done: return DashboardPage::tr("stopped");
  }
  return {};
}

QTableWidget* makeTable(int rows, const QStringList& headers, QWidget* parent) {
  auto* t = new QTableWidget(rows, static_cast<int>(headers.size()), parent);
  t->setHorizontalHeaderLabels(headers);
  t->verticalHeader()->setVisible(false);
  t->setEditTriggers(QAbstractItemView::NoEditTriggers);
  t->setSelectionMode(QAbstractItemView::NoSelection);
  t->setFocusPolicy(Qt::NoFocus);
  t->horizontalHeader()->setStretchLastSection(true);
  t->verticalHeader()->setDefaultSectionSize(t->fontMetrics().height() + 3);
  for (int r = 0; r < rows; ++r)
    for (int c = 0; c < t->columnCount(); ++c) t->setItem(r, c, new QTableWidgetItem);
  return t;
}

void setCell(QTableWidget* t, int r, int c, const QString& text, const QColor& fg = QColor()) {
  QTableWidgetItem* it = t->item(r, c);
  if (!it) {
    it = new QTableWidgetItem;
    t->setItem(r, c, it);
  }
  if (it->text() != text) it->setText(text);
  if (fg.isValid() && it->foreground().color() != fg) it->setForeground(fg);
}

std::vector<widgets::TrendChart::Point> points(const std::deque<cellrun::TrendPoint>& trend) {
  std::vector<widgets::TrendChart::Point> out;
  out.reserve(trend.size());
  for (const auto& p : trend) out.push_back({p.t, p.value});
  return out;
}

// Rows of the counters table.
constexpr int kRowPicked = 0;
constexpr int kRowMissed = 1;
constexpr int kRowCause0 = 2;
constexpr int kRowRate = kRowCause0 + static_cast<int>(sim::kRunMissCauseCount);
constexpr int kCountRows = kRowRate + 1;

}  // namespace

DashboardPage::DashboardPage(std::function<cell::Cell()> cell, std::function<LiveSettings()> settings, QWidget* parent)
    : QWidget(parent), m_cell(std::move(cell)), m_settings(std::move(settings)) {
  m_runner = new CellRunner(this);
  m_tap = std::make_shared<FeedbackTap>();
  m_runner->setMonitorHooks(m_tap);
  {
    QSettings qs;
    m_recordingsFolder = qs.value(kKeyFolder, defaultRecordingsFolder()).toString();
  }
  build();
  connect(m_runner, &CellRunner::eventLine, this, &DashboardPage::onEvent);
  connect(m_runner, &CellRunner::statusChanged, this, &DashboardPage::onStatus);
  connect(m_runner, &CellRunner::runFinished, this, &DashboardPage::onFinished);
  m_refresh = new QTimer(this);
  m_refresh->setInterval(50);
  connect(m_refresh, &QTimer::timeout, this, [this] {
    if (m_dirty && isVisible()) (void)redraw();
  });
  m_refresh->start();
  refreshTexts();
  refreshButtons();
  // Orphaned recordings of a crash: looked for off the GUI thread, offered when found.
  scanRecordings();
}

DashboardPage::~DashboardPage() {
  m_runner->stopAndWait();
}

void DashboardPage::build() {
  auto* root = new QVBoxLayout(this);
  m_banner = new QLabel(this);
  m_banner->setObjectName(QStringLiteral("dashboardBanner"));
  m_banner->setStyleSheet(QStringLiteral(
      "QLabel { background: #c0392b; color: white; font-weight: bold; font-size: 16px; padding: 8px; }"));
  m_banner->setAlignment(Qt::AlignCenter);
  m_banner->hide();
  root->addWidget(m_banner);

  // A recording a crash left without its end record, offered back (non-modal).
  m_orphanBanner = new QFrame(this);
  m_orphanBanner->setObjectName(QStringLiteral("orphanBanner"));
  m_orphanBanner->setStyleSheet(QStringLiteral("#orphanBanner { background: #fff4cc; border: 1px solid #d68910; }"));
  auto* ob = new QHBoxLayout(m_orphanBanner);
  ob->setContentsMargins(8, 4, 8, 4);
  m_orphanText = new QLabel(m_orphanBanner);
  m_orphanText->setObjectName(QStringLiteral("orphanText"));
  m_orphanText->setWordWrap(true);
  m_orphanText->setTextInteractionFlags(Qt::TextSelectableByMouse);
  ob->addWidget(m_orphanText, 1);
  m_orphanReplay = new QPushButton(tr("Replay"), m_orphanBanner);
  m_orphanKeep = new QPushButton(tr("Keep"), m_orphanBanner);
  m_orphanDelete = new QPushButton(tr("Delete…"), m_orphanBanner);
  m_orphanReplay->setObjectName(QStringLiteral("orphanReplay"));
  m_orphanKeep->setObjectName(QStringLiteral("orphanKeep"));
  m_orphanDelete->setObjectName(QStringLiteral("orphanDelete"));
  m_orphanReplay->setToolTip(tr("Replay what the recording holds through the loop (it ends \"recording_ended\")"));
  m_orphanKeep->setToolTip(tr("Keep the file and do not offer it again"));
  m_orphanDelete->setToolTip(tr("Delete the file (asks to confirm)"));
  ob->addWidget(m_orphanReplay);
  ob->addWidget(m_orphanKeep);
  ob->addWidget(m_orphanDelete);
  m_orphanBanner->hide();
  root->addWidget(m_orphanBanner);

  // Row 1: state, links, line control.
  auto* top = new QHBoxLayout;
  auto* stateBox = new QGroupBox(tr("Cell state"), this);
  auto* sl = new QGridLayout(stateBox);
  m_robotMode = new QLabel(stateBox);
  m_robotMode->setObjectName(QStringLiteral("robotMode"));
  m_robotMode->setMinimumWidth(150);
  m_robotMode->setAlignment(Qt::AlignCenter);
  m_lineState = new QLabel(stateBox);
  m_lineState->setObjectName(QStringLiteral("lineState"));
  m_source = new QLabel(stateBox);
  m_source->setWordWrap(true);  // "the Connections dock's hosts and ports" must not widen the page
  sl->addWidget(new QLabel(tr("Robot"), stateBox), 0, 0);
  sl->addWidget(m_robotMode, 0, 1);
  sl->addWidget(new QLabel(tr("Line"), stateBox), 1, 0);
  sl->addWidget(m_lineState, 1, 1);
  sl->addWidget(new QLabel(tr("Source"), stateBox), 2, 0);
  sl->addWidget(m_source, 2, 1);
  top->addWidget(stateBox, 2);

  auto* linkBox = new QGroupBox(tr("Links"), this);
  auto* ll = new QVBoxLayout(linkBox);
  m_links = makeTable(3, {tr("Source"), tr("State"), tr("Last message")}, linkBox);
  m_links->setObjectName(QStringLiteral("linkTable"));
  setCell(m_links, 0, 0, tr("Robot (feedback)"));
  setCell(m_links, 1, 0, tr("Encoder"));
  setCell(m_links, 2, 0, tr("Detections"));
  // Three rows, no scroll bars (a horizontal bar hid the third row at 1280x720): the first two
  // columns sized to their texts, the last one stretches.
  const QFontMetrics fm = m_links->fontMetrics();
  const int c0 = fm.horizontalAdvance(tr("Robot (feedback)")) + 12;
  const int c1 = std::max(fm.horizontalAdvance(tr("State")), fm.horizontalAdvance(tr("silent"))) + 16;
  m_links->setColumnWidth(0, c0);
  m_links->setColumnWidth(1, c1);
  m_links->setHorizontalScrollBarPolicy(Qt::ScrollBarAlwaysOff);
  m_links->setVerticalScrollBarPolicy(Qt::ScrollBarAlwaysOff);
  m_links->setFixedHeight(m_links->horizontalHeader()->sizeHint().height() + 3 * m_links->verticalHeader()->defaultSectionSize() +
                          2 * m_links->frameWidth());
  ll->addWidget(m_links);
  top->addWidget(linkBox, 3);

  auto* controlBox = new QGroupBox(tr("Line control"), this);
  auto* cl = new QGridLayout(controlBox);
  m_start = new QPushButton(tr("Start"), controlBox);
  m_stop = new QPushButton(tr("Stop"), controlBox);
  m_pause = new QPushButton(tr("Pause"), controlBox);
  m_continue = new QPushButton(tr("Continue"), controlBox);
  m_start->setObjectName(QStringLiteral("startButton"));
  m_stop->setObjectName(QStringLiteral("stopButton"));
  m_pause->setObjectName(QStringLiteral("pauseButton"));
  m_continue->setObjectName(QStringLiteral("continueButton"));
  m_start->setToolTip(tr("Start the closed loop with the Connections dock's hosts and ports"));
  m_pause->setToolTip(tr("Line pause: no new pick is committed; the cycle in progress completes"));
  cl->addWidget(m_start, 0, 0);
  cl->addWidget(m_stop, 0, 1);
  cl->addWidget(m_pause, 0, 2);
  cl->addWidget(m_continue, 0, 3);
  m_timeScale = new QDoubleSpinBox(controlBox);
  m_timeScale->setObjectName(QStringLiteral("timeScale"));
  m_timeScale->setRange(0.01, 1000.0);
  m_timeScale->setDecimals(2);
  m_timeScale->setValue(1.0);
  m_timeScale->setToolTip(tr("The controller's clock against the wall clock (1 for a real cell; the simulator's --time-scale)"));
  m_count = new QSpinBox(controlBox);
  m_count->setObjectName(QStringLiteral("countLimit"));
  m_count->setRange(0, 10'000'000);
  m_count->setSpecialValueText(tr("no limit"));
  m_count->setToolTip(tr("Complete the run once this many workpieces are accounted for (0: until Stop)"));
  cl->addWidget(new QLabel(tr("Time scale"), controlBox), 1, 0);
  cl->addWidget(m_timeScale, 1, 1);
  cl->addWidget(new QLabel(tr("Count"), controlBox), 1, 2);
  cl->addWidget(m_count, 1, 3);
  m_replay = new QPushButton(tr("Replay recording…"), controlBox);
  m_replay->setObjectName(QStringLiteral("replayButton"));
  m_newShift = new QPushButton(tr("New shift"), controlBox);
  m_newShift->setObjectName(QStringLiteral("newShiftButton"));
  m_tables = new QPushButton(tr("Alarm texts…"), controlBox);
  m_tables->setObjectName(QStringLiteral("alarmTablesButton"));
  m_tables->setToolTip(tr("Load Dobot's alarm_controller.json / alarm_servo.json (not shipped: no license)"));
  cl->addWidget(m_replay, 2, 0, 1, 2);
  cl->addWidget(m_tables, 2, 2);
  cl->addWidget(m_newShift, 2, 3);
  m_record = new QCheckBox(tr("Record"), controlBox);
  m_record->setObjectName(QStringLiteral("recordCheck"));
  m_record->setChecked(QSettings().value(kKeyRecord, false).toBool());
  m_recordFolder = new QPushButton(tr("Recordings folder…"), controlBox);
  m_recordFolder->setObjectName(QStringLiteral("recordingsFolderButton"));
  const auto folderTip = [this] {
    m_record->setToolTip(tr("Record the run's link traffic as `pickline-cli run --record` does, to a timestamped "
                            ".plrec file in %1")
                             .arg(QDir::toNativeSeparators(m_recordingsFolder)));
    m_recordFolder->setToolTip(tr("Recordings folder: %1").arg(QDir::toNativeSeparators(m_recordingsFolder)));
  };
  folderTip();
  cl->addWidget(m_record, 3, 0, 1, 2);
  cl->addWidget(m_recordFolder, 3, 2, 1, 2);
  connect(m_record, &QCheckBox::toggled, this, [](bool on) { QSettings().setValue(kKeyRecord, on); });
  connect(m_recordFolder, &QPushButton::clicked, this, [this, folderTip] {
    const QString dir = QFileDialog::getExistingDirectory(this, tr("Recordings folder"), m_recordingsFolder);
    if (dir.isEmpty()) return;
    setRecordingsFolder(dir);
    folderTip();
  });
  top->addWidget(controlBox, 3);
  root->addLayout(top);

  // Row 2: counters, now, trends.
  auto* mid = new QHBoxLayout;
  auto* countBox = new QGroupBox(tr("Counters"), this);
  auto* col = new QVBoxLayout(countBox);
  m_countTable = makeTable(kCountRows + 6, {tr(""), tr("Shift"), tr("Last 5 min")}, countBox);
  m_countTable->setObjectName(QStringLiteral("countTable"));
  m_countTable->horizontalHeader()->setSectionResizeMode(0, QHeaderView::Stretch);
  m_countTable->horizontalHeader()->setStretchLastSection(false);
  m_countTable->setColumnWidth(1, 80);
  m_countTable->setColumnWidth(2, 90);
  setCell(m_countTable, kRowPicked, 0, tr("Picked"));
  setCell(m_countTable, kRowMissed, 0, tr("Missed (all causes)"));
  for (std::size_t i = 0; i < sim::kRunMissCauseCount; ++i)
    setCell(m_countTable, kRowCause0 + static_cast<int>(i), 0, causeLabel(i));
  setCell(m_countTable, kRowRate, 0, tr("Picks per minute"));
  const QStringList now = {tr("Cycle time, last [s]"), tr("Belt speed, encoder [mm/s]"), tr("Detections waiting"),
                           tr("Left the window unpicked"), tr("Picks in progress"), tr("Line time [s]")};
  for (int i = 0; i < now.size(); ++i) setCell(m_countTable, kCountRows + i, 0, now[i]);
  // Every row visible: the table asks for its full height.
  m_countTable->setMinimumHeight(m_countTable->horizontalHeader()->sizeHint().height() +
                                 m_countTable->rowCount() * m_countTable->verticalHeader()->defaultSectionSize() + 4);
  m_countTable->setVerticalScrollBarPolicy(Qt::ScrollBarAlwaysOff);
  col->addWidget(m_countTable);
  mid->addWidget(countBox, 2);

  auto* trendBox = new QGroupBox(tr("Trends (last 5 min of line time)"), this);
  auto* tl = new QVBoxLayout(trendBox);
  m_cycleChart = new widgets::TrendChart(trendBox);
  m_cycleChart->setObjectName(QStringLiteral("cycleChart"));
  m_cycleChart->setTitle(tr("Cycle time (pick to pick)"), QStringLiteral("s"));
  m_timingChart = new widgets::TrendChart(trendBox);
  m_timingChart->setObjectName(QStringLiteral("timingChart"));
  m_timingChart->setTitle(tr("Pick timing error (measured - planned)"), QStringLiteral("ms"));
  m_timingChart->setSymmetric(true);
  m_timingChart->setColor(QColor(0xd6, 0x89, 0x10));
  m_positionChart = new widgets::TrendChart(trendBox);
  m_positionChart->setObjectName(QStringLiteral("positionChart"));
  m_positionChart->setTitle(tr("Pick position error |tool - workpiece|"), QStringLiteral("mm"));
  m_positionChart->setColor(QColor(0x1e, 0x8c, 0x3a));
  m_moveChart = new widgets::TrendChart(trendBox);
  m_moveChart->setObjectName(QStringLiteral("moveDurationChart"));
  m_moveChart->setTitle(tr("Move duration, executed - planned (each move)"), QStringLiteral("ms"));
  m_moveChart->setSymmetric(true);
  m_moveChart->setColor(QColor(0x8e, 0x44, 0xad));
  m_moveChart->setToolTip(tr("Every rest-to-rest move of the 8 ms feedback (level and vertical) against the S-curve "
                             "the cell's limits plan for its distance: positive = slower than planned"));
  for (auto* c : {m_cycleChart, m_timingChart, m_positionChart, m_moveChart}) {
    c->setSpan(m_counters.windowS());
    tl->addWidget(c);
  }
  mid->addWidget(trendBox, 3);
  root->addLayout(mid, 3);

  // Row 3: alarms.
  auto* alarmBox = new QGroupBox(tr("Alarms"), this);
  auto* al = new QHBoxLayout(alarmBox);
  m_alarms = makeTable(0, {tr("Code"), tr("Text"), tr("Raised"), tr("Acknowledged"), tr("Cleared")}, alarmBox);
  m_alarms->setObjectName(QStringLiteral("alarmTable"));
  m_alarms->setSelectionMode(QAbstractItemView::SingleSelection);
  m_alarms->setSelectionBehavior(QAbstractItemView::SelectRows);
  m_alarms->setFocusPolicy(Qt::StrongFocus);
  m_alarms->horizontalHeader()->setSectionResizeMode(1, QHeaderView::Stretch);
  m_alarms->horizontalHeader()->setStretchLastSection(false);
  m_alarms->setColumnWidth(0, 110);
  m_alarms->setColumnWidth(2, 90);
  m_alarms->setColumnWidth(3, 110);
  m_alarms->setColumnWidth(4, 90);
  al->addWidget(m_alarms, 1);
  auto* ab = new QVBoxLayout;
  m_ack = new QPushButton(tr("Acknowledge"), alarmBox);
  m_clear = new QPushButton(tr("Clear error…"), alarmBox);
  m_reset = new QPushButton(tr("Reset robot…"), alarmBox);
  m_ack->setObjectName(QStringLiteral("ackButton"));
  m_clear->setObjectName(QStringLiteral("clearErrorButton"));
  m_reset->setObjectName(QStringLiteral("resetButton"));
  m_ack->setToolTip(tr("Acknowledge the selected alarm (or the oldest unacknowledged one)"));
  m_clear->setToolTip(tr("ClearError() on the controller: the line restarts (enable, home) once the alarm is gone"));
  m_reset->setToolTip(tr("ResetRobot() on the controller: its queue is dropped, the line re-enables and homes"));
  ab->addWidget(m_ack);
  ab->addWidget(m_clear);
  ab->addWidget(m_reset);
  ab->addStretch(1);
  al->addLayout(ab);
  m_alarms->setMinimumHeight(90);
  alarmBox->setMaximumHeight(190);
  root->addWidget(alarmBox, 1);

  m_status = new QLabel(this);
  m_status->setObjectName(QStringLiteral("dashboardStatus"));
  m_status->setWordWrap(true);
  root->addWidget(m_status);

  connect(m_start, &QPushButton::clicked, this, [this] { (void)startLive(); });
  connect(m_stop, &QPushButton::clicked, this, &DashboardPage::stopRun);
  connect(m_pause, &QPushButton::clicked, this, &DashboardPage::pauseLine);
  connect(m_continue, &QPushButton::clicked, this, &DashboardPage::continueLine);
  connect(m_ack, &QPushButton::clicked, this, &DashboardPage::acknowledgeAlarm);
  connect(m_clear, &QPushButton::clicked, this, &DashboardPage::clearError);
  connect(m_reset, &QPushButton::clicked, this, &DashboardPage::resetRobot);
  connect(m_newShift, &QPushButton::clicked, this, &DashboardPage::resetShift);
  connect(m_replay, &QPushButton::clicked, this, [this] {
    const QString path = QFileDialog::getOpenFileName(this, tr("Replay a recording"), m_recordingsFolder,
                                                      tr("Pickline recordings (*.plrec *.rec);;All files (*)"));
    if (!path.isEmpty()) (void)startReplay(path, 1.0);
  });
  connect(m_tables, &QPushButton::clicked, this, [this] {
    const QStringList files = QFileDialog::getOpenFileNames(this, tr("Alarm text tables"), {}, tr("JSON (*.json)"));
    if (files.isEmpty()) return;
    const QString error = loadAlarmTables(files);
    m_message = error.isEmpty() ? tr("Alarm texts loaded from %1 (for the next run).").arg(files.join(QStringLiteral(", ")))
                                : error;
    m_dirty = true;
  });
  connect(m_alarms, &QTableWidget::itemSelectionChanged, this, &DashboardPage::refreshButtons);
  connect(m_orphanReplay, &QPushButton::clicked, this, [this] { (void)replayOffered(); });
  connect(m_orphanKeep, &QPushButton::clicked, this, &DashboardPage::keepOffered);
  connect(m_orphanDelete, &QPushButton::clicked, this, [this] { (void)deleteOffered(); });
}

// ---- recording -------------------------------------------------------------------------------

QString DashboardPage::defaultRecordingsFolder() {
  return QStandardPaths::writableLocation(QStandardPaths::AppDataLocation) + QStringLiteral("/recordings");
}

void DashboardPage::setRecordingsFolder(const QString& folder) {
  m_recordingsFolder = folder;
  QSettings().setValue(kKeyFolder, folder);
}

void DashboardPage::setRecordRuns(bool on) { m_record->setChecked(on); }
bool DashboardPage::recordRuns() const { return m_record->isChecked(); }

QString DashboardPage::newRecordingPath() const {
  const QString stem = QDir(m_recordingsFolder)
                           .filePath(QStringLiteral("run-%1").arg(QDateTime::currentDateTime().toString(
                               QStringLiteral("yyyyMMdd-HHmmss"))));
  QString path = stem + QStringLiteral(".plrec");
  for (int i = 2; QFileInfo::exists(path); ++i) path = QStringLiteral("%1-%2.plrec").arg(stem).arg(i);
  return path;
}

void DashboardPage::scanRecordings() {
  if (m_scanning) return;
  m_scanning = true;
  const QStringList kept = QSettings().value(kKeyKept).toStringList();
  const QString current = isRunning() ? m_runner->recordPath() : QString();
  auto* watcher = new QFutureWatcher<QList<Orphan>>(this);
  connect(watcher, &QFutureWatcher<QList<Orphan>>::finished, this, [this, watcher] {
    m_scanning = false;
    const QList<Orphan> found = watcher->result();
    watcher->deleteLater();
    m_offered.clear();
    m_offeredInfo.clear();
    for (const Orphan& o : found) {
      if (o.path == m_lastRecording && isRunning()) continue;  // ours, being written
      m_offered << o.path;
      m_offeredInfo << o.description;
    }
    showOffered();
    emit recordingsScanned(m_offered);
  });
  watcher->setFuture(QtConcurrent::run(findOrphans, m_recordingsFolder, kept, current));
}

void DashboardPage::showOffered() {
  if (m_offered.isEmpty()) {
    m_orphanBanner->hide();
    return;
  }
  const QString more = m_offered.size() > 1 ? tr(" (1 of %1)").arg(m_offered.size()) : QString();
  m_orphanText->setText(tr("<b>A recording has no end record</b> (the run that wrote it did not end: a crash?)%1:<br>%2 "
                           "&mdash; %3")
                            .arg(more, QDir::toNativeSeparators(m_offered.front()).toHtmlEscaped(),
                                 m_offeredInfo.isEmpty() ? QString() : m_offeredInfo.front().toHtmlEscaped()));
  m_orphanReplay->setEnabled(!isRunning());
  m_orphanBanner->show();
}

void DashboardPage::dropOffered() {
  if (m_offered.isEmpty()) return;
  m_offered.removeFirst();
  if (!m_offeredInfo.isEmpty()) m_offeredInfo.removeFirst();
  showOffered();
}

void DashboardPage::keepOffered() {
  if (m_offered.isEmpty()) return;
  QSettings settings;
  QStringList kept = settings.value(kKeyKept).toStringList();
  if (!kept.contains(m_offered.front())) kept << m_offered.front();
  settings.setValue(kKeyKept, kept);
  m_message = tr("Kept %1 (not offered again).").arg(QDir::toNativeSeparators(m_offered.front()));
  m_dirty = true;
  dropOffered();
}

bool DashboardPage::replayOffered() {
  if (m_offered.isEmpty() || isRunning()) return false;
  const QString path = m_offered.front();
  keepOffered();  // replayed once: not offered again
  return startReplay(path, 1.0);
}

bool DashboardPage::deleteOffered() {
  if (m_offered.isEmpty()) return false;
  const QString path = m_offered.front();
  if (!confirm(tr("Delete the recording %1?\nIt cannot be replayed afterwards.").arg(QDir::toNativeSeparators(path))))
    return false;
  if (!QFile::remove(path)) {
    m_message = tr("Cannot delete %1.").arg(QDir::toNativeSeparators(path));
    m_dirty = true;
    return false;
  }
  m_message = tr("Deleted %1.").arg(QDir::toNativeSeparators(path));
  m_dirty = true;
  dropOffered();
  return true;
}

// ---- planned versus executed -----------------------------------------------------------------

void DashboardPage::takeFeedback() {
  const std::vector<motion::FeedbackSample> samples = m_tap->take();
  if (samples.empty()) return;
  const std::vector<ExecutedMove> moves = m_tracker.add(samples);
  if (moves.empty()) return;
  for (const ExecutedMove& m : moves) m_executed.push_back(m);
  m_executedTotal += moves.size();
  const double newest = m_executed.back().start;
  while (!m_executed.empty() && m_executed.front().start < newest - m_counters.windowS()) m_executed.pop_front();
  ++m_movesRevision;
  m_dirty = true;
}

void DashboardPage::setConfirmHandler(std::function<bool(const QString&)> confirm) { m_confirm = std::move(confirm); }

bool DashboardPage::confirm(const QString& question) {
  if (m_confirm) return m_confirm(question);
  return QMessageBox::question(this, tr("Confirm"), question, QMessageBox::Yes | QMessageBox::No, QMessageBox::No) ==
         QMessageBox::Yes;
}

QString DashboardPage::loadAlarmTables(const QStringList& files) {
  link::DobotAlarmTable table;
  for (const QString& f : files) {
    QFile file(f);
    if (!file.open(QIODevice::ReadOnly)) return tr("alarm texts: cannot read '%1'").arg(f);
    const QByteArray text = file.readAll();
    const bool servo = QFileInfo(f).fileName().contains(QStringLiteral("servo"), Qt::CaseInsensitive);
    const std::string error = table.load_json(servo ? link::AlarmSource::Servo : link::AlarmSource::Controller,
                                              std::string_view(text.constData(), static_cast<std::size_t>(text.size())));
    if (!error.empty()) return tr("alarm texts: '%1': %2").arg(f, QString::fromStdString(error));
  }
  m_alarmTable = std::move(table);
  m_alarmFiles = files;
  return {};
}

void DashboardPage::setTimeScale(double k) { m_timeScale->setValue(k); }
void DashboardPage::setCount(int count) { m_count->setValue(count); }
void DashboardPage::setRedrawPeriodMs(int ms) { m_refresh->setInterval(std::max(ms, 1)); }
bool DashboardPage::isRunning() const { return m_runner->isRunning(); }

void DashboardPage::prepareCounters(const cell::Cell& c) {
  // Where the simulator (and a real belt) lets a workpiece go: the downstream end of the pick
  // window, from the belt entry along the belt direction.
  const double dir = c.conveyor.direction == cell::BeltDirection::PositiveX ? 1.0 : -1.0;
  const double windowEnd = std::max(dir * c.pick_window.x_min, dir * c.pick_window.x_max);
  m_counters.setWindowExit(windowEnd - dir * c.conveyor.entry_x, c.conveyor.speed);
  m_counters.beginRun();
  m_everConnected[0] = m_everConnected[1] = m_everConnected[2] = false;
  m_lastSummary.clear();
  m_lastExit = -1;
  // Planned versus executed: the moves of this run only.
  (void)m_tap->take();
  m_tracker.reset();
  m_tracker.setLimits(c.motion, cell::vertical_limits(c));
  m_executed.clear();
  m_executedTotal = 0;
  ++m_movesRevision;
}

bool DashboardPage::startLive() {
  if (isRunning()) return false;
  cellrun::RunConfig config;
  const LiveSettings s = m_settings ? m_settings() : LiveSettings{};
  config.robotHost = s.robotHost;
  config.dashboardPort = s.dashboardPort;
  config.motionPort = s.motionPort;
  config.feedbackPort = s.feedbackPort;
  config.encoderHost = s.encoderHost;
  config.encoderPort = s.encoderPort;
  config.countsPerMm = s.countsPerMm;
  config.detectionsHost = s.detectionsHost;
  config.detectionsPort = s.detectionsPort;
  if (m_cell) config.cell = m_cell();
  config.timeScale = m_timeScale->value();
  config.count = static_cast<std::uint64_t>(m_count->value());
  config.alarmTable = m_alarmTable;
  return startRun(std::move(config));
}

bool DashboardPage::startRun(cellrun::RunConfig config) {
  if (isRunning()) return false;
  QString recordPath;
  if (recordRuns()) {
    if (!QDir().mkpath(m_recordingsFolder)) {
      m_message = tr("Cannot record: the recordings folder %1 cannot be created.").arg(QDir::toNativeSeparators(m_recordingsFolder));
      m_dirty = true;
      (void)redraw();
      return false;
    }
    recordPath = newRecordingPath();
  }
  prepareCounters(config.cell);
  m_source->setText(tr("%1:%2 (x%3)").arg(config.robotHost).arg(config.dashboardPort).arg(config.timeScale));
  if (!m_runner->start(std::move(config), recordPath)) return false;
  m_lastRecording = recordPath;
  m_message = recordPath.isEmpty() ? tr("Run started.")
                                   : tr("Run started, recording to %1.").arg(QDir::toNativeSeparators(recordPath));
  m_dirty = true;
  refreshButtons();
  emit runStarted();
  return true;
}

bool DashboardPage::startReplay(const QString& path, double speed) {
  if (isRunning()) return false;
  const cell::Cell c = m_cell ? m_cell() : cell::Cell{};
  prepareCounters(c);
  QString error;
  if (!m_runner->startReplay(path, speed, &error)) {
    m_message = tr("Replay failed: %1").arg(error);
    m_dirty = true;
    (void)redraw();
    return false;
  }
  // The plan the executed moves are compared with: the recorded run's cell (its header).
  m_tracker.setLimits(m_runner->runCell().motion, cell::vertical_limits(m_runner->runCell()));
  m_lastRecording.clear();
  m_source->setText(tr("replay of %1 (x%2)").arg(path).arg(speed));
  m_message = tr("Replaying %1.").arg(path);
  m_dirty = true;
  refreshButtons();
  emit runStarted();
  return true;
}

void DashboardPage::stopRun() { m_runner->request(cellrun::RunRequest::Stop); }
void DashboardPage::pauseLine() { m_runner->request(cellrun::RunRequest::Pause); }
void DashboardPage::continueLine() { m_runner->request(cellrun::RunRequest::Continue); }

void DashboardPage::acknowledgeAlarm() {
  const auto& alarms = m_counters.alarms();
  std::size_t index = alarms.size();
  const int row = m_alarms->currentRow();
  if (row >= 0 && m_alarms->selectionModel()->hasSelection() && static_cast<std::size_t>(row) < alarms.size() &&
      !alarms[static_cast<std::size_t>(row)].acknowledged())
    index = static_cast<std::size_t>(row);
  for (std::size_t i = 0; i < alarms.size() && index == alarms.size(); ++i)
    if (!alarms[i].acknowledged()) index = i;
  if (index < alarms.size() && m_counters.acknowledge(index, utcNow())) {
    m_dirty = true;
    (void)redraw();
  }
}

void DashboardPage::clearError() {
  if (!isRunning()) return;
  if (!confirm(tr("Clear the controller's error (ClearError)?\nThe line re-enables the robot and homes it once the "
                  "alarm is gone. Make sure its cause has been removed.")))
    return;
  m_runner->request(cellrun::RunRequest::ClearError);
}

void DashboardPage::resetRobot() {
  if (!isRunning()) return;
  if (!confirm(tr("Reset the robot (ResetRobot)?\nThe controller drops its motion queue: the picks in progress are "
                  "lost; the line re-enables and homes.")))
    return;
  m_runner->request(cellrun::RunRequest::ResetRobot);
}

void DashboardPage::resetShift() {
  m_counters.resetShift();
  m_dirty = true;
  (void)redraw();
}

void DashboardPage::onEvent(const QByteArray& json) {
  (void)m_counters.addEvent(std::string_view(json.constData(), static_cast<std::size_t>(json.size())));
  m_dirty = true;
}

void DashboardPage::onStatus(const cellrun::RunStatus& status) {
  m_counters.addStatus(status, utcNow());
  takeFeedback();
  if (status.robot.connected) m_everConnected[0] = true;
  if (status.encoder.connected) m_everConnected[1] = true;
  if (status.detections.connected) m_everConnected[2] = true;
  m_dirty = true;
}

void DashboardPage::onFinished(const QString& summary, int exitCode, const QString& error) {
  m_lastSummary = summary;
  m_lastExit = exitCode;
  takeFeedback();  // the loop's thread has ended: every sample is in
  const QString end = QString::fromStdString(m_counters.end());
  m_message = error.isEmpty() ? tr("Run ended (%1), exit %2.").arg(end.isEmpty() ? tr("no end event") : end).arg(exitCode)
                              : tr("Run ended (%1): %2").arg(end, error);
  if (!m_lastRecording.isEmpty() && QFileInfo::exists(m_lastRecording))
    m_message += tr(" Recorded to %1.").arg(QDir::toNativeSeparators(m_lastRecording));
  if (m_executedTotal > 0) m_message += tr(" %1 moves compared with their plan.").arg(m_executedTotal);
  m_dirty = true;
  (void)redraw();
  emit runFinished(exitCode);
}

QString DashboardPage::bannerText() const { return m_banner->isHidden() ? QString() : m_banner->text(); }

void DashboardPage::refreshTexts() {
  const auto& c = m_counters;
  const auto& s = c.status();
  const bool running = isRunning();
  const bool has = c.hasStatus();
  const ModeText mode = modeText(s, has);
  // Only what changed: a style sheet or a label text set again costs a re-polish / relayout.
  if (m_robotMode->text() != mode.text) m_robotMode->setText(mode.text);
  if (m_modeColor != mode.color) {
    m_modeColor = mode.color;
    m_robotMode->setStyleSheet(QStringLiteral("QLabel { background: %1; color: white; font-weight: bold; font-size: 15px; "
                                              "padding: 4px 10px; border-radius: 3px; }")
                                   .arg(mode.color));
  }
  const QString lineShown = running ? (has ? lineText(s.line) : tr("starting")) : tr("no run");
  if (m_lineState->text() != lineShown) m_lineState->setText(lineShown);
  if (!running && m_source->text().isEmpty()) m_source->setText(tr("the Connections dock's hosts and ports"));

  // Links and the banner.
  QStringList lost;
  const cellrun::LinkHealth* health[3] = {&s.robot, &s.encoder, &s.detections};
  const QString names[3] = {tr("robot"), tr("encoder"), tr("detections")};
  for (int i = 0; i < 3; ++i) {
    const auto& h = *health[i];
    const bool silent = i < 2 && h.connected && h.lastMessageAgeMs > kSilentMs;
    QString state = !has ? tr("—") : h.connected ? (silent ? tr("silent") : tr("up")) : tr("down");
    const QColor color = !has ? QColor(0x77, 0x77, 0x77)
                         : h.connected && !silent ? QColor(0x1e, 0x8c, 0x3a)
                                                  : QColor(0xc0, 0x39, 0x2b);
    setCell(m_links, i, 1, state, color);
    setCell(m_links, i, 2,
            !has || h.lastMessageAgeMs < 0.0 ? tr("never")
            : h.lastMessageAgeMs < 1000.0    ? tr("%1 ms ago").arg(h.lastMessageAgeMs, 0, 'f', 0)
                                             : tr("%1 s ago").arg(h.lastMessageAgeMs * 1e-3, 0, 'f', 1));
    if (running && has && m_everConnected[i] && (!h.connected || silent))
      lost << (h.connected ? tr("%1 silent for %2 s").arg(names[i]).arg(h.lastMessageAgeMs * 1e-3, 0, 'f', 1)
                           : tr("%1 down").arg(names[i]));
  }
  if (!running && c.end() == "link_failed") lost << tr("a link failed for good: the run ended");
  const QString banner = lost.isEmpty() ? QString() : tr("LINK LOST: %1").arg(lost.join(QStringLiteral(", ")));
  if (m_banner->text() != banner) m_banner->setText(banner);
  m_banner->setVisible(!banner.isEmpty());

  // Counters.
  const cellrun::PickCounts shift = c.shift();
  const cellrun::PickCounts win = c.window();
  auto put = [&](int row, const QString& a, const QString& b) {
    setCell(m_countTable, row, 1, a);
    setCell(m_countTable, row, 2, b);
  };
  put(kRowPicked, QString::number(shift.picked), QString::number(win.picked));
  put(kRowMissed, QString::number(shift.missed), QString::number(win.missed));
  for (std::size_t i = 0; i < sim::kRunMissCauseCount; ++i)
    put(kRowCause0 + static_cast<int>(i), QString::number(shift.missCauses[i]), QString::number(win.missCauses[i]));
  put(kRowRate, QString::number(shift.picksPerMinute, 'f', 1), QString::number(win.picksPerMinute, 'f', 1));
  const QString dash = QStringLiteral("—");
  put(kCountRows + 0, c.cycleTimes().empty() ? dash : QString::number(c.lastCycleTime(), 'f', 3), QString());
  put(kCountRows + 1, has && s.beltSpeed > 0.0 ? QString::number(s.beltSpeed, 'f', 1) : dash, QString());
  put(kCountRows + 2, has ? QString::number(s.detectionsWaiting) : dash, QString());
  put(kCountRows + 3, QString::number(c.leftUnpicked()), QString());
  put(kCountRows + 4, has ? QString::number(s.cyclesOpen) : dash, QString());
  put(kCountRows + 5, has && s.timeValid ? QString::number(c.lineTime(), 'f', 1) : dash, QString());

  if (m_chartRevision != c.events()) {  // the trends change with the event lines only
    m_chartRevision = c.events();
    m_cycleChart->setPoints(points(c.cycleTimes()));
    m_timingChart->setPoints(points(c.timingErrors()));
    m_positionChart->setPoints(points(c.positionErrors()));
  }
  if (m_movesDrawn != m_movesRevision) {
    m_movesDrawn = m_movesRevision;
    std::vector<widgets::TrendChart::Point> moves;
    moves.reserve(m_executed.size());
    for (const ExecutedMove& m : m_executed) moves.push_back({m.start, 1e3 * m.durationDifference});
    m_moveChart->setPoints(std::move(moves));
  }
  if (m_status->text() != m_message) m_status->setText(m_message);
}

void DashboardPage::refreshAlarms() {
  const auto& alarms = m_counters.alarms();
  if (static_cast<std::size_t>(m_alarms->rowCount()) != alarms.size()) m_alarms->setRowCount(static_cast<int>(alarms.size()));
  for (std::size_t i = 0; i < alarms.size(); ++i) {
    const auto& a = alarms[i];
    const int r = static_cast<int>(i);
    const QColor fg = a.cleared() ? QColor(0x55, 0x55, 0x55) : QColor(0xc0, 0x39, 0x2b);
    setCell(m_alarms, r, 0, a.servo > 0 ? tr("servo %1: %2").arg(a.servo).arg(a.id) : QString::number(a.id), fg);
    setCell(m_alarms, r, 1, QString::fromStdString(a.text), fg);
    setCell(m_alarms, r, 2, clock(a.raisedUtc), fg);
    setCell(m_alarms, r, 3, a.acknowledged() ? clock(a.acknowledgedUtc) : tr("not yet"), fg);
    setCell(m_alarms, r, 4, a.cleared() ? clock(a.clearedUtc) : tr("active"), fg);
  }
}

void DashboardPage::refreshButtons() {
  const bool running = isRunning();
  const bool replay = running && m_runner->isReplay();
  const bool has = m_counters.hasStatus();
  const auto& s = m_counters.status();
  const LineState line = has ? s.line : LineState::Connecting;
  m_start->setEnabled(!running);
  m_replay->setEnabled(!running);
  m_stop->setEnabled(running);
  // Pause / Continue only where they mean something; a replay takes only Stop.
  m_pause->setEnabled(running && !replay && has && line == LineState::Running);
  m_continue->setEnabled(running && !replay && has && line == LineState::Paused);
  const bool robotUp = running && has && s.robot.connected;
  const bool inError = has && (line == LineState::Alarm || s.robotMode == static_cast<std::int64_t>(link::RobotMode::Error));
  m_clear->setEnabled(robotUp && !replay && inError);
  m_reset->setEnabled(robotUp && !replay && line != LineState::Done);
  bool unacknowledged = false;
  for (const auto& a : m_counters.alarms()) unacknowledged = unacknowledged || !a.acknowledged();
  m_ack->setEnabled(unacknowledged);
  m_timeScale->setEnabled(!running);
  m_count->setEnabled(!running);
  m_record->setEnabled(!running);
  m_recordFolder->setEnabled(!running);
  m_orphanReplay->setEnabled(!running);
}

double DashboardPage::redraw() {
  QElapsedTimer t;
  t.start();
  timespec cpu0{};
  ::clock_gettime(CLOCK_THREAD_CPUTIME_ID, &cpu0);
  refreshTexts();
  refreshAlarms();
  refreshButtons();
  // The paint of what changed, now (not at the next pass of the event loop): the window's
  // pending update request, i.e. every dirty widget painted and the backing store flushed.
  if (isVisible()) QCoreApplication::sendPostedEvents(window(), QEvent::UpdateRequest);
  m_dirty = false;
  timespec cpu1{};
  ::clock_gettime(CLOCK_THREAD_CPUTIME_ID, &cpu1);
  const double ms = static_cast<double>(t.nsecsElapsed()) * 1e-6;
  m_redrawMs.push_back(ms);
  m_redrawCpuMs.push_back(static_cast<double>(cpu1.tv_sec - cpu0.tv_sec) * 1e3 +
                          static_cast<double>(cpu1.tv_nsec - cpu0.tv_nsec) * 1e-6);
  emit updated();
  return ms;
}

}  // namespace pickline::gui
