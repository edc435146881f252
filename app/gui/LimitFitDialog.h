#pragma once
//! \file Tools > "Identify limits from recording…" (issue 10, section 4; docs/limit-fit.md): the
//! controller's effective F, a_max, J_max fitted to a `run --record` recording's feedback, shown
//! against the cell's, with "Apply to cell" for the identified ones. The fit is the core's
//! (motion/limit_fit.hpp, record/feedback_samples.hpp); the dialog only shows it. For a move
//! selected in the list the profile plots show the fitted S-curve (solid), the plan of the limits
//! in use (pinned, grey dashed) and the measured speed and position of the samples over them.
#include <QDialog>
#include <optional>
#include <vector>

#include "pickline/motion/limit_fit.hpp"

class QComboBox;
class QLabel;
class QPushButton;
class QTableWidget;

namespace pickline::widgets {
class ProfilePlotWidget;
}

namespace pickline::gui {

class LimitFitDialog : public QDialog {
  Q_OBJECT
 public:
  //! `level` / `vertical`: the limits in use (the plan's), shown next to the fit.
  LimitFitDialog(const motion::MotionLimits& level, const motion::MotionLimits& vertical, QWidget* parent = nullptr);

  //! Reads and fits `path`; false (with the reason shown in the dialog) when it cannot.
  bool loadRecording(const QString& path);

  //! The fitted limits merged into the ones in use (identified ones replaced), when a level fit exists.
  [[nodiscard]] std::optional<motion::MotionLimits> mergedLevel() const;
  [[nodiscard]] std::optional<motion::MotionLimits> mergedVertical() const;
  [[nodiscard]] QString summaryText() const;

  //! The moves found in the recording (level ones first), the one shown, and the plots.
  [[nodiscard]] int moveCount() const { return static_cast<int>(m_moves.size()); }
  [[nodiscard]] const std::vector<motion::MeasuredMove>& moves() const { return m_moves; }
  //! Shows move `index` over its fitted S-curve (false when it has none: no fit for its axis).
  bool selectMove(int index);
  [[nodiscard]] int selectedMove() const { return m_selected; }
  //! Fitted start of the selected move (the plots' t = 0) [s, controller clock].
  [[nodiscard]] double selectedStart() const { return m_selectedStart; }
  [[nodiscard]] widgets::ProfilePlotWidget* plot() const { return m_plot; }

 signals:
  //! "Apply to cell" was pressed: the merged level limits and, when fitted, the vertical ones.
  void applyRequested(const motion::MotionLimits& level, const std::optional<motion::MotionLimits>& vertical);

 private:
  void fill();
  void fillMoves();

  motion::MotionLimits m_level;
  motion::MotionLimits m_vertical;
  motion::LimitFitResult m_levelFit;
  motion::LimitFitResult m_verticalFit;
  double m_meanDifference{0.0};
  double m_maxDifference{0.0};
  std::size_t m_compared{0};
  QLabel* m_summary{nullptr};
  QTableWidget* m_table{nullptr};
  QPushButton* m_apply{nullptr};
  std::vector<motion::MeasuredMove> m_moves;
  int m_selected{-1};
  double m_selectedStart{0.0};
  QComboBox* m_moveBox{nullptr};
  QLabel* m_moveNote{nullptr};
  widgets::ProfilePlotWidget* m_plot{nullptr};
};

}  // namespace pickline::gui
