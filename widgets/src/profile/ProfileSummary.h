#pragma once
// Internal to pickline_widgets: what the profile plots show besides the samples, derived from the
// planned moves: the summary line, the dashed boundary times with their labels, the limit lines.
#include <QList>
#include <QPointF>
#include <QString>
#include <QStringList>
#include <utility>
#include <vector>

#include "pickline/widgets/ProfilePlotData.h"

namespace pickline::widgets::profile {

//! Rich-text summary above the plots (S-curve: L, T, v_peak, part, R1..R3; door path:
//! T_total and each move).
[[nodiscard]] QString summaryHtml(const ProfilePlotData& data);

//! The parameters of every move in plain text, one line per move (the caption of an export).
[[nodiscard]] QString captionText(const ProfilePlotData& data);
//! End of the last move [s].
[[nodiscard]] double totalDuration(const ProfilePlotData& data);

//! Dashed lines and labels: S-curve mode: the inner segment ends, labels t1..t7 over the
//! non-empty segments; door-path mode: every segment end, labels up / level / down over the moves.
struct Boundaries {
  std::vector<double> times;                     //!< [s]
  QStringList labels;                            //!< one per span
  std::vector<std::pair<double, double>> spans;  //!< [s]
  double end{0.0};                               //!< end of the last move [s]
};
[[nodiscard]] Boundaries boundariesOf(const ProfilePlotData& data);

//! Limit lines of plot `quantity` (0 jerk .. 3 position), a step per move: upper, and lower for
//! the two-sided limits (jerk, acceleration).
[[nodiscard]] std::pair<QList<QPointF>, QList<QPointF>> limitLines(const ProfilePlotData& data, int quantity);

//! Every sample of plot `quantity` as (t, value); jerk with an extra point at each step so it is
//! drawn piecewise constant.
[[nodiscard]] QList<QPointF> samplePoints(const ProfilePlotData& data, int quantity);
//! The same for samples [begin, end) only, appended to `out` (a buffer reused between frames).
void appendSamplePoints(const std::vector<motion::ProfileState>& samples, int quantity, std::size_t begin,
                        std::size_t end, std::vector<QPointF>& out);

}  // namespace pickline::widgets::profile
