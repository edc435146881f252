#include "pickline/widgets/PredictionTable.h"

#include <QHeaderView>

namespace pickline::widgets {

namespace {

QString latin1(std::string_view s) { return QString::fromLatin1(s.data(), static_cast<qsizetype>(s.size())); }

}  // namespace

PredictionTable::PredictionTable(QWidget* parent) : QTableWidget(3, 8, parent) {
  setHorizontalHeaderLabels({tr("Method"), tr("T [s]"), tr("T_total [s]"), tr("wait [s]"),
                             tr("pick x, y [mm]"), tr("part"), tr("interval"), tr("iter.")});
  verticalHeader()->hide();
  setEditTriggers(QAbstractItemView::NoEditTriggers);
  setSelectionMode(QAbstractItemView::NoSelection);
  horizontalHeader()->setStretchLastSection(false);
  const int row = fontMetrics().height() + 6;
  verticalHeader()->setDefaultSectionSize(row);
  setMinimumHeight(4 * row + 8);
  setMaximumHeight(5 * row + 12);
}

void PredictionTable::setPredictions(const std::vector<pick::PredictionResult>& preds,
                                     pick::Method selected) {
  setRowCount(static_cast<int>(preds.size()));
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
  }
  resizeColumnsToContents();
}

}  // namespace pickline::widgets
