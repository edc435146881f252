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
    if (const auto* sel = ctx.prediction(ctx.scene.selected)) {
      if (sel->reachable)
        status = QObject::tr("%1: T = %2 s (T_total %3 s, wait %4 s)  part %5  interval %6  case %7")
                     .arg(style::methodLabel(sel->method))
                     .arg(sel->pick_time, 0, 'f', 3)
                     .arg(sel->t_total, 0, 'f', 3)
                     .arg(sel->wait_time, 0, 'f', 3)
                     .arg(partName(sel->part))
                     .arg(sel->interval)
                     .arg(QString::fromLatin1(pick::to_string(sel->trajectory_case).data()));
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
