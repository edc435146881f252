#include "pickline/widgets/CameraView.h"

#include <QMouseEvent>
#include <QPainter>
#include <QPainterPath>

#include <algorithm>
#include <cmath>

#include "pickline/camera/workpiece_geometry.hpp"
#include "pickline/vision/image_io.hpp"

namespace pickline::widgets {

namespace {

QColor kindColor(const std::optional<sim::WorkpieceKind>& k) {
  if (!k) return {0xff, 0xa6, 0x00};
  switch (*k) {
    case sim::WorkpieceKind::WhiteRound: return {0xf0, 0xf0, 0xf0};
    case sim::WorkpieceKind::GreenRound: return {0x4c, 0xd9, 0x64};
    case sim::WorkpieceKind::PcbCable: return {0xff, 0xc1, 0x4d};
    case sim::WorkpieceKind::RedSquare: return {0xff, 0x5a, 0x5a};
    case sim::WorkpieceKind::BlueTriangle: return {0x5a, 0x9b, 0xff};
  }
  return Qt::yellow;
}

QString qstr(std::string_view s) { return QString::fromLatin1(s.data(), static_cast<qsizetype>(s.size())); }

}  // namespace

struct CameraView::Private {
  camera::Image frame;
  QImage image;  // the frame as a QImage (shares nothing with `frame`)
  QString message;
  std::vector<camera::Detection> detections;
  std::vector<std::optional<std::uint64_t>> trackIds;
  std::optional<camera::Calibration> calibration;
  std::optional<camera::PixelMapping> mapping;
  double frameRate{0.0};
  double processingMs{0.0};
  bool haveStatistics{false};
  double gridSpacing{10.0};
  bool showContours{true}, showLabels{true}, showGrid{true};

  // Frame -> widget: scale and offset (letterboxed).
  double scale(const QWidget* w) const {
    if (image.isNull()) return 1.0;
    return std::min(w->width() / static_cast<double>(image.width()), w->height() / static_cast<double>(image.height()));
  }
  QPointF offset(const QWidget* w) const {
    const double s = scale(w);
    return {(w->width() - s * image.width()) / 2.0, (w->height() - s * image.height()) / 2.0};
  }
};

CameraView::CameraView(QWidget* parent) : QWidget(parent), d(std::make_unique<Private>()) {
  setMouseTracking(true);
  setAttribute(Qt::WA_OpaquePaintEvent);
  setMinimumSize(minimumSizeHint());
}

CameraView::~CameraView() = default;

void CameraView::setFrame(const camera::Image& frame) {
  d->frame = frame;
  d->message.clear();
  if (frame.empty()) {
    d->image = QImage();
    d->message = tr("no frame");
  } else if (frame.format == camera::PixelFormat::Mono8) {
    d->image = QImage(frame.data.data(), frame.width, frame.height, static_cast<qsizetype>(frame.stride()), QImage::Format_Grayscale8).copy();
  } else if (frame.format == camera::PixelFormat::Rgb8) {
    d->image = QImage(frame.data.data(), frame.width, frame.height, static_cast<qsizetype>(frame.stride()), QImage::Format_RGB888).copy();
  } else {
    d->image = QImage();
    d->message = tr("cannot show pixel format %1").arg(qstr(camera::to_string(frame.format)));
  }
  emit frameChanged();
  update();
}

bool CameraView::openImage(const QString& path, QString* error) {
  const auto loaded = vision::load_image(path.toStdString());
  if (!loaded.ok()) {
    if (error) *error = QString::fromStdString(loaded.error.message);
    return false;
  }
  setDetections({});
  setFrame(loaded.image);
  return true;
}

const camera::Image& CameraView::frame() const { return d->frame; }

void CameraView::setDetections(const std::vector<camera::Detection>& detections,
                               const std::vector<std::optional<std::uint64_t>>& trackIds) {
  d->detections = detections;
  d->trackIds = trackIds;
  d->trackIds.resize(detections.size());
  emit detectionsChanged();
  update();
}

const std::vector<camera::Detection>& CameraView::detections() const { return d->detections; }

void CameraView::setCalibration(const std::optional<camera::Calibration>& calibration) {
  d->calibration = calibration;
  d->mapping.reset();
  if (calibration && calibration->validate().ok()) d->mapping.emplace(*calibration);
  emit calibrationChanged();
  update();
}

const std::optional<camera::Calibration>& CameraView::calibration() const { return d->calibration; }

void CameraView::setStatistics(double frameRate, double processingMs) {
  d->frameRate = frameRate;
  d->processingMs = processingMs;
  d->haveStatistics = true;
  update();
}

void CameraView::setGridSpacing(double mm) {
  if (mm > 0 && std::isfinite(mm)) d->gridSpacing = mm;
  update();
}

void CameraView::setOverlaysVisible(bool contours, bool labels, bool grid) {
  d->showContours = contours;
  d->showLabels = labels;
  d->showGrid = grid;
  update();
}

QPointF CameraView::mapFromImage(camera::PixelPoint p) const {
  const double s = d->scale(this);
  const QPointF o = d->offset(this);
  // Pixel centres at integer coordinates: pixel (0, 0) covers [0, 1) on screen before scaling.
  return {o.x() + (p.u + 0.5) * s, o.y() + (p.v + 0.5) * s};
}

camera::PixelPoint CameraView::mapToImage(QPointF w) const {
  const double s = d->scale(this);
  const QPointF o = d->offset(this);
  return {(w.x() - o.x()) / s - 0.5, (w.y() - o.y()) / s - 0.5};
}

QVector<CameraView::OverlayItem> CameraView::overlayItems() const {
  QVector<OverlayItem> out;
  for (std::size_t i = 0; i < d->detections.size(); ++i) {
    const auto& det = d->detections[i];
    OverlayItem item;
    item.kind = qstr(camera::kind_name(det.kind));
    if (d->trackIds[i]) item.trackId = static_cast<quint64>(*d->trackIds[i]);
    item.partial = det.partial;
    item.anchor = mapFromImage(det.centroid_px);
    for (const auto& p : det.contour) item.contour << mapFromImage(p);
    QString text = item.kind;
    if (item.trackId) text += QStringLiteral(" #%1").arg(*item.trackId);
    if (det.partial) text += tr(" (partial)");
    if (det.calibrated)
      text += QStringLiteral("\n%1, %2 mm").arg(det.position.x, 0, 'f', 1).arg(det.position.y, 0, 'f', 1);
    else
      text += QStringLiteral("\n%1, %2 px").arg(det.centroid_px.u, 0, 'f', 1).arg(det.centroid_px.v, 0, 'f', 1);
    if (det.calibrated && det.shape != camera::Shape::Round && det.shape != camera::Shape::Other)
      text += QStringLiteral("  %1\u00b0").arg(det.angle * 180.0 / 3.14159265358979323846, 0, 'f', 1);
    item.label = text;
    out << item;
  }
  return out;
}

QVector<CameraView::GridLine> CameraView::gridLines() const {
  QVector<GridLine> out;
  if (!d->mapping || d->image.isNull()) return out;
  const double W = d->image.width(), H = d->image.height();
  // Belt extent of the image: its border mapped to the belt.
  double xmin = 1e300, xmax = -1e300, ymin = 1e300, ymax = -1e300;
  for (int i = 0; i <= 20; ++i) {
    const double f = i / 20.0;
    for (const camera::PixelPoint p : {camera::PixelPoint{f * (W - 1), 0}, {f * (W - 1), H - 1}, {0, f * (H - 1)}, {W - 1, f * (H - 1)}}) {
      if (const auto b = d->mapping->to_belt(p)) {
        xmin = std::min(xmin, b->x), xmax = std::max(xmax, b->x);
        ymin = std::min(ymin, b->y), ymax = std::max(ymax, b->y);
      }
    }
  }
  if (!(xmax > xmin) || !(ymax > ymin)) return out;
  const double g = d->gridSpacing;
  if ((xmax - xmin) / g > 400 || (ymax - ymin) / g > 400) return out;  // too dense to draw
  const QRectF frameRect(mapFromImage({-0.5, -0.5}), mapFromImage({W - 0.5, H - 0.5}));
  auto line = [&](bool constantX, double value) {
    GridLine l;
    l.constantX = constantX;
    l.value = value;
    const double lo = constantX ? ymin : xmin, hi = constantX ? ymax : xmax;
    for (int i = 0; i <= 40; ++i) {
      const double t = lo + (hi - lo) * i / 40.0;
      const camera::BeltPoint b = constantX ? camera::BeltPoint{value, t} : camera::BeltPoint{t, value};
      if (const auto px = d->mapping->to_pixel(b)) {
        const QPointF w = mapFromImage(*px);
        if (frameRect.adjusted(-1, -1, 1, 1).contains(w)) l.points << w;
      }
    }
    if (l.points.size() >= 2) out << l;
  };
  for (double x = std::ceil(xmin / g) * g; x <= xmax; x += g) line(true, x);
  for (double y = std::ceil(ymin / g) * g; y <= ymax; y += g) line(false, y);
  return out;
}

QString CameraView::statisticsText() const {
  QString s;
  if (d->haveStatistics) s = QStringLiteral("%1 fps  %2 ms").arg(d->frameRate, 0, 'f', 1).arg(d->processingMs, 0, 'f', 1);
  if (!d->image.isNull()) {
    if (!s.isEmpty()) s += QStringLiteral("  ");
    s += tr("%n workpiece(s)", nullptr, static_cast<int>(d->detections.size()));
    s += d->mapping ? tr("  calibrated") : tr("  uncalibrated (px)");
  }
  return s;
}

void CameraView::paintEvent(QPaintEvent*) {
  QPainter p(this);
  p.fillRect(rect(), QColor(0x20, 0x22, 0x25));
  if (d->image.isNull()) {
    p.setPen(QColor(0xc8, 0xc8, 0xc8));
    p.drawText(rect(), Qt::AlignCenter, d->message.isEmpty() ? tr("no camera frame") : d->message);
    return;
  }
  p.setRenderHint(QPainter::SmoothPixmapTransform);
  p.drawImage(QRectF(mapFromImage({-0.5, -0.5}), mapFromImage({d->image.width() - 0.5, d->image.height() - 0.5})), d->image);
  p.setRenderHint(QPainter::Antialiasing);
  if (d->showGrid) {
    p.setPen(QPen(QColor(0x40, 0xc0, 0xff, 90), 1.0));
    for (const auto& l : gridLines()) p.drawPolyline(l.points);
  }
  const auto items = overlayItems();
  for (std::size_t i = 0; i < static_cast<std::size_t>(items.size()); ++i) {
    const auto& item = items[static_cast<qsizetype>(i)];
    const QColor c = kindColor(d->detections[i].kind);
    if (d->showContours && item.contour.size() >= 2) {
      p.setPen(QPen(c, item.partial ? 1.0 : 2.0, item.partial ? Qt::DashLine : Qt::SolidLine));
      p.setBrush(Qt::NoBrush);
      p.drawPolygon(item.contour);
    }
    p.setPen(QPen(c, 2.0));
    p.drawLine(item.anchor + QPointF(-5, 0), item.anchor + QPointF(5, 0));
    p.drawLine(item.anchor + QPointF(0, -5), item.anchor + QPointF(0, 5));
    if (d->showLabels) {
      const QRectF box = item.contour.isEmpty() ? QRectF(item.anchor, QSizeF(1, 1)) : item.contour.boundingRect();
      const QRectF textRect = p.fontMetrics().boundingRect(QRect(0, 0, 400, 100), Qt::AlignLeft, item.label);
      // Right of the outline, or left of it when that would leave the widget; never above or below it.
      QPointF at(box.right() + 6, box.top());
      if (at.x() + textRect.width() + 3 > width()) at.setX(box.left() - 6 - textRect.width());
      at.setX(std::clamp(at.x(), 3.0, std::max(3.0, width() - textRect.width() - 3.0)));
      at.setY(std::clamp(at.y(), 2.0, std::max(2.0, height() - textRect.height() - 2.0)));
      p.fillRect(QRectF(at, textRect.size()).adjusted(-3, -2, 3, 2), QColor(0, 0, 0, 150));
      p.setPen(c);
      p.drawText(QRectF(at, textRect.size()), Qt::AlignLeft, item.label);
    }
  }
  const QString stats = statisticsText();
  if (!stats.isEmpty()) {
    const QRectF textRect = p.fontMetrics().boundingRect(stats);
    const QRectF box(8, 8, textRect.width() + 12, textRect.height() + 8);
    p.fillRect(box, QColor(0, 0, 0, 170));
    p.setPen(QColor(0xe8, 0xe8, 0xe8));
    p.drawText(box, Qt::AlignCenter, stats);
  }
}

void CameraView::mouseMoveEvent(QMouseEvent* event) {
  if (d->image.isNull()) return;
  const auto px = mapToImage(event->position());
  std::optional<camera::BeltPoint> belt;
  if (d->mapping) belt = d->mapping->to_belt(px);
  emit pixelHovered(px, belt);
}

}  // namespace pickline::widgets
