#pragma once
//! \file The pick predictions side by side: one row per method (T, T_total, wait, pick point,
//! part, interval, iterations), the selected method in bold, the reason when there is no pick.

#include <QTableWidget>
#include <QStringList>
#include <optional>
#include <string>
#include <vector>

#include "pickline/pick/prediction.hpp"

namespace pickline::widgets {

//! The tracking pick beside the static one (computed by the app layer from core results; times
//! since now [s], points in the cell frame [mm]). The cycle is E -> pick -> back at E at rest.
struct TrackingFigures {
  bool planned{false};           //!< the tracking pick exists
  std::string reason;            //!< the core's status in words when not planned
  double meetTime{0.0};          //!< T_m: the tool is above the workpiece, moving with it [s]
  double gripStart{0.0};         //!< the gripper starts closing (the pick instant) [s]
  double followDuration{0.0};    //!< descent + grip + lift while following [s]
  double cycleTime{0.0};         //!< now -> back at E at rest with the workpiece [s]
  double wait{0.0};              //!< T_m - the earliest meet the limits allow (area entry, joints) [s]
  pick::Point2 meeting;          //!< M [mm]
  int candidates{0};             //!< meet times checked in joint space
  pick::PredictionResult staticPick;  //!< the selected method's static pick (cell frame)
  bool staticCycleValid{false};  //!< staticCycleTime was planned
  double staticCycleTime{0.0};   //!< static: T + grip dwell + place door path F -> E [s]
};

class PredictionTable : public QTableWidget {
  Q_OBJECT
 public:
  explicit PredictionTable(QWidget* parent = nullptr);

  //! Shows `predictions` in their order; `selected` is drawn bold. `problems` (why the selected
  //! pick cannot be executed: D off the belt, a level move through the base column, a joint
  //! limit) follow as red rows; the selected row's T is then marked "not executable".
  void setPredictions(const std::vector<pick::PredictionResult>& predictions, pick::Method selected,
                      const std::vector<std::string>& problems = {});
  //! Tracking mode: a row "tracking" (bold) and a row with the selected static pick for
  //! comparison, in the columns pick, grip at T, meet T_m, follow, cycle, x, y, wait, checks; the
  //! problems follow as red rows. The column titles change with the mode.
  void setTracking(const TrackingFigures& figures, const std::vector<std::string>& problems = {});
  //! True while the table shows the tracking mode's rows.
  [[nodiscard]] bool isTrackingMode() const { return m_tracking; }
  //! The text of the problem rows shown.
  [[nodiscard]] QStringList problemTexts() const;
  //! Marks the table as showing the last valid state while an input is invalid (greyed, tooltip).
  void setStale(const QString& reason);

 private:
  void setColumns(bool tracking);
  void setRow(int row, const QStringList& cells, bool bold);
  void setProblemRows(int first);
  QStringList m_problems;
  bool m_tracking{false};
};

}  // namespace pickline::widgets
