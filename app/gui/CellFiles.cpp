#include "CellFiles.h"

#include <QAction>
#include <QApplication>
#include <QFileDialog>
#include <QFileInfo>
#include <QMenu>
#include <QMessageBox>
#include <QSettings>
#include <QStyle>
#include <QUndoStack>

#include "WorkbenchModel.h"
#include "pickline/cell/cell_json.hpp"

namespace pickline::gui {

namespace {

constexpr int kMaxRecentFiles = 8;
const char* const kCellFilter = "Pickline cell (*.json);;All files (*)";

QIcon themeIcon(const char* name, QStyle::StandardPixmap fallback) {
  return QIcon::fromTheme(QString::fromLatin1(name), QApplication::style()->standardIcon(fallback));
}

}  // namespace

CellFiles::CellFiles(WorkbenchModel* model, QUndoStack* undo, QWidget* window, bool useSettings)
    : QObject(window), m_model(model), m_undo(undo), m_window(window), m_useSettings(useSettings) {
  if (m_useSettings) m_recent = QSettings().value(QStringLiteral("files/recent")).toStringList();
}

void CellFiles::addActions(QMenu* menu) {
  m_new = menu->addAction(themeIcon("document-new", QStyle::SP_FileIcon), tr("&New"), this,
                          [this] { newCell(); });
  m_new->setShortcut(QKeySequence::New);
  m_open =
      menu->addAction(themeIcon("document-open", QStyle::SP_DialogOpenButton), tr("&Open…"), this, [this] {
        if (!maybeSave()) return;
        const QString f = QFileDialog::getOpenFileName(m_window, tr("Open cell"), QFileInfo(m_file).path(),
                                                       tr(kCellFilter));
        if (!f.isEmpty()) open(f);
      });
  m_open->setShortcut(QKeySequence::Open);
  m_recentMenu = menu->addMenu(tr("Open &Recent"));
  m_save =
      menu->addAction(themeIcon("document-save", QStyle::SP_DialogSaveButton), tr("&Save"), this, [this] {
        const QString f =
            m_file.isEmpty() ? askSaveName(tr("Save cell"), QStringLiteral("cell.json")) : m_file;
        if (!f.isEmpty()) save(f);
      });
  m_save->setShortcut(QKeySequence::Save);
  auto* saveAs = menu->addAction(tr("Save &As…"), this, [this] {
    const QString f =
        askSaveName(tr("Save cell as"), m_file.isEmpty() ? QStringLiteral("cell.json") : m_file);
    if (!f.isEmpty()) save(f);
  });
  saveAs->setShortcut(QKeySequence::SaveAs);
  rebuildRecentMenu();
}

QString CellFiles::askSaveName(const QString& title, const QString& suggestion) {
  return QFileDialog::getSaveFileName(m_window, title, suggestion, tr(kCellFilter));
}

void CellFiles::newCell() {
  if (!maybeSave()) return;
  m_model->setCell(cell::default_cell());
  m_file.clear();
  m_undo->clear();
  emit fileChanged();
}

bool CellFiles::open(const QString& fileName, bool quiet) {
  const auto result = cell::load_cell_file(fileName.toStdString());
  if (!result.ok()) {
    m_error = result.error.field.empty() ? QString::fromStdString(result.error.message)
                                         : tr("%1: %2").arg(QString::fromStdString(result.error.field),
                                                            QString::fromStdString(result.error.message));
    if (!quiet)
      QMessageBox::warning(m_window, tr("Open cell"), tr("Cannot open %1:\n%2").arg(fileName, m_error));
    emit message(tr("Cannot open %1: %2").arg(fileName, m_error), 0);
    return false;
  }
  m_model->setCell(result.cell);
  m_file = QFileInfo(fileName).absoluteFilePath();
  m_undo->clear();
  addRecent(fileName);
  emit fileChanged();
  emit opened();
  emit message(tr("Opened %1").arg(fileName), 4000);
  return true;
}

bool CellFiles::save(const QString& fileName, bool quiet) {
  const Validation v = cell::save_cell_file(m_model->cell(), fileName.toStdString());
  if (!v.ok()) {
    m_error = QString::fromStdString(v.message);
    if (!quiet)
      QMessageBox::warning(m_window, tr("Save cell"), tr("Cannot save %1:\n%2").arg(fileName, m_error));
    return false;
  }
  m_file = QFileInfo(fileName).absoluteFilePath();
  m_undo->setClean();
  addRecent(fileName);
  emit fileChanged();
  emit message(tr("Saved %1").arg(fileName), 4000);
  return true;
}

bool CellFiles::maybeSave() {
  if (m_undo->isClean() || !m_window->isVisible()) return true;
  const auto answer =
      QMessageBox::question(m_window, tr("Unsaved changes"), tr("Save the changes to the cell first?"),
                            QMessageBox::Save | QMessageBox::Discard | QMessageBox::Cancel);
  if (answer == QMessageBox::Cancel) return false;
  if (answer == QMessageBox::Save) {
    const QString f = m_file.isEmpty() ? askSaveName(tr("Save cell"), QStringLiteral("cell.json")) : m_file;
    return !f.isEmpty() && save(f);
  }
  return true;
}

QString CellFiles::displayName() const {
  return m_file.isEmpty() ? tr("built-in default cell") : QFileInfo(m_file).fileName();
}

void CellFiles::addRecent(const QString& f) {
  const QString abs = QFileInfo(f).absoluteFilePath();
  m_recent.removeAll(abs);
  m_recent.prepend(abs);
  while (m_recent.size() > kMaxRecentFiles) m_recent.removeLast();
  if (m_useSettings) {
    QSettings s;
    s.setValue(QStringLiteral("files/recent"), m_recent);
    s.setValue(QStringLiteral("files/last"), abs);
  }
  rebuildRecentMenu();
}

void CellFiles::rebuildRecentMenu() {
  if (!m_recentMenu) return;
  m_recentMenu->clear();
  for (const auto& f : m_recent) {
    m_recentMenu->addAction(QFileInfo(f).fileName() + QStringLiteral("  —  ") + QFileInfo(f).path(), this,
                            [this, f] {
                              if (maybeSave()) open(f);
                            });
  }
  if (!m_recent.isEmpty()) {
    m_recentMenu->addSeparator();
    m_recentMenu->addAction(tr("Clear list"), this, [this] {
      m_recent.clear();
      if (m_useSettings) QSettings().setValue(QStringLiteral("files/recent"), m_recent);
      rebuildRecentMenu();
    });
  }
  m_recentMenu->setEnabled(!m_recent.isEmpty());
}

}  // namespace pickline::gui
