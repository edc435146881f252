#pragma once
//! \file The line simulation's event log as a table model (one row per workpiece), over a shared,
//! immutable vector of sim::WorkpieceEvent (a 100,000-piece log is not copied into items).

#include <QAbstractTableModel>
#include <memory>
#include <vector>

#include "pickline/sim/line_simulation.hpp"

namespace pickline::widgets {

class EventLogModel : public QAbstractTableModel {
  Q_OBJECT
 public:
  enum Column { Id, Kind, Arrival, Detected, Outcome, Cause, Decision, PickTime, PickX, PickY, Wait, Cycle, Place, ColumnCount };

  explicit EventLogModel(QObject* parent = nullptr);
  void setEvents(std::shared_ptr<const std::vector<sim::WorkpieceEvent>> events);
  [[nodiscard]] const std::vector<sim::WorkpieceEvent>& events() const;

  [[nodiscard]] int rowCount(const QModelIndex& parent = {}) const override;
  [[nodiscard]] int columnCount(const QModelIndex& parent = {}) const override;
  [[nodiscard]] QVariant data(const QModelIndex& index, int role = Qt::DisplayRole) const override;
  [[nodiscard]] QVariant headerData(int section, Qt::Orientation orientation, int role = Qt::DisplayRole) const override;

 private:
  std::shared_ptr<const std::vector<sim::WorkpieceEvent>> m_events;
};

}  // namespace pickline::widgets
