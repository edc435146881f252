// The shift report drawn with QPainter (ShiftReportPainter.h): figures, bars, alarms; PDF and PNG.
#include "ShiftReportPainter.h"

#include <QFileInfo>
#include <QFont>
#include <QFontMetricsF>
#include <QPageSize>
#include <QPainter>
#include <QPdfWriter>
#include <QSaveFile>
#include <QTimeZone>

#include <algorithm>
#include <cmath>
#include <utility>

namespace pickline::gui {

namespace {

constexpr double kMargin = 48.0;
constexpr double kRow = 20.0;            // a table row [px]
constexpr double kAlarmsTopFirst = 654.0;  // the alarm table's header on page 1
constexpr double kAlarmsTopNext = 142.0;   // ... on the further pages
const QColor kInk(0x20, 0x24, 0x2a);
const QColor kMuted(0x6a, 0x70, 0x78);
const QColor kRule(0xd0, 0xd4, 0xda);
const QColor kBand(0xf2, 0xf4, 0xf7);
const QColor kGood(0x2e, 0x8b, 0x57);
const QColor kBad(0xc0, 0x39, 0x2b);
const QColor kAccent(0x2f, 0x6d, 0xb5);

QFont font(double px, bool bold = false) {
  QFont f(QStringLiteral("DejaVu Sans"));
  f.setPixelSize(static_cast<int>(std::lround(px)));
  f.setBold(bold);
  return f;
}

QString utcText(double utc, const char* format = "yyyy-MM-dd HH:mm:ss") {
  return QDateTime::fromMSecsSinceEpoch(std::llround(utc * 1000.0), QTimeZone::utc()).toString(QString::fromLatin1(format));
}

QString percent(double fraction) { return QStringLiteral("%1 %").arg(fraction * 100.0, 0, 'f', 1); }

QString causeTitle(const QString& cause) {
  if (cause.isEmpty()) return QStringLiteral("(no cause)");
  QString t = cause;
  t.replace('_', ' ');
  return t;
}

void text(QPainter& p, const QRectF& r, const QString& s, const QFont& f, const QColor& c, int flags = Qt::AlignLeft | Qt::AlignVCenter) {
  p.setFont(f);
  p.setPen(c);
  p.drawText(r, flags | Qt::TextSingleLine, QFontMetricsF(f).elidedText(s, Qt::ElideRight, r.width()));
}

void sectionTitle(QPainter& p, double x, double y, double w, const QString& title) {
  text(p, QRectF(x, y, w, 22), title, font(14, true), kInk);
  p.setPen(QPen(kRule, 1));
  p.drawLine(QPointF(x, y + 24), QPointF(x + w, y + 24));
}

// Horizontal bars: label, bar scaled to the largest value, count (and share of `total`).
void bars(QPainter& p, double x, double y, double w, const QVector<std::pair<QString, qint64>>& items, qint64 total,
          const QColor& color, const QString& emptyText) {
  if (items.isEmpty()) {
    text(p, QRectF(x, y, w, kRow), emptyText, font(12), kMuted);
    return;
  }
  qint64 top = 1;
  for (const auto& [label, n] : items) top = std::max(top, n);
  const double labelW = 112.0, countW = 86.0;
  const double barW = w - labelW - countW - 8.0;
  for (const auto& [label, n] : items) {
    text(p, QRectF(x, y, labelW, kRow), label, font(12), kInk);
    const double len = barW * static_cast<double>(n) / static_cast<double>(top);
    p.fillRect(QRectF(x + labelW, y + 4, std::max(len, 1.5), kRow - 8), color);
    const QString share = total > 0 ? QStringLiteral(" (%1 %)").arg(100.0 * static_cast<double>(n) / static_cast<double>(total), 0, 'f', 1) : QString();
    text(p, QRectF(x + labelW + barW + 8.0, y, countW, kRow), QString::number(n) + share, font(12), kInk);
    y += kRow;
  }
}

void alarmTable(QPainter& p, double y, const QVector<history::AlarmRow>& alarms, int first, int count) {
  const double x = kMargin, w = kReportPageSize.width() - 2 * kMargin;
  const double cTime = 150, cId = 50, cAck = 104, cClr = 80;
  const double cText = w - cTime - cId - cAck - cClr;
  auto row = [&](double yy, const QStringList& cells, const QFont& f, const QColor& c) {
    double xx = x + 4;
    const double widths[] = {cTime, cId, cText, cAck, cClr};
    for (int i = 0; i < 5; ++i) {
      text(p, QRectF(xx, yy, widths[i] - 8, kRow), cells.value(i), f, c,
           (i == 1 ? Qt::AlignRight : Qt::AlignLeft) | Qt::AlignVCenter);
      xx += widths[i];
    }
  };
  row(y, {QStringLiteral("Raised (UTC)"), QStringLiteral("Id"), QStringLiteral("Text"), QStringLiteral("Acknowledged"),
          QStringLiteral("Cleared")},
      font(11, true), kMuted);
  y += kRow;
  p.setPen(QPen(kRule, 1));
  p.drawLine(QPointF(x, y), QPointF(x + w, y));
  for (qsizetype i = first; i < std::min<qsizetype>(first + count, alarms.size()); ++i) {
    const auto& a = alarms[i];
    if ((i - first) % 2 == 1) p.fillRect(QRectF(x, y, w, kRow), kBand);
    row(y,
        {utcText(a.utc), QString::number(a.alarmId), a.text,
         a.acknowledgedUtc ? utcText(*a.acknowledgedUtc, "HH:mm:ss") : QStringLiteral("-"),
         a.clearedUtc ? utcText(*a.clearedUtc, "HH:mm:ss") : QStringLiteral("-")},
        font(11), kInk);
    y += kRow;
  }
}

void footer(QPainter& p, const history::ShiftReport& r, int page, int pages, const ReportContext& context) {
  const double y = kReportPageSize.height() - kMargin + 12;
  const double w = kReportPageSize.width() - 2 * kMargin;
  p.setPen(QPen(kRule, 1));
  p.drawLine(QPointF(kMargin, y - 6), QPointF(kMargin + w, y - 6));
  const QString gen = (context.generated.isValid() ? context.generated : QDateTime::currentDateTimeUtc())
                          .toUTC()
                          .toString(QStringLiteral("yyyy-MM-dd HH:mm 'UTC'"));
  text(p, QRectF(kMargin, y, w * 0.75, 16),
       QStringLiteral("Pickline shift report %1 - %2 - generated %3").arg(r.shift.name, QFileInfo(context.source).fileName(), gen),
       font(10), kMuted);
  text(p, QRectF(kMargin, y, w, 16), QStringLiteral("page %1 of %2").arg(page + 1).arg(pages), font(10), kMuted,
       Qt::AlignRight | Qt::AlignVCenter);
}

}  // namespace

QString formatDuration(double seconds) {
  const qint64 s = std::llround(std::max(0.0, seconds));
  return QStringLiteral("%1:%2:%3").arg(s / 3600).arg((s / 60) % 60, 2, 10, QChar('0')).arg(s % 60, 2, 10, QChar('0'));
}

QVector<ReportFigure> shiftReportFigures(const history::ShiftReport& r) {
  const auto n = [](qint64 v) { return QString::number(v); };
  const auto f2 = [](double v) { return QString::number(v, 'f', 2); };
  return {
      {QStringLiteral("Planned time (shift window)"), formatDuration(r.plannedS)},
      {QStringLiteral("Running time"), formatDuration(r.runningS)},
      {QStringLiteral("Availability (running / planned)"), percent(r.availability)},
      {QStringLiteral("Workpieces"), n(r.workpieces)},
      {QStringLiteral("Picked"), n(r.picked)},
      {QStringLiteral("Missed"), n(r.missed)},
      {QStringLiteral("Unfinished"), n(r.unfinished)},
      {QStringLiteral("Picks/min (running time)"), f2(r.picksPerMinRunning)},
      {QStringLiteral("Picks/min (planned time)"), f2(r.picksPerMinPlanned)},
      {QStringLiteral("Timing error |mean| / p95"), QStringLiteral("%1 / %2 ms").arg(f2(r.timingErrorMeanMs), f2(r.timingErrorP95Ms))},
      {QStringLiteral("Position error mean / p95"), QStringLiteral("%1 / %2 mm").arg(f2(r.positionErrorMeanMm), f2(r.positionErrorP95Mm))},
      {QStringLiteral("Runs"), n(r.runs)},
      {QStringLiteral("Link losses"), n(r.linkLosses)},
      {QStringLiteral("Alarms"), n(r.alarms.size())},
  };
}

int shiftReportPageCount(const history::ShiftReport& r) {
  const qsizetype rest = std::max<qsizetype>(0, r.alarms.size() - kReportAlarmsFirstPage);
  return 1 + static_cast<int>((rest + kReportAlarmsPerPage - 1) / kReportAlarmsPerPage);
}

void paintShiftReportPage(QPainter& p, const history::ShiftReport& r, int page, const ReportContext& context) {
  const int pages = shiftReportPageCount(r);
  const double W = kReportPageSize.width(), H = kReportPageSize.height();
  const double x = kMargin, w = W - 2 * kMargin;
  p.save();
  p.setRenderHint(QPainter::Antialiasing);
  p.setRenderHint(QPainter::TextAntialiasing);
  p.fillRect(QRectF(0, 0, W, H), Qt::white);

  // Header (every page).
  text(p, QRectF(x, kMargin - 8, w, 30), QStringLiteral("Shift report %1").arg(r.shift.name), font(22, true), kInk);
  const QString window = QStringLiteral("Planned %1 - %2 UTC (%3)")
                             .arg(utcText(r.shift.plannedStartUtc, "yyyy-MM-dd HH:mm"),
                                  utcText(r.shift.plannedEndUtc, "yyyy-MM-dd HH:mm"), formatDuration(r.plannedS));
  text(p, QRectF(x, kMargin + 24, w, 18), window, font(12), kMuted);
  if (page > 0) {
    sectionTitle(p, x, kAlarmsTopNext - 34, w, QStringLiteral("Alarms (continued)"));
    const int first = kReportAlarmsFirstPage + (page - 1) * kReportAlarmsPerPage;
    alarmTable(p, kAlarmsTopNext, r.alarms, first, kReportAlarmsPerPage);
    footer(p, r, page, pages, context);
    p.restore();
    return;
  }

  // Tiles: availability, picks per minute, picked, missed.
  struct Tile {
    QString title, value, note;
    QColor color;
  };
  const Tile tiles[] = {
      {QStringLiteral("Availability"), percent(r.availability),
       QStringLiteral("%1 of %2 running").arg(formatDuration(r.runningS), formatDuration(r.plannedS)), kAccent},
      {QStringLiteral("Picks/min"), QString::number(r.picksPerMinRunning, 'f', 2),
       QStringLiteral("while running (%1 planned)").arg(QString::number(r.picksPerMinPlanned, 'f', 2)), kAccent},
      {QStringLiteral("Picked"), QString::number(r.picked), QStringLiteral("of %1 workpieces").arg(r.workpieces), kGood},
      {QStringLiteral("Missed"), QString::number(r.missed), QStringLiteral("+ %1 unfinished").arg(r.unfinished),
       r.missed + r.unfinished > 0 ? kBad : kGood},
  };
  const double gap = 12.0, tileW = (w - 3 * gap) / 4.0, tileY = 118.0, tileH = 84.0;
  for (int i = 0; i < 4; ++i) {
    const QRectF t(x + i * (tileW + gap), tileY, tileW, tileH);
    p.fillRect(t, kBand);
    p.fillRect(QRectF(t.left(), t.top(), 4, t.height()), tiles[i].color);
    text(p, QRectF(t.left() + 14, t.top() + 8, t.width() - 20, 16), tiles[i].title, font(12), kMuted);
    text(p, QRectF(t.left() + 14, t.top() + 26, t.width() - 20, 32), tiles[i].value, font(26, true), tiles[i].color);
    text(p, QRectF(t.left() + 14, t.top() + 60, t.width() - 20, 16), tiles[i].note, font(10), kMuted);
  }

  // Availability bar: running share of the planned window.
  const double barY = 222.0;
  text(p, QRectF(x, barY, w, 16), QStringLiteral("Time running / time planned"), font(12), kInk);
  const QRectF bar(x, barY + 20, w, 14);
  p.fillRect(bar, kRule);
  p.fillRect(QRectF(bar.left(), bar.top(), bar.width() * std::clamp(r.availability, 0.0, 1.0), bar.height()), kAccent);

  // Figures (left) and the two bar charts (right).
  const double colY = 280.0, leftW = 330.0, rightX = x + leftW + 28.0, rightW = w - leftW - 28.0;
  sectionTitle(p, x, colY, leftW, QStringLiteral("Figures"));
  double y = colY + 30;
  const auto figures = shiftReportFigures(r);
  for (int i = 0; i < figures.size(); ++i) {
    if (i % 2 == 1) p.fillRect(QRectF(x, y, leftW, kRow), kBand);
    text(p, QRectF(x + 4, y, leftW * 0.62, kRow), figures[i].label, font(12), kInk);
    text(p, QRectF(x + leftW * 0.62, y, leftW * 0.38 - 4, kRow), figures[i].value, font(12, true), kInk,
         Qt::AlignRight | Qt::AlignVCenter);
    y += kRow;
  }

  QVector<std::pair<QString, qint64>> causes;
  for (auto it = r.missesByCause.begin(); it != r.missesByCause.end(); ++it) causes.push_back({causeTitle(it.key()), it.value()});
  std::stable_sort(causes.begin(), causes.end(), [](const auto& a, const auto& b) { return a.second > b.second; });
  sectionTitle(p, rightX, colY, rightW, QStringLiteral("Misses by cause"));
  bars(p, rightX, colY + 30, rightW, causes.mid(0, 8), r.workpieces, kBad, QStringLiteral("no misses"));
  QVector<std::pair<QString, qint64>> kinds;
  for (auto it = r.byKind.begin(); it != r.byKind.end(); ++it) kinds.push_back({it.key().isEmpty() ? QStringLiteral("(none)") : it.key(), it.value()});
  std::stable_sort(kinds.begin(), kinds.end(), [](const auto& a, const auto& b) { return a.second > b.second; });
  const double kindY = colY + 30 + std::max<double>(1.0, static_cast<double>(std::min<qsizetype>(causes.size(), 8))) * kRow + 24;
  sectionTitle(p, rightX, kindY, rightW, QStringLiteral("Picked by kind"));
  bars(p, rightX, kindY + 30, rightW, kinds.mid(0, 4), r.picked, kGood, QStringLiteral("nothing picked"));

  // Alarms.
  sectionTitle(p, x, kAlarmsTopFirst - 34, w,
               r.alarms.size() > kReportAlarmsFirstPage
                   ? QStringLiteral("Alarms (%1; continued on the next page)").arg(r.alarms.size())
                   : QStringLiteral("Alarms (%1)").arg(r.alarms.size()));
  if (r.alarms.isEmpty())
    text(p, QRectF(x, kAlarmsTopFirst, w, kRow), QStringLiteral("no alarms in this shift"), font(12), kMuted);
  else
    alarmTable(p, kAlarmsTopFirst, r.alarms, 0, kReportAlarmsFirstPage);
  footer(p, r, page, pages, context);
  p.restore();
}

QImage renderShiftReportImage(const history::ShiftReport& r, const ReportContext& context, double scale) {
  const int pages = shiftReportPageCount(r);
  constexpr double kGap = 8.0;
  const QSize size(static_cast<int>(std::ceil(kReportPageSize.width() * scale)),
                   static_cast<int>(std::ceil((kReportPageSize.height() * pages + kGap * (pages - 1)) * scale)));
  QImage image(size, QImage::Format_RGB32);
  image.fill(QColor(0x9a, 0xa0, 0xa8));  // the gap between pages
  QPainter p(&image);
  p.scale(scale, scale);
  for (int i = 0; i < pages; ++i) {
    p.save();
    p.translate(0, i * (kReportPageSize.height() + kGap));
    p.setClipRect(QRectF(QPointF(0, 0), kReportPageSize));
    paintShiftReportPage(p, r, i, context);
    p.restore();
  }
  p.end();
  return image;
}

bool writeShiftReportPdf(const history::ShiftReport& r, const QString& fileName, const ReportContext& context, QString* error) {
  QSaveFile file(fileName);
  if (!file.open(QIODevice::WriteOnly)) {
    if (error) *error = QStringLiteral("%1: %2").arg(fileName, file.errorString());
    return false;
  }
  {
    QPdfWriter pdf(&file);
    pdf.setPageSize(QPageSize(QPageSize::A4));
    pdf.setPageMargins(QMarginsF(0, 0, 0, 0));
    pdf.setResolution(96);
    pdf.setTitle(QStringLiteral("Shift report %1").arg(r.shift.name));
    pdf.setCreator(QStringLiteral("Pickline"));
    QPainter p;
    if (!p.begin(&pdf)) {
      if (error) *error = QStringLiteral("%1: the PDF writer could not start").arg(fileName);
      file.cancelWriting();
      return false;
    }
    const double s = std::min(pdf.width() / kReportPageSize.width(), pdf.height() / kReportPageSize.height());
    const int pages = shiftReportPageCount(r);
    for (int i = 0; i < pages; ++i) {
      if (i > 0) pdf.newPage();
      p.save();
      p.scale(s, s);
      paintShiftReportPage(p, r, i, context);
      p.restore();
    }
    p.end();
  }
  if (!file.commit()) {
    if (error) *error = QStringLiteral("%1: %2").arg(fileName, file.errorString());
    return false;
  }
  return true;
}

bool writeShiftReportPng(const history::ShiftReport& r, const QString& fileName, const ReportContext& context, QString* error) {
  const QImage image = renderShiftReportImage(r, context, 2.0);
  QSaveFile file(fileName);
  if (!file.open(QIODevice::WriteOnly) || !image.save(&file, "PNG") || !file.commit()) {
    if (error) *error = QStringLiteral("%1: %2").arg(fileName, file.errorString().isEmpty() ? QStringLiteral("PNG not written") : file.errorString());
    return false;
  }
  return true;
}

bool writeShiftReport(const history::ShiftReport& r, const QString& fileName, const ReportContext& context, QString* error) {
  if (fileName.endsWith(QLatin1String(".pdf"), Qt::CaseInsensitive)) return writeShiftReportPdf(r, fileName, context, error);
  return writeShiftReportPng(r, fileName, context, error);
}

}  // namespace pickline::gui
