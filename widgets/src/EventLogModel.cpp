#include "pickline/widgets/EventLogModel.h"

namespace pickline::widgets {

namespace {
const std::vector<sim::WorkpieceEvent> kEmpty;
}

EventLogModel::EventLogModel(QObject* parent) : QAbstractTableModel(parent) {}

void EventLogModel::setEvents(std::shared_ptr<const std::vector<sim::WorkpieceEvent>> events) {
  beginResetModel();
  m_events = std::move(events);
  endResetModel();
}

const std::vector<sim::WorkpieceEvent>& EventLogModel::events() const { return m_events ? *m_events : kEmpty; }

int EventLogModel::rowCount(const QModelIndex& parent) const {
  return parent.isValid() ? 0 : static_cast<int>(events().size());
}

int EventLogModel::columnCount(const QModelIndex& parent) const { return parent.isValid() ? 0 : ColumnCount; }

QVariant EventLogModel::headerData(int section, Qt::Orientation o, int role) const {
  if (role != Qt::DisplayRole) return {};
  if (o == Qt::Vertical) return section;
  switch (section) {
    case Id: return tr("id");
    case Kind: return tr("kind");
    case Arrival: return tr("arrival [s]");
    case Detected: return tr("detected");
    case Outcome: return tr("outcome");
    case Cause: return tr("miss cause");
    case Decision: return tr("decision [s]");
    case PickTime: return tr("pick [s]");
    case PickX: return tr("pick x [mm]");
    case PickY: return tr("pick y [mm]");
    case Wait: return tr("wait [s]");
    case Cycle: return tr("cycle [s]");
    case Place: return tr("place point");
    default: return {};
  }
}

QVariant EventLogModel::data(const QModelIndex& index, int role) const {
  if (!index.isValid() || index.row() >= rowCount()) return {};
  const auto& e = events()[static_cast<std::size_t>(index.row())];
  const bool picked = e.outcome == sim::Outcome::Picked;
  if (role == Qt::TextAlignmentRole)
    return index.column() == Kind || index.column() == Outcome || index.column() == Cause
               ? QVariant(Qt::AlignLeft | Qt::AlignVCenter)
               : QVariant(Qt::AlignRight | Qt::AlignVCenter);
  if (role != Qt::DisplayRole) return {};
  const auto f3 = [](double v) { return QString::number(v, 'f', 3); };
  const auto f1 = [](double v) { return QString::number(v, 'f', 1); };
  switch (index.column()) {
    case Id: return static_cast<qulonglong>(e.id);
    case Kind: return QString::fromStdString(std::string(sim::shape_of(e.kind).name));
    case Arrival: return f3(e.arrival_time);
    case Detected: return e.detected ? tr("yes") : tr("no");
    case Outcome: return picked ? tr("picked") : tr("missed");
    case Cause: return picked ? QString() : QString::fromStdString(std::string(sim::to_string(e.cause)));
    case Decision: return f3(e.decision_time);
    case PickTime: return picked ? f3(e.pick_time) : QString();
    case PickX: return picked ? f1(e.pick_x) : QString();
    case PickY: return picked ? f1(e.pick_y) : QString();
    case Wait: return picked ? f3(e.wait_time) : QString();
    case Cycle: return picked ? f3(e.cycle_time) : QString();
    case Place: return picked ? QVariant(e.place_index) : QVariant();
    default: return {};
  }
}

}  // namespace pickline::widgets
