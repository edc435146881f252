#pragma once
//! \file The seven segments of the plotted move(s) as a table: duration, and j, a, v, s at the
//! start and the end of each segment (segmentRows()). Absent segments (duration 0) are greyed.

#include <QTableWidget>

#include "pickline/widgets/ProfilePlotData.h"

namespace pickline::widgets {

class SegmentTable : public QTableWidget {
  Q_OBJECT
 public:
  explicit SegmentTable(QWidget* parent = nullptr);

  //! Shows the segments of `data`'s moves (a "move" column only in door-path mode).
  void setData(const ProfilePlotData& data);
  //! The rows shown.
  [[nodiscard]] const std::vector<SegmentRow>& rows() const { return m_rows; }
  //! The table as CSV (header + one line per segment, values in the core's units).
  [[nodiscard]] QString toCsv() const;

 private:
  std::vector<SegmentRow> m_rows;
};

}  // namespace pickline::widgets
