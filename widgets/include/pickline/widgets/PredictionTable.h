#pragma once
//! \file The pick predictions side by side: one row per method (T, T_total, wait, pick point,
//! part, interval, iterations), the selected method in bold, the reason when there is no pick.

#include <QTableWidget>
#include <QStringList>
#include <string>
#include <vector>

#include "pickline/pick/prediction.hpp"

namespace pickline::widgets {

class PredictionTable : public QTableWidget {
  Q_OBJECT
 public:
  explicit PredictionTable(QWidget* parent = nullptr);

  //! Shows `predictions` in their order; `selected` is drawn bold. `problems` (why the selected
  //! pick cannot be executed: D off the belt, a level move through the base column, a joint
  //! limit) follow as red rows; the selected row's T is then marked "not executable".
  void setPredictions(const std::vector<pick::PredictionResult>& predictions, pick::Method selected,
                      const std::vector<std::string>& problems = {});
  //! The text of the problem rows shown.
  [[nodiscard]] QStringList problemTexts() const;
  //! Marks the table as showing the last valid state while an input is invalid (greyed, tooltip).
  void setStale(const QString& reason);

 private:
  QStringList m_problems;
};

}  // namespace pickline::widgets
