#pragma once
//! \file The comparison study (every set, place point and workpiece of the layout; proposed, ni,
//! exhaustive) on a worker thread: start() returns at once, progress() reports each solved set,
//! cancel() stops after the set being solved, finished() delivers the report. A run may add one
//! more set: the parameters panel's current values ("panel").

#include <QObject>
#include <QString>
#include <atomic>
#include <memory>
#include <optional>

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
  //! The layout of the last started run (the resource's sets plus the panel's set, if any); the
  //! resource's layout before the first run.
  [[nodiscard]] const pick::ComparisonLayout& layout() const { return m_runLayout; }
  //! The resource's layout (the presets come from it).
  [[nodiscard]] const pick::ComparisonLayout& baseLayout() const { return m_layout; }
  //! Why the layout could not be loaded (empty when it was).
  [[nodiscard]] const QString& layoutError() const { return m_layoutError; }
  //! Cases x methods of the resource's layout.
  [[nodiscard]] std::size_t caseCount() const;

  //! Starts the study, with `extra` appended to the layout's sets; false when it runs already or
  //! there is no layout.
  bool start(const std::optional<pick::ComparisonSet>& extra = std::nullopt);
  //! Asks a running study to stop after the current set; finished() still comes (with the sets
  //! solved so far, wasCancelled() true).
  void cancel();
  [[nodiscard]] bool isRunning() const { return m_running; }
  [[nodiscard]] bool wasCancelled() const { return m_cancelled; }
  //! The last finished report.
  [[nodiscard]] const pick::ComparisonReport& report() const { return m_report; }

 signals:
  void progress(int setsDone, int setsTotal);
  void finished(const pick::ComparisonReport& report);

 private:
  pick::ComparisonLayout m_layout;
  pick::ComparisonLayout m_runLayout;
  bool m_hasLayout{false};
  QString m_layoutError;
  bool m_running{false};
  bool m_cancelled{false};
  std::shared_ptr<std::atomic<bool>> m_cancelFlag;
  pick::ComparisonReport m_report;
  QFutureWatcher<pick::ComparisonReport>* m_watcher{nullptr};
};

}  // namespace pickline::gui
