// The Camera tab: source bar, CameraView, status line; a worker thread that acquires
// (pickline_acquisition), detects (pickline_vision) and tracks (camera::Tracker) and posts each
// processed frame to the GUI thread. The view never detects; this panel never plans.
#include "CameraPanel.h"

#include <QFileDialog>
#include <QHBoxLayout>
#include <QLabel>
#include <QLineEdit>
#include <QMetaObject>
#include <QPushButton>
#include <QVBoxLayout>

#include <atomic>
#include <chrono>
#include <deque>
#include <functional>
#include <future>
#include <mutex>
#include <thread>
#include <utility>

#include "pickline/acquisition/frame_source.hpp"
#include "pickline/camera/calibration_json.hpp"
#include "pickline/camera/scene.hpp"
#include "pickline/camera/tracker.hpp"
#include "pickline/vision/detector.hpp"
#include "pickline/vision/image_io.hpp"
#include "pickline/widgets/CalibrationDialog.h"
#include "pickline/widgets/CameraView.h"

namespace pickline::gui {

namespace {
QString qstr(const std::string& s) { return QString::fromStdString(s); }
}  // namespace

struct CameraPanel::Private {
  CameraPanel* q{nullptr};
  widgets::CameraView* view{nullptr};
  QLineEdit* sourceEdit{nullptr};
  QPushButton* startButton{nullptr};
  QPushButton* stopButton{nullptr};
  QLabel* status{nullptr};
  QLabel* calState{nullptr};
  QPushButton* applyButton{nullptr};
  std::optional<camera::Calibration> calibration;
  std::optional<camera::Calibration> cellCalibration;  // the document cell's (/camera/calibration)
  double beltSpeed{100.0};
  std::thread worker;
  std::atomic<bool> stop{false};
  std::atomic<int> inFlight{0};  // results posted and not shown yet
  std::atomic<bool> running{false};
  quint64 shown{0};
  QString state{QStringLiteral("disconnected")};

  void setStatus(const QString& text) { status->setText(text); }
  [[nodiscard]] CalibrationState calibrationState() const {
    if (!calibration) return CalibrationState::None;
    return calibration == cellCalibration ? CalibrationState::Cell : CalibrationState::NotApplied;
  }
  void updateCalibrationState();
  void setState(const QString& s) {
    if (s == state) return;
    state = s;
    emit q->linkStateChanged(s);
  }
  void show(const std::shared_ptr<CameraFrameResult>& r);
  void run(std::unique_ptr<acquisition::FrameSource> source, std::optional<camera::Calibration> cal, double speed);
};

// The worker thread: grab -> detect -> track -> post. Frames arriving while the GUI still has two
// results to draw are tracked but not posted (the view shows the newest, tracking sees all).
void CameraPanel::Private::run(std::unique_ptr<acquisition::FrameSource> source, std::optional<camera::Calibration> cal,
                               double speed) {
  const vision::Detector detector({}, cal);
  camera::TrackerConfig tc;
  camera::Tracker tracker(tc);
  std::optional<double> t0;
  std::deque<std::int64_t> stamps;
  const auto post = [this](std::function<void()> f) { QMetaObject::invokeMethod(q, std::move(f), Qt::QueuedConnection); };
  QString lastState;
  while (!stop.load()) {
    auto g = source->grab(0.1);
    const QString st = QString::fromLatin1(acquisition::to_string(source->state()).data());
    if (st != lastState) {
      lastState = st;
      post([this, st] { setState(st); });
    }
    if (g.status == acquisition::GrabStatus::Lost || g.status == acquisition::GrabStatus::EndOfStream) {
      const QString why = g.status == acquisition::GrabStatus::Lost ? CameraPanel::tr("camera lost: %1").arg(qstr(g.error))
                                                                    : CameraPanel::tr("end of the stream");
      post([this, why, st] {
        setStatus(why);
        setState(st);
        running = false;
        startButton->setEnabled(true);
        stopButton->setEnabled(false);
      });
      break;
    }
    if (g.status == acquisition::GrabStatus::Error) {
      const QString why = qstr(g.error);
      post([this, why] { setStatus(why); });
      continue;
    }
    if (g.status != acquisition::GrabStatus::Frame) continue;
    auto r = std::make_shared<CameraFrameResult>();
    const auto began = std::chrono::steady_clock::now();
    auto det = detector.detect(g.frame.image.view());
    r->frameId = g.frame.frame_id;
    if (!det.ok()) {
      r->error = qstr(det.error.message);
    } else {
      const double t = g.frame.exposure_instant();
      if (!t0) t0 = t;
      const camera::BeltEncoderModel encoder{tc.counts_per_mm, speed, *t0, 0};
      camera::TrackerFrame tf;
      tf.frame_id = g.frame.frame_id;
      tf.exposure_time = t;
      tf.encoder_count = encoder.count_at(t);
      tf.detections = det.detections;
      auto up = tracker.update(tf);
      r->trackIds = std::move(up.track_ids);
      r->detections = std::move(det.detections);
    }
    r->processingMs = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - began).count();
    stamps.push_back(g.frame.timestamp_ns);
    if (stamps.size() > 31) stamps.pop_front();
    if (stamps.size() >= 2 && stamps.back() > stamps.front())
      r->frameRate = static_cast<double>(stamps.size() - 1) / (static_cast<double>(stamps.back() - stamps.front()) * 1e-9);
    r->image = std::move(g.frame.image);
    if (inFlight.load() >= 2) continue;
    ++inFlight;
    post([this, r] {
      --inFlight;
      show(r);
    });
  }
  source->close();
}

namespace {
QString describe(const camera::Calibration& c) {
  return CameraPanel::tr("%1 x %2 px, %3 view(s), RMS %4 px")
      .arg(c.image_width)
      .arg(c.image_height)
      .arg(c.views)
      .arg(c.rms_px, 0, 'f', 3);
}
}  // namespace

void CameraPanel::Private::updateCalibrationState() {
  QString text;
  QString color;
  switch (calibrationState()) {
    case CalibrationState::None:
      text = cellCalibration ? CameraPanel::tr("Calibration: none shown (the cell has one: %1)").arg(describe(*cellCalibration))
                             : CameraPanel::tr("Calibration: none (positions in pixels); the cell has none");
      break;
    case CalibrationState::Cell:
      text = CameraPanel::tr("Calibration: the cell's (/camera/calibration; %1)").arg(describe(*calibration));
      color = QStringLiteral("#1b6e20");
      break;
    case CalibrationState::NotApplied:
      text = CameraPanel::tr("Calibration: NOT applied to the cell (%1)%2")
                 .arg(describe(*calibration),
                      cellCalibration ? CameraPanel::tr("; the cell holds another one (%1)").arg(describe(*cellCalibration))
                                      : CameraPanel::tr("; the cell has none"));
      color = QStringLiteral("#9a5b00");
      break;
  }
  calState->setText(text);
  calState->setStyleSheet(color.isEmpty() ? QString() : QStringLiteral("QLabel { color: %1; }").arg(color));
  applyButton->setEnabled(calibrationState() == CalibrationState::NotApplied);
}

void CameraPanel::Private::show(const std::shared_ptr<CameraFrameResult>& r) {
  view->setFrame(r->image);
  view->setDetections(r->detections, r->trackIds);
  view->setStatistics(r->frameRate, r->processingMs);
  ++shown;
  if (!r->error.isEmpty())
    setStatus(CameraPanel::tr("frame %1: %2").arg(r->frameId).arg(r->error));
  else
    setStatus(CameraPanel::tr("frame %1: %2 detection(s)").arg(r->frameId).arg(r->detections.size()));
  emit q->frameShown();
}

CameraPanel::CameraPanel(QWidget* parent) : QWidget(parent), d(std::make_unique<Private>()) {
  d->q = this;
  auto* layout = new QVBoxLayout(this);
  layout->setContentsMargins(0, 0, 0, 0);
  layout->setSpacing(0);
  auto* bar = new QHBoxLayout;
  bar->setContentsMargins(8, 4, 8, 4);
  bar->addWidget(new QLabel(tr("Source:"), this));
  d->sourceEdit = new QLineEdit(QStringLiteral("gige:127.0.0.1"), this);
  d->sourceEdit->setObjectName(QStringLiteral("cameraSource"));
  d->sourceEdit->setToolTip(tr("gige:ADDRESS|DEVICE_ID (e.g. pickline-camera-sim), file:VIDEO, dir:FOLDER, usb:N"));
  bar->addWidget(d->sourceEdit, 1);
  d->startButton = new QPushButton(tr("Connect"), this);
  d->stopButton = new QPushButton(tr("Disconnect"), this);
  d->stopButton->setEnabled(false);
  auto* openButton = new QPushButton(tr("Open image…"), this);
  auto* calButton = new QPushButton(tr("Load calibration…"), this);
  auto* calibrateButton = new QPushButton(tr("Calibrate…"), this);
  for (auto* b : {d->startButton, d->stopButton, openButton, calButton, calibrateButton}) bar->addWidget(b);
  layout->addLayout(bar);
  // The calibration row: which calibration is shown, and whether the document's cell holds it.
  auto* calRow = new QHBoxLayout;
  calRow->setContentsMargins(8, 0, 8, 4);
  d->calState = new QLabel(this);
  d->calState->setObjectName(QStringLiteral("cameraCalibrationState"));
  d->calState->setTextInteractionFlags(Qt::TextSelectableByMouse);
  d->calState->setWordWrap(true);
  calRow->addWidget(d->calState, 1);
  d->applyButton = new QPushButton(tr("Apply to cell"), this);
  d->applyButton->setObjectName(QStringLiteral("applyCalibrationToCell"));
  d->applyButton->setToolTip(tr("Put the shown calibration into the document's cell (/camera/calibration): "
                                "File > Save writes it, Edit > Undo takes it back"));
  calRow->addWidget(d->applyButton);
  layout->addLayout(calRow);
  d->view = new widgets::CameraView(this);
  d->view->setObjectName(QStringLiteral("cameraView"));
  layout->addWidget(d->view, 1);
  d->status = new QLabel(tr("No frame: connect a camera or open an image. No calibration: positions in pixels."), this);
  d->status->setObjectName(QStringLiteral("cameraStatus"));
  d->status->setContentsMargins(8, 2, 8, 4);
  layout->addWidget(d->status);

  connect(d->applyButton, &QPushButton::clicked, this, [this] {
    if (d->calibration && d->calibrationState() == CalibrationState::NotApplied) emit applyToCellRequested(*d->calibration);
  });
  d->updateCalibrationState();
  connect(d->startButton, &QPushButton::clicked, this, [this] {
    QString error;
    if (!startSource(d->sourceEdit->text(), &error)) d->setStatus(error);
  });
  connect(d->stopButton, &QPushButton::clicked, this, [this] { stopSource(); });
  connect(openButton, &QPushButton::clicked, this, [this] {
    const QString f = QFileDialog::getOpenFileName(this, tr("Open camera image"), {},
                                                   tr("Images (*.png *.jpg *.jpeg *.bmp *.tif *.tiff *.pgm *.ppm)"));
    QString error;
    if (!f.isEmpty() && !openImage(f, &error)) d->setStatus(error);
  });
  connect(calButton, &QPushButton::clicked, this, [this] {
    const QString f = QFileDialog::getOpenFileName(this, tr("Load calibration"), {}, tr("Calibration (*.json)"));
    QString error;
    if (!f.isEmpty() && !loadCalibration(f, &error)) d->setStatus(error);
  });
  connect(calibrateButton, &QPushButton::clicked, this, [this] {
    widgets::CalibrationDialog dialog(this);
    connect(&dialog, &widgets::CalibrationDialog::calibrationAccepted, this,
            [this](const camera::Calibration& c) {
              setCalibration(c);
              d->setStatus(tr("calibration from the dialog: %1, not applied to the cell yet").arg(describe(c)));
            });
    dialog.exec();
  });
}

CameraPanel::~CameraPanel() { stopSource(); }

widgets::CameraView* CameraPanel::view() const { return d->view; }

bool CameraPanel::openImage(const QString& path, QString* error) {
  const auto loaded = vision::load_image(path.toStdString());
  const auto fail = [&](const QString& why) {
    if (error) *error = why;
    return false;
  };
  if (!loaded.ok()) return fail(qstr(loaded.error.message));
  // The calibration only applies to images of its size; another image is shown in pixels.
  std::optional<camera::Calibration> cal = d->calibration;
  if (cal && (cal->image_width != loaded.image.width || cal->image_height != loaded.image.height)) cal.reset();
  const vision::Detector detector({}, cal);
  const auto det = detector.detect(loaded.image.view());
  if (!det.ok()) return fail(qstr(det.error.message));
  d->view->setCalibration(cal);
  d->view->setFrame(loaded.image);
  d->view->setDetections(det.detections);
  d->view->setStatistics(0.0, det.ms);
  d->setStatus(tr("%1: %2 detection(s)%3")
                   .arg(path)
                   .arg(det.detections.size())
                   .arg(cal || !d->calibration ? QString() : tr(" (calibration is for another image size: pixels)")));
  return true;
}

bool CameraPanel::loadCalibration(const QString& path, QString* error) {
  const auto r = camera::load_calibration_file(path.toStdString());
  if (!r.ok()) {
    if (error) *error = qstr(r.error.field.empty() ? r.error.message : r.error.field + ": " + r.error.message);
    return false;
  }
  setCalibration(r.calibration);
  d->setStatus(tr("calibration %1: %2 x %3 px, RMS %4 px").arg(path).arg(r.calibration.image_width)
                   .arg(r.calibration.image_height).arg(r.calibration.rms_px, 0, 'f', 3));
  return true;
}

void CameraPanel::setCalibration(const std::optional<camera::Calibration>& calibration) {
  d->calibration = calibration;
  d->view->setCalibration(calibration);
  d->updateCalibrationState();
}

const std::optional<camera::Calibration>& CameraPanel::calibration() const { return d->calibration; }

void CameraPanel::setCellCalibration(const std::optional<camera::Calibration>& calibration, bool edited) {
  const std::optional<camera::Calibration> old = std::exchange(d->cellCalibration, calibration);
  if (calibration)
    setCalibration(calibration);
  else if (!edited && old && d->calibration == old)
    setCalibration(std::nullopt);  // the previous document's calibration is not this one's
  else
    d->updateCalibrationState();
}

const std::optional<camera::Calibration>& CameraPanel::cellCalibration() const { return d->cellCalibration; }
CameraPanel::CalibrationState CameraPanel::calibrationState() const { return d->calibrationState(); }
QString CameraPanel::calibrationStateText() const { return d->calState->text(); }
QPushButton* CameraPanel::applyButton() const { return d->applyButton; }

void CameraPanel::showApplyError(const QString& message) {
  d->calState->setText(message);
  d->calState->setStyleSheet(QStringLiteral("QLabel { color: #b00020; }"));
}

void CameraPanel::setBeltSpeed(double mmPerS) {
  if (mmPerS > 0.0) d->beltSpeed = mmPerS;
}

bool CameraPanel::startSource(const QString& spec, QString* error) {
  stopSource();
  std::string why;
  const auto parsed = acquisition::SourceSpec::parse(spec.toStdString(), &why);
  if (!parsed) {
    if (error) *error = tr("source: %1").arg(qstr(why));
    return false;
  }
  d->sourceEdit->setText(spec);
  // The source is opened, used and closed on the worker thread (FrameSource is single-threaded).
  std::promise<Validation> opened;
  auto openedFuture = opened.get_future();
  d->stop = false;
  d->inFlight = 0;
  d->shown = 0;
  d->worker = std::thread([this, spec = *parsed, cal = d->calibration, speed = d->beltSpeed,
                           opened = std::move(opened)]() mutable {
    auto source = acquisition::make_source(spec);
    auto v = source->open();
    const bool ok = v.ok();
    opened.set_value(std::move(v));
    if (ok) d->run(std::move(source), cal, speed);
  });
  const Validation v = openedFuture.get();
  if (!v.ok()) {
    d->worker.join();
    if (error) *error = qstr(v.message);
    d->setState(QStringLiteral("disconnected"));
    return false;
  }
  d->running = true;
  d->view->setCalibration(d->calibration);
  d->setState(QStringLiteral("connected"));
  d->setStatus(tr("%1: connected").arg(spec));
  d->startButton->setEnabled(false);
  d->stopButton->setEnabled(true);
  return true;
}

void CameraPanel::stopSource() {
  d->stop = true;
  if (d->worker.joinable()) d->worker.join();
  // Results still queued refer to this panel only; they are harmless after the join.
  if (d->running) d->setStatus(tr("disconnected"));
  d->running = false;
  d->setState(QStringLiteral("disconnected"));
  d->startButton->setEnabled(true);
  d->stopButton->setEnabled(false);
}

bool CameraPanel::isRunning() const { return d->running; }
quint64 CameraPanel::framesShown() const { return d->shown; }
QString CameraPanel::linkState() const { return d->state; }
QString CameraPanel::statusText() const { return d->status->text(); }

}  // namespace pickline::gui
