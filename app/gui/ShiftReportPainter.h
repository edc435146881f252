#pragma once
//! \file The shift report drawn with QPainter (docs/history.md, "GUI"): one A4 portrait page with
//! the figures of history::ShiftReport (the numbers `pickline-cli history --report` prints; they
//! are computed once, in HistoryDatabase::shiftReport), bars of the misses by cause and the picks
//! by kind, and the shift's alarms; more alarms than fit continue on further pages. Written as
//! PDF (QPdfWriter, one PDF page per page) or PNG (QImage, the pages one below the other).
//! Files are written atomically (QSaveFile).

#include <QDateTime>
#include <QImage>
#include <QSizeF>
#include <QString>
#include <QVector>

#include "History.h"

class QPainter;

namespace pickline::gui {

//! One line of the report's figure table, as printed.
struct ReportFigure {
  QString label;  //!< "Availability (running / planned)"
  QString value;  //!< "37.5 %"
};

//! What the report says about where it comes from.
struct ReportContext {
  QString source;       //!< the history file
  QDateTime generated;  //!< when the report was drawn (default: now)
};

//! The page in logical units: A4 at 96 px per inch [px].
inline constexpr QSizeF kReportPageSize{794.0, 1123.0};
//! Alarm rows on the first page and on each further page.
inline constexpr int kReportAlarmsFirstPage = 18;
inline constexpr int kReportAlarmsPerPage = 44;

//! The figure table (labels and formatted values; formats in docs/history.md).
[[nodiscard]] QVector<ReportFigure> shiftReportFigures(const history::ShiftReport& report);
//! 1 + ceil(max(0, alarms - kReportAlarmsFirstPage) / kReportAlarmsPerPage).
[[nodiscard]] int shiftReportPageCount(const history::ShiftReport& report);
//! Paints page `page` (0-based) into the rectangle (0, 0, kReportPageSize) of `painter`.
void paintShiftReportPage(QPainter& painter, const history::ShiftReport& report, int page,
                          const ReportContext& context);
//! All pages one below the other (8 px gap), `scale` device pixels per logical pixel.
[[nodiscard]] QImage renderShiftReportImage(const history::ShiftReport& report, const ReportContext& context,
                                            double scale = 2.0);
//! Writes the report as PDF (".pdf") or PNG (anything else, normally ".png"); false with `error`.
bool writeShiftReport(const history::ShiftReport& report, const QString& fileName, const ReportContext& context,
                      QString* error);
bool writeShiftReportPdf(const history::ShiftReport& report, const QString& fileName, const ReportContext& context,
                         QString* error);
bool writeShiftReportPng(const history::ShiftReport& report, const QString& fileName, const ReportContext& context,
                         QString* error);

//! Seconds as h:mm:ss ("8:00:00"), rounded to the second.
[[nodiscard]] QString formatDuration(double seconds);

}  // namespace pickline::gui
