// The limit-fit dialog (docs/limit-fit.md, docs/gui.md): shows what the core fitted.
#include "LimitFitDialog.h"

#include <QApplication>
#include <QDialogButtonBox>
#include <QHeaderView>
#include <QLabel>
#include <QPushButton>
#include <QTableWidget>
#include <QVBoxLayout>
#include <algorithm>

#include "pickline/record/feedback_samples.hpp"
#include "pickline/record/recording.hpp"

namespace pickline::gui {

LimitFitDialog::LimitFitDialog(const motion::MotionLimits& level, const motion::MotionLimits& vertical, QWidget* parent)
    : QDialog(parent), m_level(level), m_vertical(vertical) {
  setWindowTitle(tr("Identify limits from recording"));
  setObjectName(QStringLiteral("limitFitDialog"));
  auto* layout = new QVBoxLayout(this);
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
  auto* buttons = new QDialogButtonBox(QDialogButtonBox::Close, this);
  m_apply = buttons->addButton(tr("&Apply to cell"), QDialogButtonBox::ApplyRole);
  m_apply->setObjectName(QStringLiteral("limitFitApply"));
  m_apply->setEnabled(false);
  layout->addWidget(buttons);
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
  return read && fb.status == record::FeedbackStatus::Ok && m_levelFit.ok();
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
