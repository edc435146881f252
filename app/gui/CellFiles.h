#pragma once
//! \file File > New / Open / Open Recent / Save / Save As of the cell JSON, the current file, the
//! recent-file list (QSettings) and the "save the changes first?" question.

#include <QObject>
#include <QString>
#include <QStringList>

class QAction;
class QMenu;
class QUndoStack;
class QWidget;

namespace pickline::gui {

class WorkbenchModel;

class CellFiles : public QObject {
  Q_OBJECT
 public:
  //! Files of `model`'s cell; unsaved = `undo` not clean; dialogs are children of `window`.
  //! With `useSettings` the recent files and the last file are kept in QSettings.
  CellFiles(WorkbenchModel* model, QUndoStack* undo, QWidget* window, bool useSettings);

  //! Adds New, Open, Open Recent, Save and Save As to `menu`.
  void addActions(QMenu* menu);
  [[nodiscard]] QAction* newAction() const { return m_new; }
  [[nodiscard]] QAction* openAction() const { return m_open; }
  [[nodiscard]] QAction* saveAction() const { return m_save; }

  //! Opens a cell file; false (with a message box unless quiet) if it cannot be read.
  bool open(const QString& fileName, bool quiet = false);
  //! Saves the model's cell; false if writing failed.
  bool save(const QString& fileName, bool quiet = false);
  //! The built-in default cell, after asking to save unsaved changes.
  void newCell();
  //! Asks to save unsaved changes when the window is shown; false when the user cancels.
  bool maybeSave();

  [[nodiscard]] QString currentFile() const { return m_file; }
  [[nodiscard]] QString lastError() const { return m_error; }
  [[nodiscard]] QStringList recentFiles() const { return m_recent; }
  //! The file's name, or "built-in default cell".
  [[nodiscard]] QString displayName() const;

 signals:
  //! The current file or the unsaved state changed (update the title).
  void fileChanged();
  //! A cell was opened (fit the views to it).
  void opened();
  //! A message for the status bar.
  void message(const QString& text, int timeoutMs);

 private:
  void addRecent(const QString& fileName);
  void rebuildRecentMenu();
  QString askSaveName(const QString& title, const QString& suggestion);

  WorkbenchModel* m_model;
  QUndoStack* m_undo;
  QWidget* m_window;
  bool m_useSettings;
  QString m_file;
  QString m_error;
  QStringList m_recent;
  QMenu* m_recentMenu{nullptr};
  QAction* m_new{nullptr};
  QAction* m_open{nullptr};
  QAction* m_save{nullptr};
};

}  // namespace pickline::gui
