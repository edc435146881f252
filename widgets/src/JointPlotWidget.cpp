#include "pickline/widgets/JointPlotWidget.h"

#include <QChart>
#include <QChartView>
#include <QLabel>
#include <QGraphicsLayout>
#include <QLegend>
#include <QLegendMarker>
#include <QLineSeries>
#include <QValueAxis>
#include <QVBoxLayout>
#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>

#include "pickline/widgets/LineThinning.h"

namespace pickline::widgets {

namespace {

constexpr int kJoints = 4;
constexpr int kQuantities = 3;
const std::array<QColor, kJoints> kColors{QColor(0x1f, 0x77, 0xb4), QColor(0xd6, 0x27, 0x28), QColor(0x2c, 0xa0, 0x2c),
                                          QColor(0x94, 0x67, 0xbd)};
const std::array<const char*, kJoints> kNames{"q1 shoulder", "q2 elbow", "q3 quill", "q4 tool"};

double valueOf(const kinematics::JointSample& s, int quantity, int joint) {
  return quantity == 0 ? s.position[joint] : quantity == 1 ? s.velocity[joint] : s.acceleration[joint];
}

// A joint's value in the UI's unit: degrees for the rotary joints, mm for q3.
double display(int joint, double v) { return joint == kinematics::kZJoint ? v : v * 180.0 / std::numbers::pi; }

QString unitOf(int quantity, int joint) {
  const bool lin = joint == kinematics::kZJoint;
  switch (quantity) {
    case 0: return lin ? QStringLiteral("mm") : QStringLiteral("deg");
    case 1: return lin ? QStringLiteral("mm/s") : QStringLiteral("deg/s");
    default: return lin ? QStringLiteral("mm/s²") : QStringLiteral("deg/s²");
  }
}

}  // namespace

struct JointPlotWidget::Private {
  QLabel* summary{nullptr};
  std::array<QChart*, kQuantities> charts{};
  std::array<std::array<QLineSeries*, kJoints>, kQuantities> series{};
  std::array<QLineSeries*, kQuantities> upper{}, lower{}, violation{};
  std::array<QValueAxis*, kQuantities> ax{}, ay{};
  std::array<std::array<QList<QPointF>, kJoints>, kQuantities> points;
};

JointPlotWidget::JointPlotWidget(QWidget* parent) : QWidget(parent), d(std::make_unique<Private>()) {
  auto* layout = new QVBoxLayout(this);
  layout->setContentsMargins(4, 2, 4, 2);
  layout->setSpacing(0);
  d->summary = new QLabel(this);
  d->summary->setObjectName(QStringLiteral("jointSummary"));
  d->summary->setTextFormat(Qt::RichText);
  d->summary->setWordWrap(true);
  d->summary->setTextInteractionFlags(Qt::TextSelectableByMouse);
  layout->addWidget(d->summary);
  const std::array<QString, kQuantities> titles{tr("position [% of range]"), tr("velocity [% of limit]"),
                                                tr("acceleration [% of limit]")};
  for (int q = 0; q < kQuantities; ++q) {
    auto* chart = new QChart;
    chart->setMargins(QMargins(4, 2, 4, 2));
    chart->layout()->setContentsMargins(0, 0, 0, 0);
    chart->setBackgroundRoundness(0);
    chart->legend()->setVisible(q == 0);
    chart->legend()->setAlignment(Qt::AlignRight);
    auto* ax = new QValueAxis;
    auto* ay = new QValueAxis;
    ax->setLabelsVisible(q == kQuantities - 1);
    ax->setLabelFormat(QStringLiteral("%.2f"));
    ay->setTitleText(titles[q]);
    QFont tf = ay->titleFont();
    tf.setPointSizeF(std::max(7.0, tf.pointSizeF() * 0.8));
    tf.setBold(false);
    ay->setTitleFont(tf);
    ay->setLabelFormat(QStringLiteral("%d"));
    ay->setTickCount(5);
    if (q == kQuantities - 1) {
      ax->setTitleText(tr("t [s] (door path: up, level, down)"));
      ax->setTitleFont(tf);
    }
    chart->addAxis(ax, Qt::AlignBottom);
    chart->addAxis(ay, Qt::AlignLeft);
    const auto add = [&](QLineSeries* s) {
      chart->addSeries(s);
      s->attachAxis(ax);
      s->attachAxis(ay);
    };
    QPen limitPen(QColor(0xc0, 0x30, 0x30), 1.2, Qt::DashLine);
    d->upper[q] = new QLineSeries;
    d->lower[q] = new QLineSeries;
    d->violation[q] = new QLineSeries;
    for (auto* s : {d->upper[q], d->lower[q]}) {
      s->setPen(limitPen);
      add(s);
    }
    d->violation[q]->setPen(QPen(QColor(0xc0, 0x10, 0x10), 2.0));
    add(d->violation[q]);
    for (int j = 0; j < kJoints; ++j) {
      auto* s = new QLineSeries;
      s->setName(QString::fromLatin1(kNames[j]));
      s->setPen(QPen(kColors[j], 1.6));
      add(s);
      d->series[q][j] = s;
    }
    for (auto* m : chart->legend()->markers())
      if (m->series() == d->upper[q] || m->series() == d->lower[q] || m->series() == d->violation[q]) m->setVisible(false);
    d->charts[q] = chart;
    d->ax[q] = ax;
    d->ay[q] = ay;
    auto* view = new QChartView(chart, this);
    view->setRenderHint(QPainter::Antialiasing);
    view->setMinimumHeight(70);
    layout->addWidget(view, 1);
  }
  clear(tr("No move checked yet."));
}

JointPlotWidget::~JointPlotWidget() = default;

double JointPlotWidget::percentOfLimit(const kinematics::ScaraParameters& robot, Quantity quantity, int joint,
                                       double value) {
  const auto j = static_cast<std::size_t>(joint);
  switch (quantity) {
    case Quantity::Position: {
      const auto& r = robot.joint_limits[j];
      const double mid = 0.5 * (r.min + r.max), half = 0.5 * (r.max - r.min);
      return half > 0.0 ? 100.0 * (value - mid) / half : 0.0;
    }
    case Quantity::Velocity:
      return robot.joint_max_velocity[j] > 0.0 ? 100.0 * value / robot.joint_max_velocity[j] : 0.0;
    case Quantity::Acceleration:
      return robot.joint_max_acceleration[j] > 0.0 ? 100.0 * value / robot.joint_max_acceleration[j] : 0.0;
  }
  return 0.0;
}

void JointPlotWidget::clear(const QString& reason) {
  for (int q = 0; q < kQuantities; ++q) {
    for (int j = 0; j < kJoints; ++j) {
      d->series[q][j]->clear();
      d->points[q][j].clear();
    }
    d->upper[q]->clear();
    d->lower[q]->clear();
    d->violation[q]->clear();
  }
  d->summary->setText(reason);
}

void JointPlotWidget::setTrajectory(const kinematics::JointTrajectory& traj, const kinematics::ScaraParameters& robot,
                                    const QString& title) {
  const auto& samples = traj.samples;
  if (samples.empty()) {
    clear(traj.report.error.ok() ? tr("The move has no samples.")
                                 : QString::fromStdString(traj.report.error.message));
    return;
  }
  const double t0 = samples.front().t, t1 = std::max(samples.back().t, t0 + 1e-6);
  std::array<double, kQuantities> peakPct{};
  std::array<std::array<double, kJoints>, kQuantities> peak{};
  for (int q = 0; q < kQuantities; ++q) {
    for (int j = 0; j < kJoints; ++j) {
      QList<QPointF> pts;
      pts.reserve(static_cast<qsizetype>(samples.size()));
      for (const auto& s : samples) {
        const double v = valueOf(s, q, j);
        pts.append({s.t, percentOfLimit(robot, static_cast<Quantity>(q), j, v)});
        peakPct[q] = std::max(peakPct[q], std::abs(pts.back().y()));
        peak[q][j] = std::max(peak[q][j], std::abs(display(j, v)));
      }
      d->points[q][j] = pts;
      // Drawn: the samples a 0.25 px thinning keeps (exact values, visually identical).
      const std::vector<QPointF> all(pts.begin(), pts.end());
      // A finer scale than any screen shows (2000 px wide, 4 px per %): nothing visible is dropped.
      const PixelScale scale{t0, 2000.0 / (t1 - t0), -1000.0, 4.0};
      d->series[q][j]->replace(thinPolyline(all, scale, 0.25));
    }
    const double top = std::max(110.0, std::ceil(peakPct[q] * 1.1 / 10.0) * 10.0);
    d->ax[q]->setRange(t0, t1);
    d->ay[q]->setRange(-top, top);
    d->upper[q]->replace(QList<QPointF>{{t0, 100.0}, {t1, 100.0}});
    d->lower[q]->replace(QList<QPointF>{{t0, -100.0}, {t1, -100.0}});
    d->violation[q]->clear();
  }
  QStringList peaks;
  for (int j = 0; j < kJoints; ++j)
    peaks << tr("%1: |q'| %2 %3, |q''| %4 %5")
                 .arg(QString::fromLatin1(kNames[j]).section(QLatin1Char(' '), 0, 0))
                 .arg(peak[1][j], 0, 'g', 4)
                 .arg(unitOf(1, j))
                 .arg(peak[2][j], 0, 'g', 4)
                 .arg(unitOf(2, j));
  QString verdict;
  if (traj.report.violation) {
    const auto& v = *traj.report.violation;
    const int q = v.kind == kinematics::ViolationKind::Velocity ? 1 : v.kind == kinematics::ViolationKind::Acceleration ? 2 : 0;
    const double top = d->ay[q]->max();
    d->violation[q]->replace(QList<QPointF>{{v.time, -top}, {v.time, top}});
    const auto kind = kinematics::to_string(v.kind);
    verdict = v.kind == kinematics::ViolationKind::Unreachable
                  ? tr("<b style='color:#a40000'>✗ unreachable at t = %1 s</b>").arg(v.time, 0, 'f', 3)
                  : tr("<b style='color:#a40000'>✗ %1 %2 limit exceeded at t = %3 s: %4 %5 (limit %6 %5)</b>")
                        .arg(QString::fromLatin1(kNames[std::clamp(v.joint, 0, 3)]),
                             QString::fromLatin1(kind.data(), static_cast<qsizetype>(kind.size())))
                        .arg(v.time, 0, 'f', 3)
                        .arg(display(v.joint, v.value), 0, 'g', 4)
                        .arg(unitOf(q, v.joint))
                        .arg(display(v.joint, v.limit), 0, 'g', 4);
  } else if (traj.report.feasible()) {
    verdict = tr("<b style='color:#1a7a1a'>✓ within every joint limit</b> (%1 samples)")
                  .arg(static_cast<qulonglong>(traj.report.samples));
  } else {
    verdict = QString::fromStdString(traj.report.error.message).toHtmlEscaped();
  }
  d->summary->setText(tr("%1%2 &nbsp; <span style='color:#555'>%3</span>")
                          .arg(title.isEmpty() ? QString() : QStringLiteral("<b>%1</b> &nbsp; ").arg(title.toHtmlEscaped()),
                               verdict, peaks.join(QStringLiteral(" · "))));
}

QList<QPointF> JointPlotWidget::seriesPoints(Quantity quantity, int joint) const {
  return d->points[static_cast<int>(quantity)][std::clamp(joint, 0, kJoints - 1)];
}

QString JointPlotWidget::summaryText() const { return d->summary->text(); }

}  // namespace pickline::widgets
