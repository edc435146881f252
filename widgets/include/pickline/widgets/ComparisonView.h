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

  //! "Running…" state while the app computes the study off the GUI thread.
  void setBusy(bool busy, const QString& text = {});
  //! A message instead of the chart (e.g. the layout file could not be read).
  void setMessage(const QString& text);

  //! Points (case number 1.., time [s]) of one method's series in the chart.
  [[nodiscard]] QList<QPointF> seriesPoints(pick::Method method) const;
  [[nodiscard]] QTableWidget* table() const;
  //! Saves the chart as PNG or SVG by the file's suffix.
  bool exportChart(const QString& fileName);

 signals:
  void runRequested();
  void currentSetChanged(int index);

 private:
  struct Private;
  std::unique_ptr<Private> d;
};

}  // namespace pickline::widgets
