#pragma once
//! \file The comparison study (every set, place point and workpiece of the layout; proposed, ni,
//! exhaustive) on a worker thread: start() returns at once, finished() delivers the report.

#include <QObject>
#include <QString>

#include "pickline/pick/comparison_study.hpp"

template <typename T>
class QFutureWatcher;

namespace pickline::gui {

class ComparisonRunner : public QObject {
  Q_OBJECT
 public:
  //! Loads the layout compiled into the resources (resources/comparison_layout.json).
  explicit ComparisonRunner(QObject* parent = nullptr);
  ~ComparisonRunner() override;

  [[nodiscard]] bool hasLayout() const { return m_hasLayout; }
  [[nodiscard]] const pick::ComparisonLayout& layout() const { return m_layout; }
  //! Why the layout could not be loaded (empty when it was).
  [[nodiscard]] const QString& layoutError() const { return m_layoutError; }
  //! Cases x methods the study solves.
  [[nodiscard]] std::size_t caseCount() const;

  //! Starts the study; false when it runs already or there is no layout.
  bool start();
  [[nodiscard]] bool isRunning() const { return m_running; }
  //! The last finished report.
  [[nodiscard]] const pick::ComparisonReport& report() const { return m_report; }

 signals:
  void finished(const pick::ComparisonReport& report);

 private:
  pick::ComparisonLayout m_layout;
  bool m_hasLayout{false};
  QString m_layoutError;
  bool m_running{false};
  pick::ComparisonReport m_report;
  QFutureWatcher<pick::ComparisonReport>* m_watcher{nullptr};
};

}  // namespace pickline::gui
