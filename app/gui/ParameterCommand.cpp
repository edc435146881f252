#include "ParameterCommand.h"

#include "WorkbenchModel.h"

#include <QDateTime>

namespace pickline::gui {

ParameterCommand::ParameterCommand(WorkbenchModel* model, const widgets::ParameterSet& before,
                                   const widgets::ParameterSet& after, const QString& text, int mergeKey)
    : m_model(model), m_before(before), m_after(after), m_mergeKey(mergeKey),
      m_lastEditMs(QDateTime::currentMSecsSinceEpoch()) {
  setText(text);
}

void ParameterCommand::undo() { m_model->setParameters(m_before); }
void ParameterCommand::redo() { m_model->setParameters(m_after); }

bool ParameterCommand::mergeWith(const QUndoCommand* other) {
  if (other->id() != id()) return false;
  const auto* o = static_cast<const ParameterCommand*>(other);
  if (o->m_lastEditMs - m_lastEditMs > kMergeWindowMs) return false;
  m_after = o->m_after;
  m_lastEditMs = o->m_lastEditMs;
  setText(o->text());
  if (m_after == m_before) setObsolete(true);
  return true;
}

}  // namespace pickline::gui
