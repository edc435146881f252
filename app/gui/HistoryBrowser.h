#pragma once
//! \file The history browser (issue 10 section 2, docs/history.md "GUI"): a window opened from
//! File > Shift history... that reads a cell's history file (written by `pickline-cli run
//! --history`): choose a shift or a time range, filter by kind, outcome and miss cause, a sortable
//! lazy table of the picks (HistoryPickModel), CSV export (the columns and rows of `pickline-cli
//! history --csv` for the same filter), and the shift report (ShiftReportPainter) as a preview and
//! as PDF or PNG. The file's path is kept in the settings per cell file.

#include <QDialog>
#include <QStringList>

#include <memory>
#include <optional>

#include "History.h"

class QListWidget;
class QTableView;

namespace pickline::gui {

class HistoryPickModel;

class HistoryBrowser : public QDialog {
  Q_OBJECT
 public:
  enum class Filter { Kind, Outcome, Cause };

  //! `cellFile`: the open cell (its history file is the default); `useSettings`: read and
  //! remember the history file per cell in QSettings (history/fileByCell).
  explicit HistoryBrowser(const QString& cellFile, bool useSettings, QWidget* parent = nullptr);
  ~HistoryBrowser() override;

  //! The default history file of a cell: beside it, "<name>.history.sqlite" (no cell: the
  //! application data directory's "history.sqlite").
  [[nodiscard]] static QString defaultHistoryFile(const QString& cellFile);

  //! Opens an existing history file (never creates one); false with `error`.
  bool openHistory(const QString& path, QString* error = nullptr);
  [[nodiscard]] QString historyFile() const;
  //! Reads the shifts, kinds and causes again and repeats the query (the file grows during a run).
  void reload();

  //! Browse one shift (true if the file has it) or the UTC range [fromUtc, toUtc) [s].
  bool selectShift(const QString& name);
  void selectTimeRange(double fromUtc, double toUtc);
  [[nodiscard]] QStringList shiftNames() const;
  //! Checks exactly these tokens of a filter list (all of them checked: no filter).
  void setChecked(Filter filter, const QStringList& tokens);
  [[nodiscard]] QListWidget* filterList(Filter filter) const;
  //! The query of the current choice; empty when a filter has nothing checked (no rows).
  [[nodiscard]] std::optional<history::PickQuery> currentQuery() const;

  [[nodiscard]] HistoryPickModel* pickModel() const;
  [[nodiscard]] QTableView* pickTable() const;
  //! "14400 picks - query 12.3 ms" (what the status line shows).
  [[nodiscard]] QString statusText() const;

  //! Writes the current picks as CSV (atomically; the same text as `pickline-cli history --csv`).
  bool exportCsv(const QString& fileName, QString* error = nullptr);
  //! The report of the chosen shift (empty in time-range mode or without a file).
  [[nodiscard]] std::optional<history::ShiftReport> currentReport() const;
  //! Writes the shift report as PDF (".pdf") or PNG.
  bool exportReport(const QString& fileName, QString* error = nullptr);
  //! Shows the picks (0) or the report preview (1).
  void showPage(int index);

 private:
  struct Private;
  std::unique_ptr<Private> d;
};

//! Opens the window for `cellFile` (one per parent; raised when open already).
HistoryBrowser* showHistoryBrowser(QWidget* parent, const QString& cellFile, bool useSettings = true);

}  // namespace pickline::gui
