// The history browser's lazy pick table (HistoryPickModel.h): ids from one query, rows in pages.
#include "HistoryPickModel.h"

#include <QBrush>
#include <QColor>
#include <QDateTime>

#include <algorithm>
#include <cmath>

namespace pickline::gui {

using history::PickColumn;
using history::PickRow;

HistoryPickModel::HistoryPickModel(QObject* parent) : QAbstractTableModel(parent) {}

void HistoryPickModel::setDatabase(const history::HistoryDatabase* db) {
  m_db = db;
  refreshShiftNames();
  runQuery();
}

void HistoryPickModel::refreshShiftNames() {
  m_shiftNames.clear();
  if (!m_db || !m_db->isOpen()) return;
  for (const history::ShiftRow& s : m_db->shifts()) m_shiftNames.insert(s.id, s.name);
}

void HistoryPickModel::setQuery(const std::optional<history::PickQuery>& query) {
  m_query = query;
  runQuery();
}

void HistoryPickModel::sort(int column, Qt::SortOrder order) {
  if (column < 0 || column >= history::kPickColumnCount) return;
  m_order.column = static_cast<PickColumn>(column);
  m_order.descending = order == Qt::DescendingOrder;
  runQuery();
}

void HistoryPickModel::runQuery() {
  beginResetModel();
  m_ids.clear();
  m_pages.clear();
  m_pageAge.clear();
  m_rowsRead = 0;
  QElapsedTimer timer;
  timer.start();
  if (m_db && m_db->isOpen() && m_query) m_ids = m_db->pickIds(*m_query, m_order);
  m_lastQueryMs = static_cast<double>(timer.nsecsElapsed()) * 1e-6;
  endResetModel();
  emit queryFinished(static_cast<int>(m_ids.size()), m_lastQueryMs);
}

int HistoryPickModel::rowCount(const QModelIndex& parent) const {
  return parent.isValid() ? 0 : static_cast<int>(m_ids.size());
}

int HistoryPickModel::columnCount(const QModelIndex& parent) const {
  return parent.isValid() ? 0 : history::kPickColumnCount;
}

const QVector<PickRow>& HistoryPickModel::page(int index) const {
  if (auto it = m_pages.find(index); it != m_pages.end()) return it.value();
  const qsizetype first = static_cast<qsizetype>(index) * kPageRows;
  const qsizetype n = std::min<qsizetype>(kPageRows, m_ids.size() - first);
  QVector<PickRow> rows = m_db->picksByIds(m_ids.mid(first, n));
  m_rowsRead += rows.size();
  if (m_pages.size() >= kMaxPages && !m_pageAge.isEmpty()) m_pages.remove(m_pageAge.takeFirst());
  m_pageAge.push_back(index);
  return m_pages.insert(index, std::move(rows)).value();
}

qint64 HistoryPickModel::rowIdAt(int row) const {
  return row >= 0 && row < m_ids.size() ? m_ids[row] : 0;
}

PickRow HistoryPickModel::pickAt(int row) const {
  if (row < 0 || row >= m_ids.size() || !m_db) return {};
  const auto& p = page(row / kPageRows);
  const int k = row % kPageRows;
  return k < p.size() ? p[k] : PickRow{};
}

QString HistoryPickModel::columnTitle(PickColumn column) {
  switch (column) {
    case PickColumn::RunId: return tr("Run");
    case PickColumn::Shift: return tr("Shift");
    case PickColumn::Epoch: return tr("Epoch");
    case PickColumn::WorkpieceId: return tr("Workpiece");
    case PickColumn::Kind: return tr("Kind");
    case PickColumn::Detected: return tr("Detected");
    case PickColumn::DecidedUtc: return tr("Decided (local time)");
    case PickColumn::DetectionTime: return tr("Detection [s]");
    case PickColumn::DetectionX: return tr("Detection x [mm]");
    case PickColumn::DetectionY: return tr("Detection y [mm]");
    case PickColumn::PredictedPickTime: return tr("Predicted pick [s]");
    case PickColumn::PredictedX: return tr("Predicted x [mm]");
    case PickColumn::PredictedY: return tr("Predicted y [mm]");
    case PickColumn::ExecutedPickTime: return tr("Executed pick [s]");
    case PickColumn::ToolX: return tr("Tool x [mm]");
    case PickColumn::ToolY: return tr("Tool y [mm]");
    case PickColumn::TimingErrorMs: return tr("Timing error [ms]");
    case PickColumn::PositionErrorMm: return tr("Position error [mm]");
    case PickColumn::Outcome: return tr("Outcome");
    case PickColumn::Cause: return tr("Cause");
    case PickColumn::Message: return tr("Message");
  }
  return {};
}

QVariant HistoryPickModel::headerData(int section, Qt::Orientation orientation, int role) const {
  if (orientation == Qt::Vertical) return role == Qt::DisplayRole ? QVariant(section + 1) : QVariant();
  if (section < 0 || section >= history::kPickColumnCount) return {};
  if (role == Qt::DisplayRole) return columnTitle(static_cast<PickColumn>(section));
  if (role == Qt::ToolTipRole) return tr("CSV column: %1").arg(history::pickCsvHeader().value(section));
  return {};
}

namespace {

QVariant raw(const PickRow& p, PickColumn c, const QString& shift) {
  const QVariant none;
  switch (c) {
    case PickColumn::RunId: return p.runId;
    case PickColumn::Shift: return shift;
    case PickColumn::Epoch: return p.epoch;
    case PickColumn::WorkpieceId: return static_cast<qulonglong>(p.workpieceId);
    case PickColumn::Kind: return p.kind;
    case PickColumn::Detected: return p.detected;
    case PickColumn::DecidedUtc: return p.decidedUtc;
    case PickColumn::DetectionTime: return p.detected ? QVariant(p.detectionTime) : none;
    case PickColumn::DetectionX: return p.detected ? QVariant(p.detectionX) : none;
    case PickColumn::DetectionY: return p.detected ? QVariant(p.detectionY) : none;
    case PickColumn::PredictedPickTime: return p.committed ? QVariant(p.predictedPickTime) : none;
    case PickColumn::PredictedX: return p.committed ? QVariant(p.predictedX) : none;
    case PickColumn::PredictedY: return p.committed ? QVariant(p.predictedY) : none;
    case PickColumn::ExecutedPickTime: return p.measured ? QVariant(p.executedPickTime) : none;
    case PickColumn::ToolX: return p.measured ? QVariant(p.toolX) : none;
    case PickColumn::ToolY: return p.measured ? QVariant(p.toolY) : none;
    case PickColumn::TimingErrorMs: return p.measured ? QVariant(p.timingErrorMs) : none;
    case PickColumn::PositionErrorMm: return p.measured ? QVariant(p.positionErrorMm) : none;
    case PickColumn::Outcome: return p.outcome;
    case PickColumn::Cause: return p.cause;
    case PickColumn::Message: return p.message;
  }
  return none;
}

bool isNumeric(PickColumn c) {
  return c != PickColumn::Shift && c != PickColumn::Kind && c != PickColumn::Detected && c != PickColumn::DecidedUtc &&
         c != PickColumn::Outcome && c != PickColumn::Cause && c != PickColumn::Message;
}

}  // namespace

QVariant HistoryPickModel::data(const QModelIndex& index, int role) const {
  if (!index.isValid() || index.row() >= m_ids.size() || index.column() >= history::kPickColumnCount) return {};
  if (role != Qt::DisplayRole && role != RawRole && role != Qt::ToolTipRole && role != Qt::TextAlignmentRole &&
      role != Qt::ForegroundRole)
    return {};
  const auto c = static_cast<PickColumn>(index.column());
  if (role == Qt::TextAlignmentRole)
    return isNumeric(c) ? QVariant(Qt::AlignRight | Qt::AlignVCenter) : QVariant(Qt::AlignLeft | Qt::AlignVCenter);
  const PickRow p = pickAt(index.row());
  if (role == Qt::ForegroundRole) {
    if (c != PickColumn::Outcome && c != PickColumn::Cause) return {};
    if (p.outcome == QLatin1String("missed")) return QBrush(QColor(0xb0, 0x20, 0x20));
    if (p.outcome == QLatin1String("unfinished")) return QBrush(QColor(0xa0, 0x60, 0x00));
    return {};
  }
  const QVariant v = raw(p, c, m_shiftNames.value(p.shiftId));
  if (role == RawRole) return v;
  if (role == Qt::ToolTipRole) {
    if (c == PickColumn::DecidedUtc) return history::isoUtc(p.decidedUtc);
    if (c == PickColumn::Message && !p.message.isEmpty()) return p.message;
    return {};
  }
  if (!v.isValid()) return QString();
  switch (c) {
    case PickColumn::Kind: return p.detected ? p.kind : tr("(id gap)");
    case PickColumn::Detected: return p.detected ? tr("yes") : tr("no");
    case PickColumn::DecidedUtc:
      return QDateTime::fromMSecsSinceEpoch(std::llround(p.decidedUtc * 1000.0)).toLocalTime().toString(
          QStringLiteral("yyyy-MM-dd HH:mm:ss.zzz"));
    case PickColumn::DetectionTime:
    case PickColumn::PredictedPickTime:
    case PickColumn::ExecutedPickTime: return QString::number(v.toDouble(), 'f', 3);
    case PickColumn::DetectionX:
    case PickColumn::DetectionY:
    case PickColumn::PredictedX:
    case PickColumn::PredictedY:
    case PickColumn::ToolX:
    case PickColumn::ToolY:
    case PickColumn::TimingErrorMs:
    case PickColumn::PositionErrorMm: return QString::number(v.toDouble(), 'f', 2);
    default: return v.toString();
  }
}

}  // namespace pickline::gui
