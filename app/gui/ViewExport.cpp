#include "ViewExport.h"

#include <QFileInfo>
#include <QPainter>
#include <QSaveFile>
#include <QSvgGenerator>
#include <QTextStream>
#include <QWidget>

#include "pickline/cell/frames.hpp"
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
  if (door && plan.isTracking() && plan.tracking.planned()) {
    // The tracking pick: every axis as the core gives it (belt frame, x along the belt's travel) at
    // the plots' samples, the tool's x, y in the cell frame and the phase.
    const auto& t = plan.tracking;
    const cell::BeltFrame frame = cell::belt_frame(plan.cell.conveyor);
    const auto data = widgets::trackingPlotData(t, plan.parameters.samplePeriod);
    out << "t_s,x_mm,y_mm,z_mm,vx_mm_s,vy_mm_s,vz_mm_s,ax_mm_s2,ay_mm_s2,az_mm_s2,jx_mm_s3,jy_mm_s3,jz_mm_s3,"
           "x_cell_mm,y_cell_mm,phase\n";
    out.setRealNumberPrecision(10);
    for (const auto& x : data.samples) {
      const auto s = t.at(x.t);
      const auto c = frame.to_cell(pick::Point2{s.x, s.y}, s.z);
      const char* phase = "rise";
      for (const auto& ph : data.phases)
        if (x.t >= ph.start && ph.end > ph.start) phase = ph.label.c_str();
      out << x.t << ',' << s.x << ',' << s.y << ',' << s.z << ',' << s.vx << ',' << s.vy << ',' << s.vz << ',' << s.ax
          << ',' << s.ay << ',' << s.az << ',' << s.jx << ',' << s.jy << ',' << s.jz << ',' << c.x << ',' << c.y << ','
          << phase << '\n';
    }
    out.flush();
    return out.status() == QTextStream::Ok && f.commit();
  }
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
