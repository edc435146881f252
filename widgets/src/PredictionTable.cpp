#include "pickline/widgets/PredictionTable.h"

#include <QHeaderView>
#include <algorithm>

namespace pickline::widgets {

namespace {

QString latin1(std::string_view s) { return QString::fromLatin1(s.data(), static_cast<qsizetype>(s.size())); }

}  // namespace

PredictionTable::PredictionTable(QWidget* parent) : QTableWidget(3, 8, parent) {
  setColumns(false);
  verticalHeader()->hide();
  setEditTriggers(QAbstractItemView::NoEditTriggers);
  setSelectionMode(QAbstractItemView::NoSelection);
  horizontalHeader()->setStretchLastSection(false);
  const int row = fontMetrics().height() + 6;
  verticalHeader()->setDefaultSectionSize(row);
  setMinimumHeight(4 * row + 8);
  setMaximumHeight(7 * row + 12);  // three methods and up to three problem rows
}

void PredictionTable::setColumns(bool tracking) {
  if (tracking) {
    setHorizontalHeaderLabels({tr("Pick"), tr("grip at T [s]"), tr("meet T_m [s]"), tr("follow [s]"),
                               tr("cycle E→E [s]"), tr("x, y [mm]"), tr("wait [s]"), tr("checks")});
    const QStringList tips{
        tr("tracking: meet the workpiece at its velocity, follow it for descent, grip and lift, leave back to E; "
           "static: the selected method's door path, for comparison"),
        tr("the gripper starts closing: tracking at the end of the descent while following, static at the arrival "
           "at F"),
        tr("T_m: the tool is above the workpiece, moving with it at v_c (tracking only)"),
        tr("descent + grip dwell + lift while moving with the workpiece (tracking only)"),
        tr("now → back at E at rest with the workpiece: tracking = its plan (leave to E) + the descent to E's "
           "height; static = T + grip dwell + the place door path F → E"),
        tr("tracking: the meeting point M; static: the pick point F (cell frame)"),
        tr("tracking: T_m − the earliest meet the limits allow (the area's entry or the joint limits move it "
           "later); static: the wait at F"),
        tr("tracking: meet times checked in joint space; static: solver iterations")};
    for (int c = 0; c < tips.size(); ++c) horizontalHeaderItem(c)->setToolTip(tips[c]);
    return;
  }
  setHorizontalHeaderLabels({tr("Method"), tr("T [s]"), tr("T_total [s]"), tr("wait [s]"),
                             tr("pick x, y [mm]"), tr("part"), tr("interval"), tr("iterations")});
  const QStringList tips{tr("proposed: the paper's interval method; ni: Newton-Raphson baseline; exhaustive: dense "
                            "scan (the optimum)"),
                         tr("T: time until the workpiece is picked = T_total + wait"),
                         tr("T_total = T_up + T_level + T_down: the robot's motion time"),
                         tr("wait: the robot is at the pick point early and waits for the workpiece (a pick at "
                            "the area's upstream edge)"),
                         tr("pick point F in the cell frame"),
                         tr("S-curve part of the level move: I (short, no full acceleration), II, III (cruise at F)"),
                         tr("index of the interval of D's path (between two critical points c1, c2, …)"),
                         tr("solver iterations: root-finder steps (proposed, ni) or function evaluations (exhaustive)")};
  for (int c = 0; c < tips.size(); ++c) horizontalHeaderItem(c)->setToolTip(tips[c]);
}

void PredictionTable::setPredictions(const std::vector<pick::PredictionResult>& preds, pick::Method selected,
                                     const std::vector<std::string>& problems) {
  if (m_tracking) {
    m_tracking = false;
    clearSpans();
    setColumns(false);
  }
  m_problems.clear();
  for (const auto& p : problems) m_problems << QString::fromStdString(p);
  setRowCount(static_cast<int>(preds.size() + problems.size()));
  for (int r = 0; r < static_cast<int>(preds.size()); ++r) {
    const auto& p = preds[static_cast<std::size_t>(r)];
    QStringList cells;
    cells << latin1(pick::to_string(p.method));
    if (p.reachable) {
      cells << QString::number(p.pick_time, 'f', 4) << QString::number(p.t_total, 'f', 4)
            << QString::number(p.wait_time, 'f', 4)
            << QStringLiteral("%1, %2").arg(p.pick_point.x, 0, 'f', 1).arg(p.pick_point.y, 0, 'f', 1)
            << latin1(motion::to_string(p.part)) << QString::number(p.interval)
            << QString::number(p.iterations);
    } else {
      cells << QString::fromStdString(std::string(p.reason())) << QString() << QString() << QString()
            << QString() << QString() << QString::number(p.iterations);
    }
    for (int c = 0; c < cells.size(); ++c) {
      auto* it = item(r, c);
      if (!it) {
        it = new QTableWidgetItem;
        setItem(r, c, it);
      }
      if (it->text() != cells[c]) it->setText(cells[c]);
      QFont f = it->font();
      if (f.bold() != (p.method == selected)) {
        f.setBold(p.method == selected);
        it->setFont(f);
      }
    }
    if (!p.reachable)
      setSpan(r, 1, 1, 6);
    else if (columnSpan(r, 1) > 1)
      setSpan(r, 1, 1, 1);
    if (p.method == selected && p.reachable && !problems.empty()) {
      item(r, 1)->setText(item(r, 1)->text() + tr("  (not executable)"));
      item(r, 1)->setForeground(QColor(0xa4, 0x00, 0x00));
    } else if (auto* it = item(r, 1)) {
      it->setForeground(palette().color(QPalette::Text));
    }
  }
  setProblemRows(static_cast<int>(preds.size()));
}

void PredictionTable::setRow(int r, const QStringList& cells, bool bold) {
  for (int c = 0; c < columnCount(); ++c) {
    auto* it = item(r, c);
    if (!it) {
      it = new QTableWidgetItem;
      setItem(r, c, it);
    }
    const QString text = c < cells.size() ? cells[c] : QString();
    if (it->text() != text) it->setText(text);
    it->setToolTip(QString());
    it->setForeground(palette().color(QPalette::Text));
    QFont f = it->font();
    if (f.bold() != bold) {
      f.setBold(bold);
      it->setFont(f);
    }
  }
  if (columnSpan(r, 1) > 1) setSpan(r, 1, 1, 1);
}

void PredictionTable::setTracking(const TrackingFigures& t, const std::vector<std::string>& problems) {
  if (!m_tracking) {
    m_tracking = true;
    clearSpans();
    setColumns(true);
  }
  m_problems.clear();
  for (const auto& p : problems) m_problems << QString::fromStdString(p);
  setRowCount(2 + static_cast<int>(problems.size()));
  const auto s = [](double v) { return QString::number(v, 'f', 4); };
  if (t.planned) {
    setRow(0,
           {tr("tracking"), s(t.gripStart), s(t.meetTime), s(t.followDuration), s(t.cycleTime),
            QStringLiteral("%1, %2").arg(t.meeting.x, 0, 'f', 1).arg(t.meeting.y, 0, 'f', 1), s(t.wait),
            QString::number(t.candidates)},
           true);
  } else {
    setRow(0, {tr("tracking"), QString::fromStdString(t.reason)}, true);
    setSpan(0, 1, 1, columnCount() - 1);
    item(0, 1)->setForeground(QColor(0xa4, 0x00, 0x00));
    item(0, 1)->setToolTip(QString::fromStdString(t.reason));
  }
  const auto& p = t.staticPick;
  const QString name = tr("static (%1)").arg(latin1(pick::to_string(p.method)));
  if (p.reachable) {
    setRow(1,
           {name, s(p.pick_time), QStringLiteral("—"), QStringLiteral("—"),
            t.staticCycleValid ? s(t.staticCycleTime) : tr("n/a"),
            QStringLiteral("%1, %2").arg(p.pick_point.x, 0, 'f', 1).arg(p.pick_point.y, 0, 'f', 1), s(p.wait_time),
            QString::number(p.iterations)},
           false);
  } else {
    setRow(1, {name, QString::fromStdString(std::string(p.reason()))}, false);
    setSpan(1, 1, 1, columnCount() - 1);
  }
  setProblemRows(2);
}

void PredictionTable::setProblemRows(int first) {
  for (int k = 0; k < m_problems.size(); ++k) {
    const int r = first + k;
    for (int c = 0; c < columnCount(); ++c) {
      if (!item(r, c)) setItem(r, c, new QTableWidgetItem);
      item(r, c)->setText(QString());
    }
    item(r, 0)->setText(tr("✗ infeasible"));
    item(r, 1)->setText(m_problems[k]);
    item(r, 1)->setToolTip(m_problems[k]);
    for (int c = 0; c < 2; ++c) item(r, c)->setForeground(QColor(0xa4, 0x00, 0x00));
    setSpan(r, 1, 1, columnCount() - 1);
  }
  resizeColumnsToContents();
  // The problem rows span the table: their text must not widen the first columns.
  if (!m_problems.isEmpty()) setColumnWidth(1, std::max(columnWidth(1), fontMetrics().horizontalAdvance(tr("T [s]")) + 60));
}

QStringList PredictionTable::problemTexts() const { return m_problems; }

void PredictionTable::setStale(const QString& reason) {
  setEnabled(reason.isEmpty());
  setToolTip(reason.isEmpty() ? QString() : tr("Stale: the last valid plan is shown. %1").arg(reason));
}

}  // namespace pickline::widgets
