#pragma once
//! \file The comparison study view: the picking time per case for proposed, ni and the optimum
//! (the paper's Figure 11) for one parameter set, and a table in the shape of Table 2 for all
//! sets. It shows a pick::ComparisonReport computed by the app layer.

#include "pickline/pick/comparison_study.hpp"

#include <QWidget>

#include <memory>

class QTableWidget;

namespace pickline::widgets {

class ComparisonView : public QWidget {
  Q_OBJECT
 public:
  //! What the chart plots per case.
  enum class TimeMeasure { MotionTime = 0, PickTime = 1 };

  explicit ComparisonView(QWidget* parent = nullptr);
  ~ComparisonView() override;

  //! Shows a report of `layout` (the sets' names come from it).
  void setReport(const pick::ComparisonLayout& layout, const pick::ComparisonReport& report);
  [[nodiscard]] const pick::ComparisonReport& report() const;
  [[nodiscard]] bool hasReport() const;

  //! Parameter set shown in the chart (index into layout.sets).
  void setCurrentSet(int index);
  [[nodiscard]] int currentSet() const;
  void setTimeMeasure(TimeMeasure measure);

  //! "Running…" state while the app computes the study off the GUI thread: the chart is
  //! cleared and titled with the progress, a progress bar and Cancel are shown.
  void setBusy(bool busy, const QString& text = {});
  //! Progress of a running study: `done` of `total` parameter sets solved.
  void setProgress(int done, int total);
  [[nodiscard]] bool isBusy() const;
  [[nodiscard]] QString chartTitle() const;

  //! "case 12: E = place point 2 (x, y) mm, D = workpiece 3 (x, y) mm" for case_index 11.
  [[nodiscard]] QString caseText(std::size_t caseIndex) const;
  //! The tooltip the chart shows over one method's point of a case (empty if no such point).
  [[nodiscard]] QString pointText(pick::Method method, std::size_t caseIndex) const;
  //! The case table as CSV: one line per set, case and method (place point, workpiece, E, D,
  //! reachable, T_total, T, wait, solve time), the study's raw results.
  [[nodiscard]] QString casesCsv() const;
  //! The summary table as CSV (the columns shown).
  [[nodiscard]] QString tableCsv() const;
  //! A message instead of the chart (e.g. the layout file could not be read).
  void setMessage(const QString& text);

  //! Points (case number 1.., time [s]) of one method's series in the chart (drawn as markers
  //! side by side: proposed left of the case, ni on it, the optimum right, so equal values stay
  //! visible; no lines, the cases are not a sequence).
  [[nodiscard]] QList<QPointF> seriesPoints(pick::Method method) const;
  [[nodiscard]] QTableWidget* table() const;
  //! Saves the chart as PNG or SVG by the file's suffix.
  bool exportChart(const QString& fileName);

 signals:
  void runRequested();
  void cancelRequested();
  void currentSetChanged(int index);

 private:
  struct Private;
  std::unique_ptr<Private> d;
};

}  // namespace pickline::widgets
