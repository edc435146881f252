#include "pickline/widgets/SegmentTable.h"

#include <QHeaderView>

#include <cmath>

namespace pickline::widgets {

namespace {

QString number(double v, int decimals) {
  if (std::abs(v) < 0.5 * std::pow(10.0, -decimals)) v = 0.0;  // no "-0.0"
  return QString::number(v, 'f', decimals);
}

}  // namespace

SegmentTable::SegmentTable(QWidget* parent) : QTableWidget(0, 12, parent) {
  setHorizontalHeaderLabels({tr("move"), tr("segment"), tr("start [s]"), tr("duration [ms]"), tr("j start [mm/s³]"),
                             tr("j end [mm/s³]"), tr("a start [mm/s²]"), tr("a end [mm/s²]"), tr("v start [mm/s]"),
                             tr("v end [mm/s]"), tr("s start [mm]"), tr("s end [mm]")});
  horizontalHeaderItem(1)->setToolTip(tr("t1..t7: jerk up, constant a, jerk down, cruise, jerk down, constant a, jerk up"));
  verticalHeader()->hide();
  setEditTriggers(QAbstractItemView::NoEditTriggers);
  setSelectionBehavior(QAbstractItemView::SelectRows);
  setAlternatingRowColors(true);
  verticalHeader()->setDefaultSectionSize(fontMetrics().height() + 6);
  horizontalHeader()->setStretchLastSection(true);
}

void SegmentTable::setData(const ProfilePlotData& data) {
  m_rows = segmentRows(data);
  setRowCount(static_cast<int>(m_rows.size()));
  setColumnHidden(0, data.moves.size() <= 1);
  for (int r = 0; r < static_cast<int>(m_rows.size()); ++r) {
    const auto& row = m_rows[static_cast<std::size_t>(r)];
    const QStringList cells{QString::fromStdString(row.move),
                            QStringLiteral("t%1").arg(row.segment),
                            number(row.t_start, 4),
                            number(row.duration * 1000.0, 2),
                            number(row.start.j, 0),
                            number(row.end.j, 0),
                            number(row.start.a, 1),
                            number(row.end.a, 1),
                            number(row.start.v, 2),
                            number(row.end.v, 2),
                            number(row.start.s, 3),
                            number(row.end.s, 3)};
    const bool absent = !(row.duration > 0.0);
    for (int c = 0; c < cells.size(); ++c) {
      auto* it = item(r, c);
      if (!it) {
        it = new QTableWidgetItem;
        it->setTextAlignment(c < 2 ? (Qt::AlignLeft | Qt::AlignVCenter) : (Qt::AlignRight | Qt::AlignVCenter));
        setItem(r, c, it);
      }
      if (it->text() != cells[c]) it->setText(cells[c]);
      it->setForeground(absent ? QColor(0xa0, 0xa0, 0xa0) : palette().color(QPalette::Text));
      it->setToolTip(absent ? tr("absent: this segment has zero length for these limits") : QString());
    }
  }
  resizeColumnsToContents();
}

QString SegmentTable::toCsv() const {
  QString out = QStringLiteral(
      "move,segment,t_start_s,duration_s,j_start_mm_s3,j_end_mm_s3,a_start_mm_s2,a_end_mm_s2,v_start_mm_s,v_end_mm_s,"
      "s_start_mm,s_end_mm\n");
  for (const auto& r : m_rows)
    out += QStringLiteral("%1,t%2,%3,%4,%5,%6,%7,%8,%9,%10,%11,%12\n")
               .arg(QString::fromStdString(r.move))
               .arg(r.segment)
               .arg(r.t_start, 0, 'g', 12)
               .arg(r.duration, 0, 'g', 12)
               .arg(r.start.j, 0, 'g', 12)
               .arg(r.end.j, 0, 'g', 12)
               .arg(r.start.a, 0, 'g', 12)
               .arg(r.end.a, 0, 'g', 12)
               .arg(r.start.v, 0, 'g', 12)
               .arg(r.end.v, 0, 'g', 12)
               .arg(r.start.s, 0, 'g', 12)
               .arg(r.end.s, 0, 'g', 12);
  return out;
}

}  // namespace pickline::widgets
