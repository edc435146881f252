#include "SimulationPage.h"

#include <QComboBox>
#include <QDoubleSpinBox>
#include <QFile>
#include <QFileDialog>
#include <QFormLayout>
#include <QGroupBox>
#include <QHBoxLayout>
#include <QHeaderView>
#include <QLabel>
#include <QMessageBox>
#include <QProgressBar>
#include <QPushButton>
#include <QSpinBox>
#include <QSplitter>
#include <QTableView>
#include <QTabWidget>
#include <QVBoxLayout>
#include <charconv>
#include <cmath>

#include "pickline/widgets/EventLogModel.h"
#include "pickline/widgets/SimulationCharts.h"

namespace pickline::gui {

namespace {

std::string number(double v) {
  char buf[64];
  const auto r = std::to_chars(buf, buf + sizeof buf, v);
  return std::string(buf, r.ptr);
}

QString causeLabel(sim::MissCause c) {
  switch (c) {
    case sim::MissCause::NotDetected:
      return QObject::tr("not detected");
    case sim::MissCause::UnreachableInTime:
      return QObject::tr("unreachable in time");
    case sim::MissCause::JointLimit:
      return QObject::tr("joint limit");
    case sim::MissCause::LeftWhileBusy:
      return QObject::tr("left while busy");
  }
  return {};
}

}  // namespace

std::string eventLogCsv(const cell::Cell& c, const std::vector<sim::WorkpieceEvent>& events) {
  std::string out =
      "id,kind,arrival_time,y,orientation,detected,detection_time,outcome,cause,decision_time,pick_time,"
      "pick_x,pick_y,wait_time,place_done_time,place_index,cycle_time,time_scale,iterations,pick_z,"
      "piece_x_at_pick,piece_y_at_pick,piece_z_at_pick\n";
  out.reserve(out.size() + events.size() * 200);
  for (const auto& e : events) {
    const bool picked = e.outcome == sim::Outcome::Picked;
    out += std::to_string(e.id) + ',' + std::string(sim::shape_of(e.kind).name) + ',' + number(e.arrival_time) + ',' +
           number(e.y) + ',' + number(e.orientation) + ',' + (e.detected ? "true" : "false") + ',' +
           (e.detected ? number(e.detection_time) : std::string()) + ',' + (picked ? "picked" : "missed") + ',' +
           (picked ? std::string() : std::string(sim::to_string(e.cause))) + ',' + number(e.decision_time) + ',';
    if (picked) {
      sim::Workpiece w;
      w.arrival_time = e.arrival_time;
      w.y = e.y;
      const path::Point3 at = sim::belt_position(c.conveyor, w, e.pick_time);
      out += number(e.pick_time) + ',' + number(e.pick_x) + ',' + number(e.pick_y) + ',' + number(e.wait_time) + ',' +
             number(e.place_done_time) + ',' + std::to_string(e.place_index) + ',' + number(e.cycle_time) + ',' +
             number(e.time_scale) + ',' + std::to_string(e.prediction_iterations) + ',' +
             number(c.conveyor.surface_z) + ',' + number(at.x) + ',' + number(at.y) + ',' + number(at.z) + '\n';
    } else {
      out += ",,,,,,,,,,,,\n";
    }
  }
  return out;
}

SimulationPage::SimulationPage(std::function<cell::Cell()> cellSource, QWidget* parent)
    : QWidget(parent), m_cellSource(std::move(cellSource)) {
  m_runner = new SimulationRunner(this);
  m_tabs = new QTabWidget(this);
  m_tabs->setDocumentMode(true);
  auto* outer = new QVBoxLayout(this);
  outer->setContentsMargins(0, 0, 0, 0);
  outer->addWidget(m_tabs);

  // ---- Run ----
  auto* runPage = new QWidget(m_tabs);
  auto* rl = new QVBoxLayout(runPage);
  rl->setContentsMargins(8, 6, 8, 6);
  auto* bar = new QHBoxLayout;
  const auto label = [runPage](const QString& t) { return new QLabel(t, runPage); };
  m_count = new QSpinBox(runPage);
  m_count->setObjectName(QStringLiteral("simCount"));
  m_count->setRange(1, 100000);
  m_count->setValue(300);
  m_count->setToolTip(tr("Workpieces generated on conveyor I, 1 to 100,000"));
  m_seed = new QSpinBox(runPage);
  m_seed->setObjectName(QStringLiteral("simSeed"));
  m_seed->setRange(0, 1'000'000'000);
  m_seed->setValue(1);
  m_seed->setToolTip(tr("Random seed: the same seed gives the same run"));
  m_rate = new QDoubleSpinBox(runPage);
  m_rate->setObjectName(QStringLiteral("simRate"));
  m_rate->setRange(0.1, 60000.0);
  m_rate->setDecimals(1);
  m_rate->setValue(20.0);
  m_rate->setSuffix(tr(" /min"));
  m_rate->setToolTip(tr("Mean arrival rate of workpieces [workpieces/min], 0.1 to 60,000"));
  bar->addWidget(label(tr("Workpieces:")));
  bar->addWidget(m_count);
  bar->addWidget(label(tr("Arrival rate:")));
  bar->addWidget(m_rate);
  bar->addWidget(label(tr("Seed:")));
  bar->addWidget(m_seed);
  m_run = new QPushButton(tr("Run"), runPage);
  m_run->setObjectName(QStringLiteral("simRun"));
  m_cancel = new QPushButton(tr("Cancel"), runPage);
  m_cancel->setObjectName(QStringLiteral("simCancel"));
  m_progress = new QProgressBar(runPage);
  m_progress->setObjectName(QStringLiteral("simProgress"));
  m_progress->setRange(0, 1000);
  m_progress->setValue(0);
  m_progress->setFormat(QStringLiteral("%p%"));
  m_play = new QPushButton(tr("Play in 3D"), runPage);
  m_play->setToolTip(tr("Play the finished run in the 3D cell tab"));
  m_export = new QPushButton(tr("Export events CSV…"), runPage);
  bar->addStretch(1);
  rl->addLayout(bar);
  // Inputs above, actions below: the page fits beside the parameters on a 1280 px screen.
  auto* actions = new QHBoxLayout;
  actions->addWidget(m_run);
  actions->addWidget(m_cancel);
  actions->addWidget(m_progress, 1);
  actions->addWidget(m_play);
  actions->addWidget(m_export);
  rl->addLayout(actions);
  m_counters = new QLabel(runPage);
  m_counters->setObjectName(QStringLiteral("simCounters"));
  QFont big = m_counters->font();
  big.setPointSizeF(big.pointSizeF() * 1.25);
  big.setBold(true);
  m_counters->setFont(big);
  rl->addWidget(m_counters);
  m_status = new QLabel(runPage);
  m_status->setStyleSheet(QStringLiteral("color: #555"));
  m_status->setWordWrap(true);
  rl->addWidget(m_status);
  auto* split = new QSplitter(Qt::Vertical, runPage);
  auto* charts = new QWidget(split);
  auto* cl = new QHBoxLayout(charts);
  cl->setContentsMargins(0, 0, 0, 0);
  m_misses = new widgets::BarChartView(charts);
  m_misses->setObjectName(QStringLiteral("missCauseChart"));
  m_misses->setTitle(tr("Missed workpieces by cause"));
  m_misses->setAxisTitles(tr("cause"), tr("workpieces"));
  m_cycles = new widgets::BarChartView(charts);
  m_cycles->setObjectName(QStringLiteral("cycleTimeHistogram"));
  m_cycles->setTitle(tr("Cycle time of the picks (decision → release done)"));
  m_cycles->setAxisTitles(tr("cycle time [s]"), tr("picks"));
  cl->addWidget(m_misses);
  cl->addWidget(m_cycles);
  m_log = new widgets::EventLogModel(this);
  m_table = new QTableView(split);
  m_table->setObjectName(QStringLiteral("eventLog"));
  m_table->setModel(m_log);
  m_table->setAlternatingRowColors(true);
  m_table->verticalHeader()->setVisible(false);
  m_table->verticalHeader()->setDefaultSectionSize(m_table->fontMetrics().height() + 4);
  m_table->horizontalHeader()->setSectionResizeMode(QHeaderView::ResizeToContents);
  split->addWidget(charts);
  split->addWidget(m_table);
  split->setStretchFactor(0, 3);
  split->setStretchFactor(1, 2);
  rl->addWidget(split, 1);
  m_tabs->addTab(runPage, tr("Run"));

  // ---- Sweep ----
  auto* sweepPage = new QWidget(m_tabs);
  auto* sl = new QVBoxLayout(sweepPage);
  sl->setContentsMargins(8, 6, 8, 6);
  auto* axes = new QVBoxLayout;  // one axis per row (narrow screens)
  const auto axisBox = [&](const QString& title, AxisFields& f) {
    auto* g = new QGroupBox(title, sweepPage);
    auto* fl = new QHBoxLayout(g);
    f.parameter = new QComboBox(g);
    for (int p = 0; p < 4; ++p) f.parameter->addItem(sweepParameterName(static_cast<SweepParameter>(p)), p);
    f.min = new QDoubleSpinBox(g);
    f.max = new QDoubleSpinBox(g);
    for (auto* s : {f.min, f.max}) {
      s->setRange(0.0, 1e9);
      s->setDecimals(0);
    }
    f.steps = new QSpinBox(g);
    f.steps->setRange(1, 30);
    f.steps->setValue(5);
    fl->addWidget(f.parameter);
    fl->addWidget(new QLabel(tr("from"), g));
    fl->addWidget(f.min);
    fl->addWidget(new QLabel(tr("to"), g));
    fl->addWidget(f.max);
    fl->addWidget(new QLabel(tr("steps"), g));
    fl->addWidget(f.steps);
    axes->addWidget(g);
  };
  axisBox(tr("x axis"), m_x);
  axisBox(tr("y axis"), m_y);
  sl->addLayout(axes);
  auto* sbar = new QHBoxLayout;
  m_runSweep = new QPushButton(tr("Run sweep"), sweepPage);
  m_cancelSweep = new QPushButton(tr("Cancel"), sweepPage);
  m_sweepProgress = new QProgressBar(sweepPage);
  m_sweepStatus = new QLabel(sweepPage);
  m_sweepStatus->setStyleSheet(QStringLiteral("color: #555"));
  sbar->addWidget(m_runSweep);
  sbar->addWidget(m_cancelSweep);
  sbar->addWidget(m_sweepProgress, 1);
  sbar->addWidget(m_sweepStatus, 2);
  sl->addLayout(sbar);
  m_heat = new widgets::HeatMapView(sweepPage);
  m_heat->setObjectName(QStringLiteral("sweepHeatMap"));
  sl->addWidget(m_heat, 1);
  m_tabs->addTab(sweepPage, tr("Sweep (heat map)"));
  setSweepAxes({SweepParameter::MaxVelocity, 200.0, 800.0, 5}, {SweepParameter::ConveyorSpeed, 50.0, 150.0, 5});

  connect(m_run, &QPushButton::clicked, this, [this] { run(); });
  connect(m_cancel, &QPushButton::clicked, this, &SimulationPage::cancel);
  connect(m_runSweep, &QPushButton::clicked, this, [this] { runSweep(); });
  connect(m_cancelSweep, &QPushButton::clicked, this, &SimulationPage::cancel);
  connect(m_play, &QPushButton::clicked, this, [this] {
    if (m_runner->replay()) emit playRequested(m_runner->replay());
  });
  connect(m_export, &QPushButton::clicked, this, [this] {
    const QString f = QFileDialog::getSaveFileName(this, tr("Export event log"), QStringLiteral("events.csv"),
                                                   tr("CSV (*.csv)"));
    if (!f.isEmpty() && !exportCsv(f)) QMessageBox::warning(this, tr("Export"), m_error);
  });
  connect(m_runner, &SimulationRunner::progress, this,
          [this](double fraction, const sim::Statistics& s, double time) { showStats(s, fraction, time); });
  connect(m_runner, &SimulationRunner::finished, this, [this] {
    const auto& r = m_runner->result();
    showStats(r.stats, 1.0, r.stats.duration);
    m_log->setEvents(std::make_shared<const std::vector<sim::WorkpieceEvent>>(r.events));
    m_cycles->setHistogram(widgets::cycleTimeBins(r.events, 20));
    m_status->setText(tr("Finished: %1 workpieces over %2 s simulated; cycle time mean %3 s, p95 %4 s; "
                         "robot busy %5 %; %6 picks slowed down.")
                          .arg(r.stats.generated)
                          .arg(r.stats.duration, 0, 'f', 1)
                          .arg(r.stats.cycle_mean, 0, 'f', 3)
                          .arg(r.stats.cycle_p95, 0, 'f', 3)
                          .arg(r.stats.utilization * 100.0, 0, 'f', 1)
                          .arg(r.stats.slowed_down));
    setBusy(false, false);
    emit runFinished();
  });
  connect(m_runner, &SimulationRunner::cancelled, this, [this] {
    m_status->setText(tr("Cancelled."));
    m_sweepStatus->setText(tr("Cancelled."));
    setBusy(false, false);
  });
  connect(m_runner, &SimulationRunner::sweepPoint, this, [this](int ix, int iy, double v) {
    m_heat->setValue(ix, iy, v);
    ++m_sweepDone;
    m_sweepProgress->setValue(m_sweepDone);
  });
  connect(m_runner, &SimulationRunner::sweepFinished, this, [this] {
    int invalid = 0;
    QString first;
    for (const auto& e : m_runner->sweep().errors)
      if (!e.empty()) {
        if (invalid++ == 0) first = QString::fromStdString(e);
      }
    m_sweepStatus->setText(invalid == 0 ? tr("Done: %1 points.").arg(m_sweepDone)
                                        : tr("Done; %1 points invalid (grey), e.g. %2").arg(invalid).arg(first));
    setBusy(false, true);
    emit sweepFinished();
  });
  showStats(sim::Statistics{}, 0.0, 0.0);
  setBusy(false, false);
}

SimulationPage::~SimulationPage() = default;

sim::SimulationConfig SimulationPage::config() const {
  sim::SimulationConfig c;
  c.count = static_cast<std::size_t>(m_count->value());
  c.seed = static_cast<std::uint64_t>(m_seed->value());
  c.stream.rate = m_rate->value();
  return c;
}

void SimulationPage::setCount(int count) { m_count->setValue(count); }
void SimulationPage::setSeed(int seed) { m_seed->setValue(seed); }
void SimulationPage::setArrivalRate(double perMinute) { m_rate->setValue(perMinute); }
void SimulationPage::showSweep(bool sweep) { m_tabs->setCurrentIndex(sweep ? 1 : 0); }

SweepAxis SimulationPage::sweepX() const {
  return {static_cast<SweepParameter>(m_x.parameter->currentData().toInt()), m_x.min->value(), m_x.max->value(),
          m_x.steps->value()};
}

SweepAxis SimulationPage::sweepY() const {
  return {static_cast<SweepParameter>(m_y.parameter->currentData().toInt()), m_y.min->value(), m_y.max->value(),
          m_y.steps->value()};
}

void SimulationPage::setSweepAxes(const SweepAxis& x, const SweepAxis& y) {
  for (auto [f, a] : {std::pair{&m_x, x}, std::pair{&m_y, y}}) {
    f->parameter->setCurrentIndex(static_cast<int>(a.parameter));
    f->min->setValue(a.min);
    f->max->setValue(a.max);
    f->steps->setValue(a.steps);
  }
}

void SimulationPage::showStats(const sim::Statistics& s, double fraction, double time) {
  m_progress->setValue(static_cast<int>(std::lround(fraction * 1000.0)));
  m_counters->setText(tr("picked %1    missed %2    %3 picks/min    t = %4 s")
                          .arg(s.picked)
                          .arg(s.missed)
                          .arg(s.picks_per_minute, 0, 'f', 1)
                          .arg(time, 0, 'f', 1));
  QStringList labels;
  std::vector<double> values;
  for (std::size_t i = 0; i < sim::kMissCauseCount; ++i) {
    labels << causeLabel(static_cast<sim::MissCause>(i));
    values.push_back(static_cast<double>(s.miss_causes[i]));
  }
  m_misses->setBars(labels, values);
}

void SimulationPage::setBusy(bool busy, bool sweep) {
  m_run->setEnabled(!busy);
  m_runSweep->setEnabled(!busy);
  m_cancel->setEnabled(busy && !sweep);
  m_cancelSweep->setEnabled(busy && sweep);
  m_play->setEnabled(!busy && m_runner->replay() != nullptr);
  m_export->setEnabled(!busy && !m_log->events().empty());
}

bool SimulationPage::run() {
  if (m_runner->isRunning()) return false;
  m_runCell = m_cellSource();
  if (!m_runner->start(m_runCell, config())) {
    m_status->setText(tr("Cannot run: %1").arg(QString::fromStdString(m_runner->error().message)));
    return false;
  }
  m_status->setText(tr("Running %1 workpieces…").arg(m_count->value()));
  showStats(sim::Statistics{}, 0.0, 0.0);
  setBusy(true, false);
  return true;
}

bool SimulationPage::runSweep() {
  if (m_runner->isRunning()) return false;
  const SweepAxis x = sweepX(), y = sweepY();
  if (x.parameter == y.parameter) {
    m_sweepStatus->setText(tr("Choose two different parameters for the x and y axes."));
    return false;
  }
  std::vector<double> xs, ys;
  for (int i = 0; i < x.steps; ++i) xs.push_back(x.value(i));
  for (int i = 0; i < y.steps; ++i) ys.push_back(y.value(i));
  m_heat->setGrid(x.steps, y.steps, {}, xs, ys, sweepParameterName(x.parameter), sweepParameterName(y.parameter),
                  tr("picks/min"));
  m_sweepDone = 0;
  m_sweepProgress->setRange(0, x.steps * y.steps);
  m_sweepProgress->setValue(0);
  if (!m_runner->startSweep(m_cellSource(), config(), x, y)) return false;
  m_sweepStatus->setText(tr("Sweeping %1 points of %2 workpieces each…").arg(x.steps * y.steps).arg(m_count->value()));
  setBusy(true, true);
  return true;
}

void SimulationPage::cancel() { m_runner->cancel(); }

bool SimulationPage::exportCsv(const QString& fileName) {
  if (m_log->events().empty()) {
    m_error = tr("No event log: run a simulation first.");
    return false;
  }
  QFile f(fileName);
  if (!f.open(QIODevice::WriteOnly | QIODevice::Truncate)) {
    m_error = tr("Cannot write %1: %2").arg(fileName, f.errorString());
    return false;
  }
  const std::string csv = eventLogCsv(m_runCell, m_log->events());
  if (f.write(csv.data(), static_cast<qint64>(csv.size())) != static_cast<qint64>(csv.size())) {
    m_error = tr("Cannot write %1: %2").arg(fileName, f.errorString());
    return false;
  }
  return true;
}

}  // namespace pickline::gui
