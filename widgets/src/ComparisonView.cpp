#include "MethodStyle.h"
#include "pickline/widgets/ComparisonView.h"

#include <QChart>
#include <QChartView>
#include <QComboBox>
#include <QFileInfo>
#include <QHBoxLayout>
#include <QHeaderView>
#include <QLabel>
#include <QLegend>
#include <QFileDialog>
#include <QLineSeries>
#include <QMessageBox>
#include <QProgressBar>
#include <QSaveFile>
#include <QScatterSeries>
#include <QCursor>
#include <QToolTip>
#include <QPainter>
#include <QPushButton>
#include <QSignalBlocker>
#include <QSplitter>
#include <QSvgGenerator>
#include <QTableWidget>
#include <QValueAxis>
#include <QVBoxLayout>

#include <array>
#include <algorithm>
#include <cmath>

namespace pickline::widgets {

namespace {

using style::methodColor;
using style::methodLabel;

constexpr std::array<pick::Method, 3> kMethods{pick::Method::Proposed, pick::Method::Ni, pick::Method::Exhaustive};

int methodIndex(pick::Method m) {
  for (int i = 0; i < 3; ++i)
    if (kMethods[i] == m) return i;
  return 0;
}

}  // namespace

struct ComparisonView::Private {
  ComparisonView* q{nullptr};
  pick::ComparisonLayout layout;
  pick::ComparisonReport report;
  bool hasReport{false};
  int set{0};
  TimeMeasure measure{TimeMeasure::MotionTime};
  QComboBox* setCombo{nullptr};
  QComboBox* measureCombo{nullptr};
  QPushButton* run{nullptr};
  QPushButton* cancel{nullptr};
  QPushButton* exportCsv{nullptr};
  QProgressBar* progress{nullptr};
  QLabel* status{nullptr};
  QChart* chart{nullptr};
  QChartView* view{nullptr};
  std::array<QScatterSeries*, 3> series{};
  std::array<QList<QPointF>, 3> points;  // (case 1.., time) of each method, undrawn offsets
  bool busy{false};
  QValueAxis* ax{nullptr};
  QValueAxis* ay{nullptr};
  QTableWidget* table{nullptr};

  void updateChart();
  void updateTable();
};

void ComparisonView::Private::updateChart() {
  std::array<QList<QPointF>, 3> pts;
  double ymin = 1e300, ymax = -1e300;
  std::size_t caseCount = 0;
  std::array<int, 3> unreachable{};
  for (const auto& c : report.cases) {
    if (static_cast<int>(c.set_index) != set) continue;
    caseCount = std::max(caseCount, c.case_index + 1);
    const int mi = methodIndex(c.method);
    if (!c.result.reachable) {
      ++unreachable[mi];
      continue;
    }
    const double t = measure == TimeMeasure::MotionTime ? c.result.t_total : c.result.pick_time;
    pts[mi].append(QPointF(static_cast<double>(c.case_index + 1), t));
    ymin = std::min(ymin, t);
    ymax = std::max(ymax, t);
  }
  // Side by side about the case number: proposed left, ni on it, the optimum right.
  constexpr std::array<double, 3> kOffset{-0.22, 0.0, 0.22};
  for (int i = 0; i < 3; ++i) {
    points[i] = pts[i];
    QList<QPointF> drawn = pts[i];
    for (auto& p : drawn) p.rx() += kOffset[i];
    series[i]->replace(drawn);
    series[i]->setName(QStringLiteral("%1%2").arg(methodLabel(kMethods[i]),
                                                  unreachable[i] ? tr(" (%1 unreachable)").arg(unreachable[i]) : QString()));
  }
  if (ymin > ymax) {
    ymin = 0;
    ymax = 1;
  }
  const double pad = std::max(0.05 * (ymax - ymin), 0.01);
  ay->setRange(std::max(0.0, ymin - pad), ymax + pad);
  ay->applyNiceNumbers();
  ax->setRange(0.5, std::max<double>(static_cast<double>(caseCount), 1.0) + 0.5);
  // A label every 1, 2 or 5 cases, so that "10".."36" are never elided at 1280 px.
  const double plotWidth = std::max(100.0, chart->plotArea().width() > 0 ? chart->plotArea().width() : view->width() - 80.0);
  const double perCase = plotWidth / std::max<double>(static_cast<double>(caseCount), 1.0);
  const double every = perCase >= 22.0 ? 1.0 : perCase >= 11.0 ? 2.0 : 5.0;
  if (ax->tickInterval() != every) ax->setTickInterval(every);
  if (busy) return;  // the title shows the progress
  QString setName = set >= 0 && static_cast<std::size_t>(set) < layout.sets.size()
                        ? QString::fromStdString(layout.sets[static_cast<std::size_t>(set)].name)
                        : QString();
  chart->setTitle(hasReport ? tr("Picking time per case, parameter set %1 (cf. the paper's Figure 11)").arg(setName)
                            : tr("No study yet: press Run study"));
}

void ComparisonView::Private::updateTable() {
  const QStringList headers{tr("Set"),          tr("Method"),          tr("Cases"),
                            tr("Reachable"),    tr("Mean T_total [s]"), tr("Mean T [s]"),
                            tr("Mean solve [µs]"), tr("= optimum"),    tr("Later than optimum")};
  table->clear();
  table->setColumnCount(static_cast<int>(headers.size()));
  table->setHorizontalHeaderLabels(headers);
  table->setRowCount(static_cast<int>(report.summaries.size()));
  int row = 0;
  for (const auto& s : report.summaries) {
    const auto cell = [&](int col, const QString& text, bool right = true) {
      auto* it = new QTableWidgetItem(text);
      it->setTextAlignment(right ? (Qt::AlignRight | Qt::AlignVCenter) : (Qt::AlignLeft | Qt::AlignVCenter));
      it->setFlags(Qt::ItemIsEnabled | Qt::ItemIsSelectable);
      if (s.method == pick::Method::Exhaustive) it->setForeground(QColor(0x1a, 0x7f, 0x1a));
      table->setItem(row, col, it);
    };
    cell(0, QString::fromStdString(s.set), false);
    cell(1, methodLabel(s.method), false);
    cell(2, QString::number(s.cases));
    cell(3, QString::number(s.reachable));
    cell(4, QString::number(s.mean_t_total, 'f', 4));
    cell(5, QString::number(s.mean_pick_time, 'f', 4));
    cell(6, QString::number(s.mean_solve_ns / 1000.0, 'f', 2));
    cell(7, QString::number(s.matches_reference));
    cell(8, QString::number(s.later_than_reference));
    ++row;
  }
  const QStringList tips{tr("parameter set (Table 1 (a)-(e), Table 2; 'panel' = the values in the parameters panel)"),
                         tr("proposed: the paper's interval method; ni: Newton-Raphson baseline; exhaustive: dense "
                            "scan (the optimum)"),
                         tr("cases = place points × workpiece positions"),
                         tr("cases with a pick"),
                         tr("mean robot motion time T_up + T_level + T_down"),
                         tr("mean pick time T = T_total + wait"),
                         tr("median solve time per case, mean over the cases"),
                         tr("cases whose T equals the optimum's (within 1 ms)"),
                         tr("cases later than the optimum")};
  for (int c = 0; c < tips.size() && c < table->columnCount(); ++c) table->horizontalHeaderItem(c)->setToolTip(tips[c]);
  table->resizeColumnsToContents();
}

ComparisonView::ComparisonView(QWidget* parent) : QWidget(parent), d(std::make_unique<Private>()) {
  d->q = this;
  auto* layout = new QVBoxLayout(this);
  layout->setContentsMargins(6, 6, 6, 6);
  auto* bar = new QHBoxLayout;
  bar->addWidget(new QLabel(tr("Parameter set:"), this));
  d->setCombo = new QComboBox(this);
  d->setCombo->setObjectName(QStringLiteral("comparisonSet"));
  d->setCombo->setMinimumContentsLength(12);
  bar->addWidget(d->setCombo);
  bar->addSpacing(12);
  bar->addWidget(new QLabel(tr("Plot:"), this));
  d->measureCombo = new QComboBox(this);
  d->measureCombo->addItem(tr("T_total (motion time)"));
  d->measureCombo->addItem(tr("T (pick time, with waiting)"));
  bar->addWidget(d->measureCombo);
  bar->addSpacing(12);
  d->run = new QPushButton(tr("Run study"), this);
  d->run->setToolTip(tr("Solve every case of the layout with proposed, ni and exhaustive (in the background), "
                        "with the parameters panel's values as one more set"));
  bar->addWidget(d->run);
  d->cancel = new QPushButton(tr("Cancel"), this);
  d->cancel->setObjectName(QStringLiteral("comparisonCancel"));
  d->cancel->setVisible(false);
  bar->addWidget(d->cancel);
  d->progress = new QProgressBar(this);
  d->progress->setObjectName(QStringLiteral("comparisonProgress"));
  d->progress->setFormat(tr("%v of %m sets"));
  d->progress->setMaximumWidth(220);
  d->progress->setVisible(false);
  bar->addWidget(d->progress);
  d->exportCsv = new QPushButton(tr("Export CSV…"), this);
  d->exportCsv->setObjectName(QStringLiteral("comparisonExport"));
  d->exportCsv->setToolTip(tr("Save every case (set, place point, workpiece, method, times) as CSV"));
  d->exportCsv->setEnabled(false);
  bar->addWidget(d->exportCsv);
  d->status = new QLabel(this);
  d->status->setObjectName(QStringLiteral("comparisonStatus"));
  // A long status must not widen the window past a 1280 px screen.
  d->status->setSizePolicy(QSizePolicy::Ignored, QSizePolicy::Preferred);
  bar->addWidget(d->status, 1);
  layout->addLayout(bar);

  d->chart = new QChart();
  d->chart->setAnimationOptions(QChart::NoAnimation);
  d->chart->legend()->setAlignment(Qt::AlignBottom);
  d->chart->setBackgroundRoundness(0);
  d->chart->setMargins(QMargins(4, 4, 4, 4));
  d->ax = new QValueAxis();
  d->ax->setTitleText(tr("case = (place point − 1) × workpieces + workpiece  (hover a point for E and D)"));
  d->ax->setLabelFormat(QStringLiteral("%d"));
  d->ax->setTruncateLabels(false);
  d->ax->setTickType(QValueAxis::TicksDynamic);
  d->ax->setTickAnchor(1.0);
  d->ax->setTickInterval(1.0);
  d->ax->setGridLinePen(QPen(QColor(0xee, 0xee, 0xee), 1));
  d->ay = new QValueAxis();
  d->ay->setTitleText(tr("time [s]"));
  d->ay->setLabelFormat(QStringLiteral("%.2f"));
  d->ay->setGridLinePen(QPen(QColor(0xdd, 0xdd, 0xdd), 1));
  d->chart->addAxis(d->ax, Qt::AlignBottom);
  d->chart->addAxis(d->ay, Qt::AlignLeft);
  // Markers only (the cases are not a sequence), side by side per case (updateChart): proposed a
  // filled circle, ni a ring, the optimum a pale square, so that equal values stay visible.
  for (int i : {2, 1, 0}) {
    auto* s = new QScatterSeries();
    const QColor c = methodColor(kMethods[i]);
    if (kMethods[i] == pick::Method::Exhaustive) {
      s->setMarkerShape(QScatterSeries::MarkerShapeRectangle);
      s->setMarkerSize(9.0);
      QColor fill = c;
      fill.setAlpha(120);
      s->setBrush(fill);
      s->setPen(QPen(c, 1.0));
    } else if (kMethods[i] == pick::Method::Ni) {
      s->setMarkerShape(QScatterSeries::MarkerShapeCircle);
      s->setMarkerSize(9.0);
      s->setBrush(Qt::white);
      s->setPen(QPen(c, 2.0));
    } else {
      s->setMarkerShape(QScatterSeries::MarkerShapeCircle);
      s->setMarkerSize(7.0);
      s->setBrush(c);
      s->setPen(QPen(c.darker(130), 1.0));
    }
    s->setName(methodLabel(kMethods[i]));
    d->chart->addSeries(s);
    s->attachAxis(d->ax);
    s->attachAxis(d->ay);
    d->series[i] = s;
    const pick::Method m = kMethods[i];
    connect(s, &QScatterSeries::hovered, this, [this, m](const QPointF& p, bool state) {
      if (!state) {
        QToolTip::hideText();
        return;
      }
      const auto caseIndex = static_cast<std::size_t>(std::max(0L, std::lround(p.x()) - 1));
      QToolTip::showText(QCursor::pos(), pointText(m, caseIndex), d->view);
    });
  }
  d->view = new QChartView(d->chart, this);
  d->view->setRenderHint(QPainter::Antialiasing);
  d->view->setMinimumHeight(180);

  d->table = new QTableWidget(this);
  d->table->setObjectName(QStringLiteral("comparisonTable"));
  d->table->verticalHeader()->hide();
  d->table->setAlternatingRowColors(true);
  d->table->horizontalHeader()->setStretchLastSection(false);
  d->table->verticalHeader()->setDefaultSectionSize(d->table->fontMetrics().height() + 6);
  d->table->setSelectionBehavior(QAbstractItemView::SelectRows);

  auto* split = new QSplitter(Qt::Vertical, this);
  split->addWidget(d->view);
  split->addWidget(d->table);
  split->setStretchFactor(0, 3);
  split->setStretchFactor(1, 2);
  layout->addWidget(split, 1);

  connect(d->run, &QPushButton::clicked, this, &ComparisonView::runRequested);
  connect(d->cancel, &QPushButton::clicked, this, &ComparisonView::cancelRequested);
  connect(d->chart, &QChart::plotAreaChanged, this, [this](const QRectF& area) {
    const double cases = d->ax->max() - d->ax->min();
    const double perCase = area.width() / std::max(cases, 1.0);
    const double every = perCase >= 22.0 ? 1.0 : perCase >= 11.0 ? 2.0 : 5.0;
    if (d->ax->tickInterval() != every) d->ax->setTickInterval(every);
  });
  connect(d->exportCsv, &QPushButton::clicked, this, [this] {
    const QString f = QFileDialog::getSaveFileName(this, tr("Export comparison cases"), QStringLiteral("comparison.csv"),
                                                   tr("CSV (*.csv)"));
    if (f.isEmpty()) return;
    QSaveFile out(f);
    if (!out.open(QIODevice::WriteOnly) || out.write(casesCsv().toUtf8()) < 0 || !out.commit())
      QMessageBox::warning(this, tr("Export"), tr("Could not write %1: %2").arg(f, out.errorString()));
  });
  connect(d->setCombo, qOverload<int>(&QComboBox::currentIndexChanged), this, [this](int i) {
    d->set = i;
    d->updateChart();
    emit currentSetChanged(i);
  });
  connect(d->measureCombo, qOverload<int>(&QComboBox::currentIndexChanged), this,
          [this](int i) { setTimeMeasure(static_cast<TimeMeasure>(i)); });
  d->updateChart();
}

ComparisonView::~ComparisonView() = default;

void ComparisonView::setReport(const pick::ComparisonLayout& layout, const pick::ComparisonReport& report) {
  d->layout = layout;
  d->report = report;
  d->hasReport = true;
  {
    QSignalBlocker b(d->setCombo);
    d->setCombo->clear();
    for (const auto& s : layout.sets)
      d->setCombo->addItem(QString::fromStdString(s.name + (s.group.empty() ? "" : "  (" + s.group + ")")));
    if (d->set >= d->setCombo->count()) d->set = 0;
    d->setCombo->setCurrentIndex(d->set);
  }
  d->exportCsv->setEnabled(true);
  d->updateChart();
  d->updateTable();
}

const pick::ComparisonReport& ComparisonView::report() const { return d->report; }
bool ComparisonView::hasReport() const { return d->hasReport; }

void ComparisonView::setCurrentSet(int index) {
  if (index >= 0 && index < d->setCombo->count()) d->setCombo->setCurrentIndex(index);
}
int ComparisonView::currentSet() const { return d->set; }

void ComparisonView::setTimeMeasure(TimeMeasure measure) {
  d->measure = measure;
  {
    QSignalBlocker b(d->measureCombo);
    d->measureCombo->setCurrentIndex(static_cast<int>(measure));
  }
  d->updateChart();
}

void ComparisonView::setBusy(bool busy, const QString& text) {
  d->busy = busy;
  d->run->setEnabled(!busy);
  d->cancel->setVisible(busy);
  d->cancel->setEnabled(busy);
  d->progress->setVisible(busy);
  d->status->setText(text);
  if (busy) {
    d->chart->setTitle(tr("Solving the study… %1").arg(text));
  } else {
    d->updateChart();
  }
}

void ComparisonView::setProgress(int done, int total) {
  d->progress->setRange(0, std::max(total, 1));
  d->progress->setValue(std::clamp(done, 0, std::max(total, 1)));
  if (d->busy) d->chart->setTitle(tr("Solving the study… %1 of %2 parameter sets done").arg(done).arg(total));
}

bool ComparisonView::isBusy() const { return d->busy; }
QString ComparisonView::chartTitle() const { return d->chart->title(); }

QString ComparisonView::caseText(std::size_t caseIndex) const {
  const auto& l = d->layout;
  const std::size_t nw = l.workpieces.size();
  if (nw == 0 || caseIndex >= nw * l.place_points.size()) return tr("case %1").arg(caseIndex + 1);
  const std::size_t pi = caseIndex / nw, wi = caseIndex % nw;
  return tr("case %1: E = place point %2 (%3, %4) mm, D = workpiece %5 (%6, %7) mm")
      .arg(caseIndex + 1)
      .arg(pi + 1)
      .arg(l.place_points[pi].x, 0, 'f', 0)
      .arg(l.place_points[pi].y, 0, 'f', 0)
      .arg(wi + 1)
      .arg(l.workpieces[wi].x, 0, 'f', 0)
      .arg(l.workpieces[wi].y, 0, 'f', 0);
}

QString ComparisonView::pointText(pick::Method method, std::size_t caseIndex) const {
  for (const auto& c : d->report.cases) {
    if (static_cast<int>(c.set_index) != d->set || c.case_index != caseIndex || c.method != method) continue;
    if (!c.result.reachable) return {};
    return tr("<b>%1</b><br>%2<br>T_total = %3 s, T = %4 s (wait %5 s)")
        .arg(methodLabel(method), caseText(caseIndex).toHtmlEscaped())
        .arg(c.result.t_total, 0, 'f', 4)
        .arg(c.result.pick_time, 0, 'f', 4)
        .arg(c.result.wait_time, 0, 'f', 4);
  }
  return {};
}

QString ComparisonView::casesCsv() const {
  QString out = QStringLiteral(
      "set,case,place_point,workpiece,e_x_mm,e_y_mm,d_x_mm,d_y_mm,method,reachable,t_total_s,pick_time_s,wait_s,"
      "solve_ns\n");
  const auto& l = d->layout;
  const std::size_t nw = std::max<std::size_t>(l.workpieces.size(), 1);
  for (const auto& c : d->report.cases) {
    const std::size_t pi = c.case_index / nw, wi = c.case_index % nw;
    const auto e = pi < l.place_points.size() ? l.place_points[pi] : pick::Point2{};
    const auto w = wi < l.workpieces.size() ? l.workpieces[wi] : pick::Point2{};
    const QString set = c.set_index < l.sets.size() ? QString::fromStdString(l.sets[c.set_index].name) : QString();
    out += QStringLiteral("%1,%2,%3,%4,%5,%6,%7,%8,%9,%10,%11,%12,%13,%14\n")
               .arg(set)
               .arg(c.case_index + 1)
               .arg(pi + 1)
               .arg(wi + 1)
               .arg(e.x, 0, 'g', 12)
               .arg(e.y, 0, 'g', 12)
               .arg(w.x, 0, 'g', 12)
               .arg(w.y, 0, 'g', 12)
               .arg(methodLabel(c.method))
               .arg(c.result.reachable ? 1 : 0)
               .arg(c.result.reachable ? QString::number(c.result.t_total, 'g', 12) : QString())
               .arg(c.result.reachable ? QString::number(c.result.pick_time, 'g', 12) : QString())
               .arg(c.result.reachable ? QString::number(c.result.wait_time, 'g', 12) : QString())
               .arg(c.solve_ns, 0, 'g', 12);
  }
  return out;
}

QString ComparisonView::tableCsv() const {
  QStringList lines;
  QStringList header;
  for (int c = 0; c < d->table->columnCount(); ++c) header << d->table->horizontalHeaderItem(c)->text();
  lines << header.join(QLatin1Char(','));
  for (int r = 0; r < d->table->rowCount(); ++r) {
    QStringList row;
    for (int c = 0; c < d->table->columnCount(); ++c) row << (d->table->item(r, c) ? d->table->item(r, c)->text() : QString());
    lines << row.join(QLatin1Char(','));
  }
  return lines.join(QLatin1Char('\n')) + QLatin1Char('\n');
}

void ComparisonView::setMessage(const QString& text) {
  d->status->setText(text);
  d->chart->setTitle(text);
}

QList<QPointF> ComparisonView::seriesPoints(pick::Method method) const { return d->points[methodIndex(method)]; }
QTableWidget* ComparisonView::table() const { return d->table; }

bool ComparisonView::exportChart(const QString& fileName) {
  const bool svg = QFileInfo(fileName).suffix().compare(QStringLiteral("svg"), Qt::CaseInsensitive) == 0;
  if (svg) {
    QSvgGenerator gen;
    gen.setFileName(fileName);
    gen.setSize(d->view->size());
    gen.setViewBox(QRect(QPoint(0, 0), d->view->size()));
    QPainter painter;
    if (!painter.begin(&gen)) return false;
    d->view->render(&painter);
    return painter.end();
  }
  return d->view->grab().save(fileName);
}

}  // namespace pickline::widgets
