#include "ViewExport.h"

#include <QFileInfo>
#include <QPainter>
#include <QSaveFile>
#include <QSvgGenerator>
#include <QTextStream>
#include <QWidget>

#include "pickline/widgets/ProfilePlotData.h"

namespace pickline::gui {

bool renderWidgetToFile(QWidget* w, const QString& fileName) {
  if (!w) return false;
  const bool svg = QFileInfo(fileName).suffix().compare(QStringLiteral("svg"), Qt::CaseInsensitive) == 0;
  if (svg) {
    QSvgGenerator gen;
    gen.setFileName(fileName);
    gen.setSize(w->size());
    gen.setViewBox(QRect(QPoint(0, 0), w->size()));
    gen.setTitle(QStringLiteral("Pickline"));
    QPainter painter;
    if (!painter.begin(&gen)) return false;
    w->render(&painter, QPoint(), QRegion(), QWidget::DrawChildren);
    return painter.end();
  }
  return w->grab().save(fileName);
}

bool writeProfileCsv(const QString& fileName, const WorkbenchPlan& plan, bool door) {
  QSaveFile f(fileName);
  if (!f.open(QIODevice::WriteOnly | QIODevice::Text)) return false;
  QTextStream out(&f);
  const auto& samples = door ? plan.doorSamples : plan.levelSamples;
  const auto moves = widgets::doorPathMoves(plan.doorPath);
  out << "t_s,j_mm_s3,a_mm_s2,v_mm_s,s_mm" << (door ? ",x_mm,y_mm,z_mm,move" : "") << "\n";
  out.setRealNumberPrecision(10);
  if (samples) {
    for (const auto& s : *samples) {
      out << s.t << ',' << s.j << ',' << s.a << ',' << s.v << ',' << s.s;
      if (door) {
        const auto p = plan.doorPath.at(s.t);
        const char* move = "up";
        for (const auto& m : moves)
          if (s.t >= m.timeOffset) move = m.label.c_str();
        out << ',' << p.x << ',' << p.y << ',' << p.z << ',' << move;
      }
      out << '\n';
    }
  }
  out.flush();
  return out.status() == QTextStream::Ok && f.commit();
}

}  // namespace pickline::gui
