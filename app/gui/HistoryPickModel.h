#pragma once
//! \file The pick table of the history browser (docs/history.md, "GUI"): a lazy table model over a
//! history file. A query keeps only the row ids of its picks (in the sort order, from SQLite);
//! rows are read in pages of kPageRows when the view asks for them, so a shift of 14,400 picks
//! costs one id query and the few pages on screen, never 14,400 rows in widgets.

#include <QAbstractTableModel>
#include <QElapsedTimer>
#include <QHash>
#include <QVector>

#include "History.h"

namespace pickline::gui {

class HistoryPickModel : public QAbstractTableModel {
  Q_OBJECT
 public:
  //! Rows read per page.
  static constexpr int kPageRows = 128;
  //! Pages kept in memory (older ones are dropped).
  static constexpr int kMaxPages = 32;
  //! The raw value of a cell (number, text; invalid for NULL) under this role.
  static constexpr int RawRole = Qt::UserRole + 1;

  explicit HistoryPickModel(QObject* parent = nullptr);

  //! The file the model reads (not owned; nullptr clears the model).
  void setDatabase(const history::HistoryDatabase* db);
  //! Runs `query` (ids in the current sort order); an empty optional shows no rows.
  void setQuery(const std::optional<history::PickQuery>& query);
  [[nodiscard]] const std::optional<history::PickQuery>& query() const { return m_query; }
  //! Reads the shift names again (after the file changed).
  void refreshShiftNames();

  [[nodiscard]] int rowCount(const QModelIndex& parent = {}) const override;
  [[nodiscard]] int columnCount(const QModelIndex& parent = {}) const override;
  [[nodiscard]] QVariant data(const QModelIndex& index, int role) const override;
  [[nodiscard]] QVariant headerData(int section, Qt::Orientation orientation, int role) const override;
  //! Sorting runs the id query again with ORDER BY the column (then time, run, epoch, id).
  void sort(int column, Qt::SortOrder order) override;

  //! The pick in `row` (read through the page cache); a default row when out of range.
  [[nodiscard]] history::PickRow pickAt(int row) const;
  [[nodiscard]] qint64 rowIdAt(int row) const;
  [[nodiscard]] const history::PickOrder& order() const { return m_order; }
  //! Rows read from the file since the last query (a measure of the laziness) and pages cached.
  [[nodiscard]] qint64 rowsRead() const { return m_rowsRead; }
  [[nodiscard]] int cachedPages() const { return static_cast<int>(m_pages.size()); }
  //! Duration of the last id query [ms].
  [[nodiscard]] double lastQueryMs() const { return m_lastQueryMs; }

  //! Column titles with units ("Timing error [ms]").
  [[nodiscard]] static QString columnTitle(history::PickColumn column);

 signals:
  void queryFinished(int rows, double milliseconds);

 private:
  void runQuery();
  const QVector<history::PickRow>& page(int index) const;

  const history::HistoryDatabase* m_db{nullptr};
  std::optional<history::PickQuery> m_query;
  history::PickOrder m_order;
  QVector<qint64> m_ids;
  QHash<qint64, QString> m_shiftNames;
  mutable QHash<int, QVector<history::PickRow>> m_pages;
  mutable QVector<int> m_pageAge;  // page indexes, oldest first
  mutable qint64 m_rowsRead{0};
  double m_lastQueryMs{0.0};
};

}  // namespace pickline::gui
