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
#include <QLineSeries>
#include <QPainter>
#include <QPushButton>
#include <QSignalBlocker>
#include <QSplitter>
#include <QSvgGenerator>
#include <QTableWidget>
#include <QValueAxis>
#include <QVBoxLayout>

#include <array>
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
  QLabel* status{nullptr};
  QChart* chart{nullptr};
  QChartView* view{nullptr};
  std::array<QLineSeries*, 3> series{};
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
  for (int i = 0; i < 3; ++i) {
    series[i]->replace(pts[i]);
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
  QString setName = set >= 0 && static_cast<std::size_t>(set) < layout.sets.size()
                        ? QString::fromStdString(layout.sets[static_cast<std::size_t>(set)].name)
                        : QString();
  chart->setTitle(tr("Picking time per case, set %1 (cf. the paper's Figure 11)").arg(setName));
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
  d->run->setToolTip(tr("Solve every case of the layout with proposed, ni and exhaustive (in the background)"));
  bar->addWidget(d->run);
  d->status = new QLabel(this);
  d->status->setObjectName(QStringLiteral("comparisonStatus"));
  bar->addWidget(d->status, 1);
  layout->addLayout(bar);

  d->chart = new QChart();
  d->chart->setAnimationOptions(QChart::NoAnimation);
  d->chart->legend()->setAlignment(Qt::AlignBottom);
  d->chart->setBackgroundRoundness(0);
  d->chart->setMargins(QMargins(4, 4, 4, 4));
  d->ax = new QValueAxis();
  d->ax->setTitleText(tr("case (place point × workpiece)"));
  d->ax->setLabelFormat(QStringLiteral("%d"));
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
  // Where the methods agree their points coincide: the optimum is a wide pale band at the back,
  // ni a large marker, proposed a small marker on top, so that all three stay visible.
  for (int i : {2, 1, 0}) {
    auto* s = new QLineSeries();
    QColor c = methodColor(kMethods[i]);
    if (kMethods[i] == pick::Method::Exhaustive) {
      c.setAlpha(90);
      s->setPen(QPen(c, 9.0, Qt::SolidLine, Qt::RoundCap, Qt::RoundJoin));
    } else if (kMethods[i] == pick::Method::Ni) {
      s->setPen(QPen(c, 1.5, Qt::DashLine));
      s->setPointsVisible(true);
      s->setMarkerSize(11.0);
    } else {
      s->setPen(QPen(c, 1.5));
      s->setPointsVisible(true);
      s->setMarkerSize(6.0);
    }
    s->setName(methodLabel(kMethods[i]));
    d->chart->addSeries(s);
    s->attachAxis(d->ax);
    s->attachAxis(d->ay);
    d->series[i] = s;
  }
  d->view = new QChartView(d->chart, this);
  d->view->setRenderHint(QPainter::Antialiasing);
  d->view->setMinimumHeight(260);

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
  d->run->setEnabled(!busy);
  d->status->setText(text);
}

void ComparisonView::setMessage(const QString& text) {
  d->status->setText(text);
  d->chart->setTitle(text);
}

QList<QPointF> ComparisonView::seriesPoints(pick::Method method) const { return d->series[methodIndex(method)]->points(); }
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
