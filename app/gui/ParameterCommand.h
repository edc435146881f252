#pragma once
//! \file Undo/redo of parameter edits. Consecutive edits of one field within a short time (a
//! slider drag, spin-box arrows held down) merge into one step.

#include "pickline/widgets/ParameterSet.h"

#include <QElapsedTimer>
#include <QUndoCommand>

namespace pickline::gui {

class WorkbenchModel;

class ParameterCommand : public QUndoCommand {
 public:
  //! Edits closer than this merge when they change the same field [ms].
  static constexpr qint64 kMergeWindowMs = 800;

  ParameterCommand(WorkbenchModel* model, const widgets::ParameterSet& before, const widgets::ParameterSet& after,
                   const QString& text, int mergeKey);

  void undo() override;
  void redo() override;
  [[nodiscard]] int id() const override { return m_mergeKey >= 0 ? 1000 + m_mergeKey : -1; }
  bool mergeWith(const QUndoCommand* other) override;

 private:
  WorkbenchModel* m_model;
  widgets::ParameterSet m_before;
  widgets::ParameterSet m_after;
  int m_mergeKey;
  qint64 m_lastEditMs;
};

//! ParameterCommand::kMergeWindowMs, for tests that must not merge two edits.
[[nodiscard]] constexpr qint64 ParameterCommandMergeWindowMs() { return ParameterCommand::kMergeWindowMs; }

}  // namespace pickline::gui
