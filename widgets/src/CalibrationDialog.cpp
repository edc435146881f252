#include "pickline/widgets/CalibrationDialog.h"

#include <QDialogButtonBox>
#include <QDoubleSpinBox>
#include <QFileDialog>
#include <QFileInfo>
#include <QFormLayout>
#include <QHBoxLayout>
#include <QLabel>
#include <QListWidget>
#include <QPushButton>
#include <QSpinBox>
#include <QVBoxLayout>

#include <cmath>
#include <numbers>

#include "pickline/camera/calibration_json.hpp"
#include "pickline/vision/calibrate.hpp"
#include "pickline/vision/image_io.hpp"
#include "pickline/widgets/CameraView.h"

namespace pickline::widgets {

struct CalibrationDialog::Private {
  QListWidget* list{nullptr};
  QSpinBox* cols{nullptr};
  QSpinBox* rows{nullptr};
  QDoubleSpinBox* square{nullptr};
  QDoubleSpinBox* poseX{nullptr};
  QDoubleSpinBox* poseY{nullptr};
  QDoubleSpinBox* poseAngle{nullptr};
  QLabel* result{nullptr};
  QPushButton* saveButton{nullptr};
  QDialogButtonBox* buttons{nullptr};
  CameraView* preview{nullptr};
  std::optional<camera::Calibration> calibration;
  QString resultText, errorText;
};

CalibrationDialog::CalibrationDialog(QWidget* parent) : QDialog(parent), d(std::make_unique<Private>()) {
  setWindowTitle(tr("Camera calibration"));
  auto* layout = new QHBoxLayout(this);
  auto* left = new QVBoxLayout;
  layout->addLayout(left, 0);
  d->preview = new CameraView(this);
  layout->addWidget(d->preview, 1);

  d->list = new QListWidget(this);
  d->list->setToolTip(tr("Checkerboard images; the first is the reference view (the board lying on the belt)"));
  left->addWidget(new QLabel(tr("Images (first = reference view on the belt):"), this));
  left->addWidget(d->list);
  auto* listButtons = new QHBoxLayout;
  auto* add = new QPushButton(tr("Add..."), this);
  auto* remove = new QPushButton(tr("Remove"), this);
  listButtons->addWidget(add);
  listButtons->addWidget(remove);
  left->addLayout(listButtons);

  auto* form = new QFormLayout;
  d->cols = new QSpinBox(this);
  d->cols->setRange(2, 200);
  d->cols->setValue(9);
  d->rows = new QSpinBox(this);
  d->rows->setRange(2, 200);
  d->rows->setValue(7);
  d->square = new QDoubleSpinBox(this);
  d->square->setRange(0.1, 1000.0);
  d->square->setDecimals(2);
  d->square->setValue(20.0);
  d->square->setSuffix(QStringLiteral(" mm"));
  d->poseX = new QDoubleSpinBox(this);
  d->poseY = new QDoubleSpinBox(this);
  for (auto* s : {d->poseX, d->poseY}) {
    s->setRange(-1e6, 1e6);
    s->setDecimals(2);
    s->setSuffix(QStringLiteral(" mm"));
  }
  d->poseAngle = new QDoubleSpinBox(this);
  d->poseAngle->setRange(-180.0, 180.0);
  d->poseAngle->setDecimals(2);
  d->poseAngle->setSuffix(QStringLiteral("\u00b0"));
  form->addRow(tr("Inner corners (columns)"), d->cols);
  form->addRow(tr("Inner corners (rows)"), d->rows);
  form->addRow(tr("Square size"), d->square);
  form->addRow(tr("Board origin on the belt, x"), d->poseX);
  form->addRow(tr("Board origin on the belt, y"), d->poseY);
  form->addRow(tr("Board x axis on the belt"), d->poseAngle);
  left->addLayout(form);

  auto* run = new QPushButton(tr("Calibrate"), this);
  left->addWidget(run);
  d->result = new QLabel(this);
  d->result->setWordWrap(true);
  d->result->setTextInteractionFlags(Qt::TextSelectableByMouse);
  left->addWidget(d->result);
  d->saveButton = new QPushButton(tr("Save calibration..."), this);
  d->saveButton->setEnabled(false);
  left->addWidget(d->saveButton);
  d->buttons = new QDialogButtonBox(QDialogButtonBox::Ok | QDialogButtonBox::Cancel, this);
  d->buttons->button(QDialogButtonBox::Ok)->setEnabled(false);
  left->addWidget(d->buttons);

  connect(add, &QPushButton::clicked, this, [this] {
    const QStringList files = QFileDialog::getOpenFileNames(this, tr("Checkerboard images"), QString(),
                                                            tr("Images (*.png *.jpg *.jpeg *.bmp *.tif *.tiff *.pgm *.ppm)"));
    if (!files.isEmpty()) setImages(images() + files);
  });
  connect(remove, &QPushButton::clicked, this, [this] {
    delete d->list->takeItem(d->list->currentRow());
  });
  connect(run, &QPushButton::clicked, this, [this] { runCalibration(); });
  connect(d->saveButton, &QPushButton::clicked, this, [this] {
    const QString path = QFileDialog::getSaveFileName(this, tr("Save calibration"), QStringLiteral("calibration.json"),
                                                      tr("Calibration (*.json)"));
    if (!path.isEmpty()) saveCalibration(path);
  });
  connect(d->buttons, &QDialogButtonBox::accepted, this, [this] {
    if (d->calibration) emit calibrationAccepted(*d->calibration);
    accept();
  });
  connect(d->buttons, &QDialogButtonBox::rejected, this, &QDialog::reject);
}

CalibrationDialog::~CalibrationDialog() = default;

void CalibrationDialog::setImages(const QStringList& paths) {
  d->list->clear();
  d->list->addItems(paths);
  if (!paths.isEmpty()) {
    QString error;
    if (!d->preview->openImage(paths.front(), &error)) d->result->setText(error);
  }
}

QStringList CalibrationDialog::images() const {
  QStringList out;
  for (int i = 0; i < d->list->count(); ++i) out << d->list->item(i)->text();
  return out;
}

void CalibrationDialog::setPattern(int cols, int rows, double squareMm) {
  d->cols->setValue(cols);
  d->rows->setValue(rows);
  d->square->setValue(squareMm);
}

void CalibrationDialog::setBoardPose(double xMm, double yMm, double angleDeg) {
  d->poseX->setValue(xMm);
  d->poseY->setValue(yMm);
  d->poseAngle->setValue(angleDeg);
}

bool CalibrationDialog::runCalibration() {
  d->calibration.reset();
  d->errorText.clear();
  d->resultText.clear();
  std::vector<camera::Image> loaded;
  std::vector<vision::CalibrationView> views;
  const QStringList paths = images();
  for (const QString& path : paths) {
    auto r = vision::load_image(path.toStdString());
    if (!r.ok()) {
      d->errorText = QString::fromStdString(r.error.message);
      break;
    }
    loaded.push_back(std::move(r.image));
  }
  if (d->errorText.isEmpty()) {
    for (int i = 0; i < paths.size(); ++i)
      views.push_back({QFileInfo(paths[i]).fileName().toStdString(), loaded[static_cast<std::size_t>(i)].view()});
    vision::CalibrationOptions o;
    o.pattern = {d->cols->value(), d->rows->value(), d->square->value()};
    o.board_pose = {d->poseX->value(), d->poseY->value(), d->poseAngle->value() * std::numbers::pi / 180.0};
    const auto r = vision::calibrate(views, o);
    if (r.ok()) {
      d->calibration = r.calibration;
      const auto& c = r.calibration;
      d->resultText = tr("%1 view(s), %2 x %3 px\nreprojection RMS %4 px = %5 mm\n%6")
                          .arg(c.views)
                          .arg(c.image_width)
                          .arg(c.image_height)
                          .arg(c.rms_px, 0, 'f', 3)
                          .arg(c.rms_mm, 0, 'f', 4)
                          .arg(c.lens ? tr("lens model fx %1 px, k1 %2").arg(c.lens->fx, 0, 'f', 1).arg(c.lens->distortion[0], 0, 'f', 4)
                                      : tr("homography only (one view)"));
      // Preview: the reference view with its corners as small markers (a detection-free overlay).
      std::vector<camera::Detection> marks;
      for (const auto& p : r.views.front().corners) {
        camera::Detection m;
        m.centroid_px = p;
        marks.push_back(m);
      }
      d->preview->setFrame(loaded.front());
      d->preview->setCalibration(c);
      d->preview->setOverlaysVisible(false, false, true);
      d->preview->setDetections(marks);
    } else {
      d->errorText = QString::fromStdString(r.error.message);
    }
  }
  d->result->setText(d->calibration ? d->resultText : d->errorText);
  d->result->setStyleSheet(d->calibration ? QString() : QStringLiteral("color: #c0392b;"));
  d->saveButton->setEnabled(d->calibration.has_value());
  d->buttons->button(QDialogButtonBox::Ok)->setEnabled(d->calibration.has_value());
  return d->calibration.has_value();
}

const std::optional<camera::Calibration>& CalibrationDialog::calibration() const { return d->calibration; }
QString CalibrationDialog::resultText() const { return d->resultText; }
QString CalibrationDialog::errorText() const { return d->errorText; }
CameraView* CalibrationDialog::preview() const { return d->preview; }

bool CalibrationDialog::saveCalibration(const QString& path) {
  if (!d->calibration) {
    d->errorText = tr("nothing to save: run the calibration first");
    return false;
  }
  if (auto v = camera::save_calibration_file(*d->calibration, path.toStdString()); !v.ok()) {
    d->errorText = QString::fromStdString(v.message);
    d->result->setText(d->errorText);
    return false;
  }
  return true;
}

}  // namespace pickline::widgets
