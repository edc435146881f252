#pragma once
//! \file The pick predictions side by side: one row per method (T, T_total, wait, pick point,
//! part, interval, iterations), the selected method in bold, the reason when there is no pick.

#include <QTableWidget>
#include <vector>

#include "pickline/pick/prediction.hpp"

namespace pickline::widgets {

class PredictionTable : public QTableWidget {
  Q_OBJECT
 public:
  explicit PredictionTable(QWidget* parent = nullptr);

  //! Shows `predictions` in their order; `selected` is drawn bold.
  void setPredictions(const std::vector<pick::PredictionResult>& predictions, pick::Method selected);
};

}  // namespace pickline::widgets
