// The limit-fit dialog (docs/limit-fit.md, docs/gui.md): shows what the core fitted.
#include "LimitFitDialog.h"

#include <QApplication>
#include <QComboBox>
#include <QHBoxLayout>
#include <QDialogButtonBox>
#include <QHeaderView>
#include <QLabel>
#include <QPushButton>
#include <QSignalBlocker>
#include <QTableWidget>
#include <QVBoxLayout>
#include <algorithm>

#include "pickline/record/feedback_samples.hpp"
#include "pickline/record/recording.hpp"
#include "pickline/widgets/ProfilePlotData.h"
#include "pickline/widgets/ProfilePlotWidget.h"

namespace pickline::gui {

LimitFitDialog::LimitFitDialog(const motion::MotionLimits& level, const motion::MotionLimits& vertical, QWidget* parent)
    : QDialog(parent), m_level(level), m_vertical(vertical) {
  setWindowTitle(tr("Identify limits from recording"));
  setObjectName(QStringLiteral("limitFitDialog"));
  auto* outer = new QVBoxLayout(this);
  auto* columns = new QHBoxLayout;
  outer->addLayout(columns, 1);
  auto* layout = new QVBoxLayout;
  columns->addLayout(layout, 0);
  m_summary = new QLabel(this);
  m_summary->setObjectName(QStringLiteral("limitFitSummary"));
  m_summary->setWordWrap(true);
  layout->addWidget(m_summary);
  m_table = new QTableWidget(6, 5, this);
  m_table->setObjectName(QStringLiteral("limitFitTable"));
  m_table->setHorizontalHeaderLabels({tr("Limit"), tr("In use"), tr("Fitted"), tr("± (1σ)"), tr("Status")});
  m_table->verticalHeader()->hide();
  m_table->setEditTriggers(QAbstractItemView::NoEditTriggers);
  m_table->horizontalHeader()->setSectionResizeMode(QHeaderView::ResizeToContents);
  m_table->setMinimumWidth(620);
  m_table->setMinimumHeight(230);
  layout->addWidget(m_table);
  layout->addStretch(1);

  // The selected move over its fit: measured speed and position against the fitted S-curve.
  auto* right = new QVBoxLayout;
  columns->addLayout(right, 1);
  auto* pick = new QHBoxLayout;
  pick->addWidget(new QLabel(tr("Move"), this));
  m_moveBox = new QComboBox(this);
  m_moveBox->setObjectName(QStringLiteral("limitFitMove"));
  m_moveBox->setSizeAdjustPolicy(QComboBox::AdjustToMinimumContentsLengthWithIcon);
  m_moveBox->setMinimumContentsLength(40);
  pick->addWidget(m_moveBox, 1);
  right->addLayout(pick);
  m_moveNote = new QLabel(this);
  m_moveNote->setObjectName(QStringLiteral("limitFitMoveNote"));
  m_moveNote->setWordWrap(true);
  right->addWidget(m_moveNote);
  m_plot = new widgets::ProfilePlotWidget(this);
  m_plot->setObjectName(QStringLiteral("limitFitPlot"));
  m_plot->setMinimumSize(560, 420);
  right->addWidget(m_plot, 1);
  connect(m_moveBox, &QComboBox::currentIndexChanged, this, [this](int i) { (void)selectMove(i); });

  auto* buttons = new QDialogButtonBox(QDialogButtonBox::Close, this);
  m_apply = buttons->addButton(tr("&Apply to cell"), QDialogButtonBox::ApplyRole);
  m_apply->setObjectName(QStringLiteral("limitFitApply"));
  m_apply->setEnabled(false);
  outer->addWidget(buttons);
  connect(buttons, &QDialogButtonBox::rejected, this, &QDialog::reject);
  connect(m_apply, &QPushButton::clicked, this, [this] {
    if (const auto merged = mergedLevel()) {
      emit applyRequested(*merged, mergedVertical());
      accept();
    }
  });
  m_summary->setText(tr("No recording loaded."));
}

bool LimitFitDialog::loadRecording(const QString& path) {
  QApplication::setOverrideCursor(Qt::WaitCursor);
  record::Recording rec;
  std::string why;
  const bool read = record::read_recording(path.toStdString(), rec, &why) == record::ReadStatus::Ok;
  const record::FeedbackStreams fb = read ? record::feedback_streams(rec) : record::FeedbackStreams{};
  std::vector<motion::MeasuredMove> level, vertical;
  for (const auto& s : fb.streams) {
    const motion::MoveSegmentation seg = motion::segment_moves(s);
    for (const auto& m : seg.moves) (m.axis == motion::MoveAxis::Level ? level : vertical).push_back(m);
  }
  m_moves = level;
  m_moves.insert(m_moves.end(), vertical.begin(), vertical.end());
  m_levelFit = motion::fit_limits(level);
  m_verticalFit = motion::fit_limits(vertical);
  m_compared = 0;
  m_meanDifference = m_maxDifference = 0.0;
  if (m_levelFit.ok()) {
    for (const auto& m : level) {
      const motion::CompareResult c = motion::compare_with_plan(m, m_level, m_levelFit.limits);
      if (!c.ok()) continue;
      m_meanDifference += c.comparison.duration_difference;
      m_maxDifference = std::max(m_maxDifference, c.comparison.duration_difference);
      ++m_compared;
    }
    if (m_compared > 0) m_meanDifference /= static_cast<double>(m_compared);
  }
  QApplication::restoreOverrideCursor();
  if (!read) {
    m_summary->setText(tr("Cannot read the recording: %1").arg(QString::fromStdString(why)));
  } else if (fb.status != record::FeedbackStatus::Ok) {
    m_summary->setText(tr("The recording holds no Dobot feedback (no link named dobot.feedback)."));
  } else {
    m_summary->setText(tr("%1\n%2 feedback samples; level: %3; vertical: %4")
                           .arg(path)
                           .arg(fb.samples)
                           .arg(QString::fromStdString(m_levelFit.ok() ? "fitted" : m_levelFit.error.message))
                           .arg(QString::fromStdString(m_verticalFit.ok() ? "fitted" : m_verticalFit.error.message)));
  }
  fill();
  fillMoves();
  return read && fb.status == record::FeedbackStatus::Ok && m_levelFit.ok();
}

void LimitFitDialog::fillMoves() {
  const QSignalBlocker block(m_moveBox);
  m_moveBox->clear();
  for (const motion::MeasuredMove& m : m_moves)
    m_moveBox->addItem(tr("%1, L = %2 mm, at %3 s%4")
                           .arg(QString::fromUtf8(motion::to_string(m.axis).data()))
                           .arg(m.distance, 0, 'f', 1)
                           .arg(m.t_last_rest, 0, 'f', 3)
                           .arg(m.slowed ? tr(" (slowed: not in the fit)") : QString()));
  m_selected = -1;
  if (m_moves.empty()) {
    m_moveNote->setText(tr("No moves in the recording."));
    m_plot->setData(widgets::ProfilePlotData{});
    m_plot->clearPinned();
    m_plot->clearLiveSeries();
    return;
  }
  m_moveBox->setCurrentIndex(0);
  (void)selectMove(0);
}

bool LimitFitDialog::selectMove(int index) {
  if (index < 0 || index >= moveCount()) return false;
  if (m_moveBox->currentIndex() != index) {
    const QSignalBlocker block(m_moveBox);
    m_moveBox->setCurrentIndex(index);
  }
  m_selected = index;
  const motion::MeasuredMove& m = m_moves[static_cast<std::size_t>(index)];
  const bool levelAxis = m.axis == motion::MoveAxis::Level;
  const motion::LimitFitResult& fit = levelAxis ? m_levelFit : m_verticalFit;
  const motion::MotionLimits& inUse = levelAxis ? m_level : m_vertical;
  m_plot->clearLiveSeries();
  m_plot->clearPinned();
  if (!fit.ok()) {
    m_moveNote->setText(tr("No fit for the %1 moves: nothing to draw the samples over.")
                            .arg(QString::fromUtf8(motion::to_string(m.axis).data())));
    m_plot->setData(widgets::ProfilePlotData{});
    return false;
  }
  // The move's start under the fitted limits (the fit's own estimate: free start, exact time
  // scaling, reference = the fitted limits), the plots' t = 0.
  const motion::CompareResult c = motion::compare_with_plan(m, inUse, fit.limits);
  const motion::PlanResult fitted = motion::plan_scurve({m.distance, 0.0, 0.0, fit.limits});
  const motion::PlanResult planned = motion::plan_scurve({m.distance, 0.0, 0.0, inUse});
  if (!c.ok() || !fitted.ok() || !planned.ok()) {
    m_moveNote->setText(tr("This move cannot be compared: %1")
                            .arg(QString::fromStdString(!c.ok() ? c.error.message
                                                                : (!fitted.ok() ? fitted.error.message : planned.error.message))));
    m_plot->setData(widgets::ProfilePlotData{});
    return false;
  }
  const double t0 = c.comparison.measured_start;
  m_selectedStart = t0;
  const double period = std::max(m.sample_period, 1e-3);
  const auto sampled = [period](const motion::ScurveProfile& p) {
    return p.sample(std::min(period / 4.0, p.duration / 4.0));
  };
  // A: the plan of the limits in use, pinned (grey dashed); B: the fitted S-curve.
  m_plot->setData(widgets::scurvePlotData(planned.profile, sampled(planned.profile)));
  m_plot->pinCurrent();
  m_plot->setData(widgets::scurvePlotData(fitted.profile, sampled(fitted.profile)));
  // The samples: position, and the mean speed of each sample interval at its middle.
  std::vector<QPointF> speed, position;
  speed.reserve(m.samples.size());
  position.reserve(m.samples.size());
  for (std::size_t i = 0; i < m.samples.size(); ++i) {
    const auto& s = m.samples[i];
    position.emplace_back(s.t - t0, s.s);
    if (i > 0) {
      const auto& p = m.samples[i - 1];
      if (s.t > p.t) speed.emplace_back(0.5 * (s.t + p.t) - t0, (s.s - p.s) / (s.t - p.t));
    }
  }
  m_plot->appendLiveSamples(widgets::ProfilePlotWidget::Quantity::Velocity, speed);
  m_plot->appendLiveSamples(widgets::ProfilePlotWidget::Quantity::Position, position);
  m_plot->resetZoom();
  m_moveNote->setText(tr("Samples (points: mean speed of each %1 ms interval, position) over the fitted S-curve "
                         "(solid, T = %2 s) and the plan of the limits in use (dashed, T = %3 s); executed - planned "
                         "%4 ms, RMS residual %5 mm.")
                          .arg(1e3 * m.sample_period, 0, 'f', 0)
                          .arg(fitted.profile.duration, 0, 'f', 4)
                          .arg(planned.profile.duration, 0, 'f', 4)
                          .arg(1e3 * c.comparison.duration_difference, 0, 'f', 1)
                          .arg(c.comparison.rms_residual, 0, 'g', 3));
  return true;
}

std::optional<motion::MotionLimits> LimitFitDialog::mergedLevel() const {
  if (!m_levelFit.ok()) return std::nullopt;
  return motion::merge_fitted_limits(m_level, m_levelFit).limits;
}

std::optional<motion::MotionLimits> LimitFitDialog::mergedVertical() const {
  if (!m_verticalFit.ok()) return std::nullopt;
  return motion::merge_fitted_limits(m_vertical, m_verticalFit).limits;
}

QString LimitFitDialog::summaryText() const { return m_summary->text(); }

void LimitFitDialog::fill() {
  const auto row = [&](int r, const QString& name, double inUse, const motion::LimitFitResult& fit,
                       const motion::FittedLimit& f, const char* unit) {
    const QString u = QString::fromUtf8(unit);
    m_table->setItem(r, 0, new QTableWidgetItem(name));
    m_table->setItem(r, 1, new QTableWidgetItem(QStringLiteral("%1 %2").arg(inUse, 0, 'g', 6).arg(u)));
    if (!fit.ok()) {
      for (int c = 2; c < 5; ++c) m_table->setItem(r, c, new QTableWidgetItem(QStringLiteral("–")));
      return;
    }
    const bool identified = f.identifiability == motion::Identifiability::Identified;
    m_table->setItem(r, 2, new QTableWidgetItem(identified ? QStringLiteral("%1 %2 (%3 %)")
                                                                 .arg(f.value, 0, 'g', 6)
                                                                 .arg(u)
                                                                 .arg(100.0 * (f.value / inUse - 1.0), 0, 'f', 2)
                                                           : QStringLiteral("≥ %1 %2").arg(f.lower_bound, 0, 'g', 6).arg(u)));
    m_table->setItem(r, 3, new QTableWidgetItem(identified ? QStringLiteral("%1").arg(f.standard_error, 0, 'g', 3)
                                                           : QStringLiteral("–")));
    m_table->setItem(r, 4, new QTableWidgetItem(identified ? tr("identified (%1 moves)").arg(f.moves_at_limit)
                                                           : tr("not reached: kept")));
  };
  row(0, tr("Level F"), m_level.max_velocity, m_levelFit, m_levelFit.velocity, "mm/s");
  row(1, tr("Level a_max"), m_level.max_acceleration, m_levelFit, m_levelFit.acceleration, "mm/s²");
  row(2, tr("Level J_max"), m_level.max_jerk, m_levelFit, m_levelFit.jerk, "mm/s³");
  row(3, tr("Vertical F"), m_vertical.max_velocity, m_verticalFit, m_verticalFit.velocity, "mm/s");
  row(4, tr("Vertical a_max"), m_vertical.max_acceleration, m_verticalFit, m_verticalFit.acceleration, "mm/s²");
  row(5, tr("Vertical J_max"), m_vertical.max_jerk, m_verticalFit, m_verticalFit.jerk, "mm/s³");
  if (m_levelFit.ok() && m_compared > 0)
    m_summary->setText(m_summary->text() +
                       tr("\n%1 level moves: executed minus planned duration %2 ms on average, %3 ms at most; "
                          "RMS residual %4 mm")
                           .arg(m_compared)
                           .arg(1000.0 * m_meanDifference, 0, 'f', 1)
                           .arg(1000.0 * m_maxDifference, 0, 'f', 1)
                           .arg(m_levelFit.rms_residual, 0, 'g', 3));
  m_apply->setEnabled(m_levelFit.ok());
}

}  // namespace pickline::gui
