// The selected method's result in a box at the top right, and the scene's message (an invalid
// input) in a red box at the bottom.
#include <QObject>
#include <QPainter>

#include "MethodStyle.h"
#include "workspace/WorkspaceLayer.h"

namespace pickline::widgets::workspace {

namespace {

class StatusLayer final : public WorkspaceLayer {
 public:
  void paint(QPainter& p, const LayerContext& ctx) const override {
    p.setFont(ctx.font);
    const double width = ctx.bounds.width(), height = ctx.bounds.height();
    QString status;
    if (ctx.scene.tracking) {
      const TrackingOverlay& t = *ctx.scene.tracking;
      status = t.planned ? QObject::tr("tracking pick: meet T_m = %1 s, grip %2 s, follow %3 s, done %4 s")
                               .arg(t.meetTime, 0, 'f', 3)
                               .arg(t.gripStart, 0, 'f', 3)
                               .arg(t.leaveStart - t.meetTime, 0, 'f', 3)
                               .arg(t.duration, 0, 'f', 3)
                         : QObject::tr("tracking pick: %1").arg(QString::fromStdString(t.reason));
    } else if (const auto* sel = ctx.prediction(ctx.scene.selected)) {
      if (sel->reachable)
        status = QObject::tr("%1: T = %2 s = move %3 s + %4  ·  part %5, interval %6  ·  %7")
                     .arg(style::methodLabel(sel->method))
                     .arg(sel->pick_time, 0, 'f', 3)
                     .arg(sel->t_total, 0, 'f', 3)
                     .arg(sel->wait_time > 5e-4
                              ? QObject::tr("WAIT %1 s at the area's edge").arg(sel->wait_time, 0, 'f', 3)
                              : QObject::tr("no wait"))
                     .arg(partName(sel->part))
                     .arg(sel->interval)
                     .arg(QString::fromStdString(trajectoryCaseText(sel->trajectory_case)));
      else
        status = QObject::tr("%1: %2").arg(style::methodLabel(sel->method),
                                           QString::fromStdString(std::string(sel->reason())));
    }
    if (!status.isEmpty()) {
      const QRectF tr = p.fontMetrics().boundingRect(status).adjusted(-8, -4, 8, 4);
      const QRectF box(width - tr.width() - 10, 10, tr.width(), tr.height());
      p.setPen(QPen(QColor(0xb0, 0xb0, 0xb0), 1));
      p.setBrush(QColor(255, 255, 255, 230));
      p.drawRoundedRect(box, 4, 4);
      p.setPen(QColor(0x20, 0x20, 0x20));
      p.drawText(box, Qt::AlignCenter, status);
    }
    // Stale: an input is invalid; what is drawn is the last valid state.
    if (!ctx.scene.stale.empty()) {
      const QString msg = QObject::tr("STALE — shows the last valid input. %1").arg(QString::fromStdString(ctx.scene.stale));
      const QRectF tr = p.fontMetrics()
                            .boundingRect(QRect(0, 0, static_cast<int>(width * 0.55), 200), Qt::TextWordWrap, msg)
                            .adjusted(-8, -4, 8, 4);
      const QRectF box(10, 10, tr.width(), tr.height());
      p.setPen(QPen(QColor(0xd0, 0x90, 0x20), 1.5));
      p.setBrush(QColor(0xff, 0xf0, 0xc8, 245));
      p.drawRoundedRect(box, 4, 4);
      p.setPen(QColor(0x80, 0x50, 0x00));
      p.drawText(box.adjusted(8, 4, -8, -4), Qt::AlignLeft | Qt::TextWordWrap, msg);
    }
    // Infeasible: why the shown pick cannot be executed.
    if (!ctx.scene.problems.empty()) {
      QStringList lines;
      for (const auto& s : ctx.scene.problems) lines << QStringLiteral("✗ ") + QString::fromStdString(s);
      const QString msg = QObject::tr("Not executable:\n") + lines.join(QLatin1Char('\n'));
      const QRectF tr = p.fontMetrics()
                            .boundingRect(QRect(0, 0, static_cast<int>(width * 0.5), 400), Qt::TextWordWrap, msg)
                            .adjusted(-8, -4, 8, 4);
      const QRectF box(10, height - tr.height() - 40, tr.width(), tr.height());
      p.setPen(QPen(QColor(0xc0, 0x10, 0x10), 1.5));
      p.setBrush(QColor(0xfd, 0xe8, 0xe8, 245));
      p.drawRoundedRect(box, 4, 4);
      p.setPen(QColor(0xa4, 0x00, 0x00));
      p.drawText(box.adjusted(8, 4, -8, -4), Qt::AlignLeft | Qt::TextWordWrap, msg);
    }
    if (!ctx.scene.message.empty()) {
      const QString msg = QString::fromStdString(ctx.scene.message);
      const QRectF tr =
          p.fontMetrics()
              .boundingRect(QRect(0, 0, static_cast<int>(width) - 60, 200), Qt::TextWordWrap, msg)
              .adjusted(-8, -4, 8, 4);
      const QRectF box((width - tr.width()) / 2, height - tr.height() - 40, tr.width(), tr.height());
      p.setPen(QPen(QColor(0xe0, 0xa0, 0xa0), 1));
      p.setBrush(QColor(0xfd, 0xe8, 0xe8, 240));
      p.drawRoundedRect(box, 4, 4);
      p.setPen(QColor(0xa4, 0x00, 0x00));
      p.drawText(box.adjusted(8, 4, -8, -4), Qt::AlignCenter | Qt::TextWordWrap, msg);
    }
  }
};

}  // namespace

std::unique_ptr<WorkspaceLayer> makeStatusLayer() { return std::make_unique<StatusLayer>(); }

}  // namespace pickline::widgets::workspace
