// The history browser (HistoryBrowser.h): file, shift or time range, filters, the lazy pick
// table, CSV export and the shift report (preview, PDF, PNG).
#include "HistoryBrowser.h"

#include <QAction>
#include <QButtonGroup>
#include <QComboBox>
#include <QDateTimeEdit>
#include <QDialogButtonBox>
#include <QDir>
#include <QFileDialog>
#include <QFileInfo>
#include <QGroupBox>
#include <QHBoxLayout>
#include <QHeaderView>
#include <QLabel>
#include <QLineEdit>
#include <QListWidget>
#include <QMessageBox>
#include <QPushButton>
#include <QRadioButton>
#include <QSaveFile>
#include <QScrollArea>
#include <QSettings>
#include <QSplitter>
#include <QStandardPaths>
#include <QTabWidget>
#include <QTableView>
#include <QTimeZone>
#include <QVBoxLayout>

#include <cmath>

#include "HistoryPickModel.h"
#include "ShiftReportPainter.h"

namespace pickline::gui {

using history::PickColumn;

namespace {

const char* const kSettingsKey = "history/fileByCell";

QString tokenTitle(HistoryBrowser::Filter f, const QString& token) {
  if (!token.isEmpty()) return token;
  return f == HistoryBrowser::Filter::Kind ? QObject::tr("(id gap)") : QObject::tr("(none: picked)");
}

QDateTime localOf(double utc) { return QDateTime::fromMSecsSinceEpoch(std::llround(utc * 1000.0)).toLocalTime(); }
double utcOf(const QDateTime& t) { return static_cast<double>(t.toMSecsSinceEpoch()) * 1e-3; }

}  // namespace

struct HistoryBrowser::Private {
  HistoryBrowser* q{nullptr};
  QString cellFile;
  bool useSettings{true};
  history::HistoryDatabase db;
  QString path;
  HistoryPickModel* model{nullptr};
  QLineEdit* fileEdit{nullptr};
  QRadioButton* byShift{nullptr};
  QRadioButton* byRange{nullptr};
  QComboBox* shiftBox{nullptr};
  QDateTimeEdit* fromEdit{nullptr};
  QDateTimeEdit* toEdit{nullptr};
  QListWidget* lists[3]{};
  QTableView* table{nullptr};
  QTabWidget* tabs{nullptr};
  QLabel* preview{nullptr};
  QLabel* status{nullptr};
  QPushButton* reportButton{nullptr};
  QPushButton* csvButton{nullptr};
  bool updating{false};
  bool previewStale{true};

  QListWidget* list(Filter f) const { return lists[static_cast<int>(f)]; }

  void fillList(Filter f, const QStringList& tokens) {
    QListWidget* w = list(f);
    const bool was = updating;
    updating = true;  // no query per item
    // Keep the user's unchecked tokens unchecked across a reload.
    QStringList unchecked;
    for (int i = 0; i < w->count(); ++i)
      if (w->item(i)->checkState() != Qt::Checked) unchecked << w->item(i)->data(Qt::UserRole).toString();
    w->clear();
    for (const QString& t : tokens) {
      auto* item = new QListWidgetItem(tokenTitle(f, t), w);
      item->setData(Qt::UserRole, t);
      item->setFlags(Qt::ItemIsEnabled | Qt::ItemIsUserCheckable);
      item->setCheckState(unchecked.contains(t) ? Qt::Unchecked : Qt::Checked);
    }
    updating = was;
  }

  std::optional<history::PickQuery> query() const {
    if (!db.isOpen()) return std::nullopt;
    history::PickQuery pq;
    if (byShift->isChecked()) {
      if (shiftBox->currentIndex() < 0) return std::nullopt;
      pq.shift = shiftBox->currentData().toString();
    } else {
      pq.fromUtc = utcOf(fromEdit->dateTime());
      pq.toUtc = utcOf(toEdit->dateTime());
    }
    QStringList* lists3[] = {&pq.kinds, &pq.outcomes, &pq.causes};
    for (int k = 0; k < 3; ++k) {
      QStringList checked;
      const QListWidget* w = lists[k];
      for (int i = 0; i < w->count(); ++i)
        if (w->item(i)->checkState() == Qt::Checked) checked << w->item(i)->data(Qt::UserRole).toString();
      if (checked.isEmpty()) return std::nullopt;          // nothing chosen: nothing shown
      if (checked.size() < w->count()) *lists3[k] = checked;  // all chosen: no filter
    }
    return pq;
  }

  void requery() {
    if (updating || !model || !status) return;
    model->setQuery(query());
    const bool shiftMode = byShift->isChecked() && db.isOpen() && shiftBox->currentIndex() >= 0;
    reportButton->setEnabled(shiftMode);
    reportButton->setToolTip(shiftMode ? tr("Write the report of shift %1 as PDF or PNG").arg(shiftBox->currentData().toString())
                                       : tr("The report is per shift: choose a shift"));
    csvButton->setEnabled(db.isOpen());
    fromEdit->setEnabled(byRange->isChecked());
    toEdit->setEnabled(byRange->isChecked());
    shiftBox->setEnabled(byShift->isChecked());
    previewStale = true;
    if (tabs->currentIndex() == 1) updatePreview();
  }

  void updateStatus(int rows, double ms) {
    if (!db.isOpen()) {
      status->setText(path.isEmpty() ? tr("No history file open") : tr("No history file open (%1)").arg(path));
      return;
    }
    QString why;
    if (!query()) why = tr(" - a filter has nothing checked");
    else if (byRange->isChecked() && fromEdit->dateTime() >= toEdit->dateTime()) why = tr(" - the time range is empty (from >= to)");
    status->setText(tr("%1 picks - query %2 ms%3").arg(rows).arg(ms, 0, 'f', 1).arg(why));
  }

  void updatePreview() {
    previewStale = false;
    const auto r = q->currentReport();
    if (!r) {
      preview->setPixmap({});
      preview->setText(tr("The shift report needs a shift: choose one under Range."));
      return;
    }
    ReportContext c{path, QDateTime::currentDateTimeUtc()};
    preview->setPixmap(QPixmap::fromImage(renderShiftReportImage(*r, c, 1.0)));
  }

  void rememberFile() {
    if (!useSettings) return;
    QSettings s;
    QVariantMap m = s.value(QLatin1String(kSettingsKey)).toMap();
    m.insert(QFileInfo(cellFile).absoluteFilePath(), path);
    s.setValue(QLatin1String(kSettingsKey), m);
  }

  static QString tr(const char* s) { return HistoryBrowser::tr(s); }
};

QString HistoryBrowser::defaultHistoryFile(const QString& cellFile) {
  if (cellFile.isEmpty()) {
    const QString dir = QStandardPaths::writableLocation(QStandardPaths::AppDataLocation);
    return QDir(dir).filePath(QStringLiteral("history.sqlite"));
  }
  const QFileInfo info(cellFile);
  return info.absoluteDir().filePath(info.completeBaseName() + QStringLiteral(".history.sqlite"));
}

HistoryBrowser::HistoryBrowser(const QString& cellFile, bool useSettings, QWidget* parent)
    : QDialog(parent), d(std::make_unique<Private>()) {
  d->q = this;
  d->cellFile = cellFile;
  d->useSettings = useSettings;
  setObjectName(QStringLiteral("historyBrowser"));
  setWindowTitle(tr("Shift history"));
  setWindowFlag(Qt::WindowMaximizeButtonHint);
  setSizeGripEnabled(true);

  // File row.
  d->fileEdit = new QLineEdit;
  d->fileEdit->setReadOnly(true);
  d->fileEdit->setPlaceholderText(tr("no history file"));
  auto* openButton = new QPushButton(tr("&Open…"));
  auto* reloadButton = new QPushButton(tr("&Reload"));
  reloadButton->setToolTip(tr("Read the file again (a running `pickline-cli run --history` adds rows)"));
  auto* fileRow = new QHBoxLayout;
  fileRow->addWidget(new QLabel(tr("History file:")));
  fileRow->addWidget(d->fileEdit, 1);
  fileRow->addWidget(openButton);
  fileRow->addWidget(reloadButton);

  // Range.
  auto* rangeBox = new QGroupBox(tr("Range"));
  d->byShift = new QRadioButton(tr("&Shift"));
  d->byRange = new QRadioButton(tr("&Time range (local time)"));
  d->byShift->setChecked(true);
  auto* group = new QButtonGroup(this);
  group->addButton(d->byShift);
  group->addButton(d->byRange);
  d->shiftBox = new QComboBox;
  d->shiftBox->setMinimumContentsLength(28);
  d->fromEdit = new QDateTimeEdit;
  d->toEdit = new QDateTimeEdit;
  for (auto* e : {d->fromEdit, d->toEdit}) {
    e->setDisplayFormat(QStringLiteral("yyyy-MM-dd HH:mm:ss"));
    e->setCalendarPopup(true);
  }
  auto* rangeLayout = new QVBoxLayout(rangeBox);
  rangeLayout->addWidget(d->byShift);
  rangeLayout->addWidget(d->shiftBox);
  rangeLayout->addWidget(d->byRange);
  auto* fromRow = new QHBoxLayout;
  fromRow->addWidget(new QLabel(tr("from")));
  fromRow->addWidget(d->fromEdit, 1);
  auto* toRow = new QHBoxLayout;
  toRow->addWidget(new QLabel(tr("to")));
  toRow->addWidget(d->toEdit, 1);
  rangeLayout->addLayout(fromRow);
  rangeLayout->addLayout(toRow);

  // Filters.
  auto* filterBox = new QGroupBox(tr("Filters (checked are shown)"));
  auto* filterLayout = new QVBoxLayout(filterBox);
  const QString titles[] = {tr("Kind"), tr("Outcome"), tr("Miss cause")};
  for (int k = 0; k < 3; ++k) {
    d->lists[k] = new QListWidget;
    d->lists[k]->setObjectName(QStringList{"kindFilter", "outcomeFilter", "causeFilter"}[k]);
    d->lists[k]->setSelectionMode(QAbstractItemView::NoSelection);
    filterLayout->addWidget(new QLabel(titles[k]));
    filterLayout->addWidget(d->lists[k], k == 2 ? 2 : 1);
    connect(d->lists[k], &QListWidget::itemChanged, this, [this] { d->requery(); });
  }
  d->fillList(Filter::Outcome, {QStringLiteral("picked"), QStringLiteral("missed"), QStringLiteral("unfinished")});
  auto* side = new QWidget;
  auto* sideLayout = new QVBoxLayout(side);
  sideLayout->setContentsMargins(0, 0, 0, 0);
  sideLayout->addWidget(rangeBox);
  sideLayout->addWidget(filterBox, 1);
  side->setMinimumWidth(300);
  side->setMaximumWidth(380);

  // Table and report preview.
  d->model = new HistoryPickModel(this);
  d->table = new QTableView;
  d->table->setObjectName(QStringLiteral("historyTable"));
  d->table->setModel(d->model);
  d->table->setSortingEnabled(true);
  d->table->horizontalHeader()->setSortIndicator(static_cast<int>(PickColumn::DecidedUtc), Qt::AscendingOrder);
  d->table->horizontalHeader()->setSectionsMovable(true);
  d->table->verticalHeader()->setDefaultSectionSize(d->table->fontMetrics().height() + 6);
  d->table->setAlternatingRowColors(true);
  d->table->setSelectionBehavior(QAbstractItemView::SelectRows);
  d->table->setWordWrap(false);
  // Columns for checking a run in detail are hidden by default (the header's context menu shows them).
  for (auto c : {PickColumn::Epoch, PickColumn::Detected, PickColumn::DetectionTime, PickColumn::PredictedX,
                 PickColumn::PredictedY, PickColumn::ToolX, PickColumn::ToolY})
    d->table->setColumnHidden(static_cast<int>(c), true);
  d->table->horizontalHeader()->setContextMenuPolicy(Qt::ActionsContextMenu);
  for (int c = 0; c < history::kPickColumnCount; ++c) {
    auto* a = new QAction(HistoryPickModel::columnTitle(static_cast<PickColumn>(c)), d->table->horizontalHeader());
    a->setCheckable(true);
    a->setChecked(!d->table->isColumnHidden(c));
    connect(a, &QAction::toggled, this, [this, c](bool on) { d->table->setColumnHidden(c, !on); });
    d->table->horizontalHeader()->addAction(a);
  }
  d->table->horizontalHeader()->setStretchLastSection(true);
  const QFontMetrics fm = d->table->fontMetrics();
  for (int c = 0; c < history::kPickColumnCount; ++c)  // the titles readable (sort arrow included)
    d->table->setColumnWidth(c, std::max(72, fm.horizontalAdvance(HistoryPickModel::columnTitle(static_cast<PickColumn>(c))) + 30));
  d->table->setColumnWidth(static_cast<int>(PickColumn::DecidedUtc), fm.horizontalAdvance(QStringLiteral("2026-12-15 06:00:00.000")) + 24);
  d->table->setColumnWidth(static_cast<int>(PickColumn::Shift), fm.horizontalAdvance(QStringLiteral("2026-12-15.1")) + 24);
  for (auto c : {PickColumn::RunId, PickColumn::WorkpieceId})
    d->table->setColumnWidth(static_cast<int>(c), fm.horizontalAdvance(QStringLiteral("Workpiece")) + 24);
  d->table->setColumnWidth(static_cast<int>(PickColumn::Kind), fm.horizontalAdvance(QStringLiteral("black_square")) + 24);
  d->preview = new QLabel;
  d->preview->setAlignment(Qt::AlignHCenter | Qt::AlignTop);
  d->preview->setBackgroundRole(QPalette::Dark);
  auto* scroll = new QScrollArea;
  scroll->setWidget(d->preview);
  scroll->setWidgetResizable(true);
  scroll->setBackgroundRole(QPalette::Dark);
  d->tabs = new QTabWidget;
  d->tabs->addTab(d->table, tr("&Picks"));
  d->tabs->addTab(scroll, tr("Shift &report"));
  connect(d->tabs, &QTabWidget::currentChanged, this, [this](int i) {
    if (i == 1 && d->previewStale) d->updatePreview();
  });

  auto* splitter = new QSplitter;
  splitter->addWidget(side);
  splitter->addWidget(d->tabs);
  splitter->setStretchFactor(1, 1);

  // Bottom row.
  d->status = new QLabel;
  d->status->setObjectName(QStringLiteral("historyStatus"));
  d->csvButton = new QPushButton(tr("Export &CSV…"));
  d->reportButton = new QPushButton(tr("Shift report as PDF/PN&G…"));
  auto* close = new QDialogButtonBox(QDialogButtonBox::Close);
  auto* bottom = new QHBoxLayout;
  bottom->addWidget(d->status, 1);
  bottom->addWidget(d->csvButton);
  bottom->addWidget(d->reportButton);
  bottom->addWidget(close);

  auto* layout = new QVBoxLayout(this);
  layout->addLayout(fileRow);
  layout->addWidget(splitter, 1);
  layout->addLayout(bottom);
  resize(1400, 860);

  connect(close, &QDialogButtonBox::rejected, this, &QDialog::reject);
  connect(d->model, &HistoryPickModel::queryFinished, this, [this](int rows, double ms) { d->updateStatus(rows, ms); });
  connect(d->byShift, &QRadioButton::toggled, this, [this] { d->requery(); });
  connect(d->shiftBox, &QComboBox::currentIndexChanged, this, [this] {
    // The time range follows the shift, so that switching to "Time range" starts from it.
    if (auto s = d->db.shift(d->shiftBox->currentData().toString())) {
      const bool was = d->updating;
      d->updating = true;
      d->fromEdit->setDateTime(localOf(s->plannedStartUtc));
      d->toEdit->setDateTime(localOf(s->plannedEndUtc));
      d->updating = was;
    }
    d->requery();
  });
  connect(d->fromEdit, &QDateTimeEdit::editingFinished, this, [this] { d->requery(); });
  connect(d->toEdit, &QDateTimeEdit::editingFinished, this, [this] { d->requery(); });
  connect(openButton, &QPushButton::clicked, this, [this] {
    const QString f = QFileDialog::getOpenFileName(this, tr("Open history"), QFileInfo(historyFile()).absolutePath(),
                                                   tr("History (*.sqlite *.db);;All files (*)"));
    QString why;
    if (!f.isEmpty() && !openHistory(f, &why)) QMessageBox::warning(this, tr("Open history"), why);
  });
  connect(reloadButton, &QPushButton::clicked, this, [this] { reload(); });
  connect(d->csvButton, &QPushButton::clicked, this, [this] {
    const QString name = d->byShift->isChecked() ? d->shiftBox->currentData().toString() : QStringLiteral("picks");
    const QString f = QFileDialog::getSaveFileName(this, tr("Export picks as CSV"), name + QStringLiteral(".csv"), tr("CSV (*.csv)"));
    QString why;
    if (!f.isEmpty() && !exportCsv(f, &why)) QMessageBox::warning(this, tr("Export CSV"), why);
  });
  connect(d->reportButton, &QPushButton::clicked, this, [this] {
    const QString f = QFileDialog::getSaveFileName(this, tr("Shift report"), d->shiftBox->currentData().toString() + QStringLiteral(".pdf"),
                                                   tr("PDF (*.pdf);;PNG image (*.png)"));
    QString why;
    if (!f.isEmpty() && !exportReport(f, &why)) QMessageBox::warning(this, tr("Shift report"), why);
  });

  // The history file: the one remembered for this cell, else the cell's default.
  QString file = defaultHistoryFile(cellFile);
  if (useSettings) {
    const QVariantMap m = QSettings().value(QLatin1String(kSettingsKey)).toMap();
    const QString remembered = m.value(QFileInfo(cellFile).absoluteFilePath()).toString();
    if (!remembered.isEmpty()) file = remembered;
  }
  d->path = file;
  d->fileEdit->setText(file);
  if (QFileInfo::exists(file)) openHistory(file);
  d->requery();
}

HistoryBrowser::~HistoryBrowser() {
  d->model->setDatabase(nullptr);
}

bool HistoryBrowser::openHistory(const QString& path, QString* error) {
  if (!QFileInfo::exists(path)) {
    if (error) *error = tr("history file '%1' does not exist (`pickline-cli run --history FILE` writes one)").arg(path);
    return false;
  }
  d->model->setDatabase(nullptr);
  QString why;
  if (!d->db.open(path, &why)) {
    if (error) *error = why;
    d->status->setText(why);
    return false;
  }
  d->path = path;
  d->fileEdit->setText(path);
  d->rememberFile();
  d->model->setDatabase(&d->db);
  reload();
  // The newest shift first.
  if (d->shiftBox->count() > 0) d->shiftBox->setCurrentIndex(d->shiftBox->count() - 1);
  return true;
}

QString HistoryBrowser::historyFile() const { return d->path; }

void HistoryBrowser::reload() {
  if (!d->db.isOpen()) return;
  d->updating = true;
  const QString current = d->shiftBox->currentData().toString();
  d->shiftBox->clear();
  for (const auto& s : d->db.shifts()) {
    const QString text = tr("%1   %2 - %3 (local)")
                             .arg(s.name, localOf(s.plannedStartUtc).toString(QStringLiteral("ddd HH:mm")),
                                  localOf(s.plannedEndUtc).toString(QStringLiteral("HH:mm")));
    d->shiftBox->addItem(text, s.name);
  }
  if (const int i = d->shiftBox->findData(current); i >= 0) d->shiftBox->setCurrentIndex(i);
  d->fillList(Filter::Kind, d->db.pickKinds());
  QStringList causes = d->db.pickCauses();
  d->fillList(Filter::Cause, causes);
  d->model->refreshShiftNames();
  d->updating = false;
  d->requery();
}

bool HistoryBrowser::selectShift(const QString& name) {
  const int i = d->shiftBox->findData(name);
  if (i < 0) return false;
  d->updating = true;
  d->byShift->setChecked(true);
  d->updating = false;
  if (d->shiftBox->currentIndex() == i)
    d->requery();
  else
    d->shiftBox->setCurrentIndex(i);
  return true;
}

void HistoryBrowser::selectTimeRange(double fromUtc, double toUtc) {
  d->updating = true;
  d->fromEdit->setDateTime(localOf(fromUtc));
  d->toEdit->setDateTime(localOf(toUtc));
  d->byRange->setChecked(true);
  d->updating = false;
  d->requery();
}

QStringList HistoryBrowser::shiftNames() const {
  QStringList out;
  for (int i = 0; i < d->shiftBox->count(); ++i) out << d->shiftBox->itemData(i).toString();
  return out;
}

void HistoryBrowser::setChecked(Filter filter, const QStringList& tokens) {
  QListWidget* w = d->list(filter);
  d->updating = true;
  for (int i = 0; i < w->count(); ++i)
    w->item(i)->setCheckState(tokens.contains(w->item(i)->data(Qt::UserRole).toString()) ? Qt::Checked : Qt::Unchecked);
  d->updating = false;
  d->requery();
}

QListWidget* HistoryBrowser::filterList(Filter filter) const { return d->list(filter); }

std::optional<history::PickQuery> HistoryBrowser::currentQuery() const { return d->query(); }

HistoryPickModel* HistoryBrowser::pickModel() const { return d->model; }

QTableView* HistoryBrowser::pickTable() const { return d->table; }

QString HistoryBrowser::statusText() const { return d->status->text(); }

bool HistoryBrowser::exportCsv(const QString& fileName, QString* error) {
  if (!d->db.isOpen()) {
    if (error) *error = tr("no history file open");
    return false;
  }
  const auto q = d->query();
  // Nothing checked in a filter: the header only (what the table shows: no rows).
  const QString csv = q ? d->db.picksCsv(*q) : history::pickCsvHeader().join(',') + '\n';
  QSaveFile f(fileName);
  if (!f.open(QIODevice::WriteOnly) || f.write(csv.toUtf8()) < 0 || !f.commit()) {
    if (error) *error = tr("%1: %2").arg(fileName, f.errorString());
    return false;
  }
  return true;
}

std::optional<history::ShiftReport> HistoryBrowser::currentReport() const {
  if (!d->db.isOpen() || !d->byShift->isChecked() || d->shiftBox->currentIndex() < 0) return std::nullopt;
  return d->db.shiftReport(d->shiftBox->currentData().toString());
}

bool HistoryBrowser::exportReport(const QString& fileName, QString* error) {
  const auto r = currentReport();
  if (!r) {
    if (error) *error = tr("the shift report needs a shift (Range: Shift)");
    return false;
  }
  return writeShiftReport(*r, fileName, ReportContext{d->path, QDateTime::currentDateTimeUtc()}, error);
}

void HistoryBrowser::showPage(int index) { d->tabs->setCurrentIndex(index); }

HistoryBrowser* showHistoryBrowser(QWidget* parent, const QString& cellFile, bool useSettings) {
  auto* browser = parent ? parent->findChild<HistoryBrowser*>(QStringLiteral("historyBrowser"), Qt::FindDirectChildrenOnly) : nullptr;
  if (browser && browser->property("pickline_cellFile").toString() != cellFile) {
    // Another cell is open now: its own history file.
    browser->setObjectName(QString());
    browser->close();
    browser = nullptr;
  }
  if (!browser) {
    browser = new HistoryBrowser(cellFile, useSettings, parent);
    browser->setProperty("pickline_cellFile", cellFile);
    browser->setAttribute(Qt::WA_DeleteOnClose);
  }
  browser->show();
  browser->raise();
  browser->activateWindow();
  return browser;
}

}  // namespace pickline::gui
