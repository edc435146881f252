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

#include <QFile>
#include <QSaveFile>

#include "WorkbenchDocument.h"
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
  QFile file(fileName);
  DocumentLoad doc;
  if (!file.open(QIODevice::ReadOnly)) {
    doc.cell.error = Validation::invalid("", tr("cannot read the file: %1").arg(file.errorString()).toStdString());
  } else {
    doc = parseDocument(file.readAll());
  }
  const Validation& failure = !doc.cell.ok() ? doc.cell.error : doc.error;
  if (!failure.ok()) {
    const std::string& msg = failure.message;
    // Core messages start with their pointer already; others get it put in front.
    const bool named = failure.field.empty() || msg.rfind(failure.field, 0) == 0;
    m_error = named ? QString::fromStdString(msg)
                    : tr("%1: %2").arg(QString::fromStdString(failure.field), QString::fromStdString(msg));
    if (!quiet)
      QMessageBox::warning(m_window, tr("Open cell"), tr("Cannot open %1:\n%2").arg(fileName, m_error));
    emit message(tr("Cannot open %1: %2").arg(fileName, m_error), 0);
    return false;
  }
  m_model->setCell(doc.cell.cell);
  if (doc.state) {
    auto p = m_model->requestedParameters();
    p.effector = doc.state->effector;
    p.workpiece = doc.state->workpiece;
    p.level.distance = doc.state->distance;
    p.level.start_velocity = doc.state->start_velocity;
    p.level.end_velocity = doc.state->end_velocity;
    m_model->setParameters(p);  // an invalid combination is shown in the panel, as if typed
  }
  m_file = QFileInfo(fileName).absoluteFilePath();
  m_undo->clear();
  addRecent(fileName);
  emit fileChanged();
  emit opened();
  emit message(tr("Opened %1").arg(fileName), 4000);
  return true;
}

bool CellFiles::save(const QString& fileName, bool quiet) {
  // The panel shows what the user typed: never write an older valid value in its place.
  if (const Validation& invalid = m_model->validation(); !invalid.ok()) {
    m_error = tr("Not saved: a field is invalid. %1. Correct it (or undo the edit) and save again.")
                  .arg(QString::fromStdString(invalid.message));
    if (!quiet) QMessageBox::warning(m_window, tr("Save cell"), m_error);
    emit message(m_error, 0);
    return false;
  }
  const Validation v = m_model->cell().validate();
  QString failure = v.ok() ? QString() : QString::fromStdString(v.message);
  if (failure.isEmpty()) {
    const auto& p = m_model->parameters();
    const WorkbenchState state{p.effector, p.workpiece, p.level.distance, p.level.start_velocity,
                               p.level.end_velocity};
    QSaveFile out(fileName);  // written completely or not at all
    if (!out.open(QIODevice::WriteOnly) || out.write(documentText(m_model->cell(), state)) < 0 || !out.commit())
      failure = tr("cannot write the file: %1").arg(out.errorString());
  }
  if (!failure.isEmpty()) {
    m_error = failure;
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
