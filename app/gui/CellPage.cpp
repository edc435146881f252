#include "CellPage.h"

#include <QCheckBox>
#include <QComboBox>
#include <QHBoxLayout>
#include <QLabel>
#include <QPushButton>
#include <QVBoxLayout>

#include "pickline/widgets/CellView3D.h"
#include "pickline/widgets/PlaybackBar.h"
#include "pickline/widgets/PlaybackClock.h"

namespace pickline::gui {

CellPage::CellPage(QWidget* parent) : QWidget(parent) {
  m_clock = new widgets::PlaybackClock(this);
  auto* l = new QVBoxLayout(this);
  l->setContentsMargins(0, 0, 0, 0);
  l->setSpacing(0);
  auto* top = new QHBoxLayout;
  top->setContentsMargins(8, 4, 8, 4);
  top->addWidget(new QLabel(tr("Play:"), this));
  m_sourceBox = new QComboBox(this);
  m_sourceBox->setObjectName(QStringLiteral("playbackSource"));
  m_sourceBox->addItem(tr("Pick cycle of the workbench (E → pick of D)"));
  m_sourceBox->addItem(tr("Last line-simulation run"));
  top->addWidget(m_sourceBox);
  if (widgets::CellView3D::platformSupported()) {
    top->addSpacing(12);
    top->addWidget(new QLabel(tr("Camera:"), this));
    const auto preset = [this, top](const QString& text, widgets::CellView3D::CameraPreset p, const QString& tip) {
      auto* b = new QPushButton(text, this);
      b->setToolTip(tip);
      top->addWidget(b);
      connect(b, &QPushButton::clicked, this, [this, p] {
        ensureView();
        if (m_view) m_view->setCameraPreset(p);
      });
    };
    preset(tr("Top"), widgets::CellView3D::CameraPreset::Top, tr("Look straight down (T)"));
    preset(tr("Front"), widgets::CellView3D::CameraPreset::Front, tr("Look along +y (F)"));
    preset(tr("Iso"), widgets::CellView3D::CameraPreset::Iso, tr("Isometric view (I, double-click)"));
    m_grid = new QCheckBox(tr("Grid"), this);
    m_grid->setChecked(true);
    m_axes = new QCheckBox(tr("Axes"), this);
    m_axes->setChecked(true);
    top->addWidget(m_grid);
    top->addWidget(m_axes);
    connect(m_grid, &QCheckBox::toggled, this, [this](bool on) {
      if (m_view) m_view->setGridVisible(on);
    });
    connect(m_axes, &QCheckBox::toggled, this, [this](bool on) {
      if (m_view) m_view->setAxesVisible(on);
    });
  }
  top->addStretch(1);
  l->addLayout(top);
  if (widgets::CellView3D::platformSupported()) {
    // The OpenGL view is created when the page is first shown (ensureView): an OpenGL widget in a
    // window makes Qt compose the whole window through OpenGL from then on, which costs a
    // software-rendered desktop (Mesa llvmpipe) most of a core with a live 8 ms stream.
    m_viewHost = new QWidget(this);
    auto* hl = new QVBoxLayout(m_viewHost);
    hl->setContentsMargins(0, 0, 0, 0);
    l->addWidget(m_viewHost, 1);
  } else {
    auto* note = new QLabel(tr("The 3D cell needs an OpenGL platform (run with QT_QPA_PLATFORM=xcb). "
                               "The playback below drives the 2D workspace."),
                            this);
    note->setAlignment(Qt::AlignCenter);
    note->setWordWrap(true);
    l->addWidget(note, 1);
  }
  m_bar = new widgets::PlaybackBar(m_clock, this);
  m_bar->setObjectName(QStringLiteral("playbackBar"));
  l->addWidget(m_bar);

  connect(m_sourceBox, qOverload<int>(&QComboBox::currentIndexChanged), this, [this](int) { activate(); });
  connect(m_clock, &widgets::PlaybackClock::timeChanged, this, &CellPage::showTime);
}

CellPage::~CellPage() = default;

void CellPage::ensureView() {
  if (m_view || !m_viewHost) return;
  m_view = new widgets::CellView3D(m_viewHost);
  m_view->setObjectName(QStringLiteral("cellView3D"));
  m_viewHost->layout()->addWidget(m_view);
  m_view->setGridVisible(m_grid->isChecked());
  m_view->setAxesVisible(m_axes->isChecked());
  if (m_haveCell) m_view->setCell(m_cell);
  m_view->setFrame(m_frame);
  m_view->setLivePose(m_livePose);
}

void CellPage::setLivePose(const widgets::LiveRobotPose& pose) {
  m_livePose = pose;
  if (m_view) m_view->setLivePose(pose);
}

void CellPage::showEvent(QShowEvent* e) {
  ensureView();
  QWidget::showEvent(e);
}

void CellPage::setPlan(std::shared_ptr<const WorkbenchPlan> plan) {
  m_plan = std::move(plan);
  if (source() == Source::PickCycle) activate();
}

void CellPage::setRun(std::shared_ptr<const sim::RunReplay> replay) {
  m_run = std::move(replay);
  if (source() == Source::Run)
    activate();
  else
    setSource(Source::Run);
}

void CellPage::setSource(Source s) { m_sourceBox->setCurrentIndex(static_cast<int>(s)); }
CellPage::Source CellPage::source() const { return static_cast<Source>(m_sourceBox->currentIndex()); }

void CellPage::activate() {
  m_clock->pause();
  const cell::Cell* c = nullptr;
  if (source() == Source::Run && m_run && m_run->ok()) {
    m_active = std::make_unique<RunPlayback>(m_run);
    c = &m_run->record().cell;
  } else if (source() == Source::PickCycle && m_plan) {
    m_active = std::make_unique<PickCyclePlayback>(m_plan);
    c = &m_plan->cell;
  } else {
    m_active.reset();
  }
  if (c && (!m_haveCell || !(*c == m_cell))) {
    m_cell = *c;
    m_haveCell = true;
    if (m_view) m_view->setCell(m_cell);
  }
  if (!m_active) {
    m_clock->setRange(0.0, 0.0);
    m_bar->setCaption(source() == Source::Run ? tr("no run yet: run one in the Line simulation tab") : QString());
    m_frame = {};
    if (m_view) m_view->setFrame(m_frame);
    return;
  }
  m_bar->setCaption(QString::fromStdString(m_active->description()));
  // A run plays at 1x with steps of 0.1 s; a pick cycle (a second or two) slower with 10 ms steps.
  m_clock->setStepSize(source() == Source::Run ? 0.1 : 0.01);
  const double t = m_clock->time();
  m_clock->setRange(m_active->startTime(), m_active->endTime());
  if (m_clock->time() == t) showTime(t);  // setRange emitted nothing: show the new source anyway
}

void CellPage::showTime(double t) {
  if (!m_active) return;
  m_frame = m_active->frameAt(t);
  if (m_view) m_view->setFrame(m_frame);
  emit frameChanged(m_frame, m_active->plotTime(t));
}

}  // namespace pickline::gui
