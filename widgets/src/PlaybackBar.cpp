#include "pickline/widgets/PlaybackBar.h"

#include <QComboBox>
#include <QHBoxLayout>
#include <QKeyEvent>
#include <QLabel>
#include <QSlider>
#include <QStyle>
#include <QToolButton>
#include <cmath>

#include "pickline/widgets/PlaybackClock.h"

namespace pickline::widgets {

PlaybackBar::PlaybackBar(PlaybackClock* clock, QWidget* parent) : QWidget(parent), m_clock(clock) {
  auto* l = new QHBoxLayout(this);
  l->setContentsMargins(6, 3, 6, 3);
  const auto button = [this, l](QStyle::StandardPixmap icon, const QString& tip, const char* name) {
    auto* b = new QToolButton(this);
    b->setIcon(style()->standardIcon(icon));
    b->setToolTip(tip);
    b->setObjectName(QString::fromLatin1(name));
    b->setAutoRaise(true);
    l->addWidget(b);
    return b;
  };
  m_back = button(QStyle::SP_MediaSeekBackward, tr("Step back (Left)"), "playbackBack");
  m_play = button(QStyle::SP_MediaPlay, tr("Play / pause (Space)"), "playbackPlay");
  m_forward = button(QStyle::SP_MediaSeekForward, tr("Step forward (Right)"), "playbackForward");
  m_slider = new QSlider(Qt::Horizontal, this);
  m_slider->setObjectName(QStringLiteral("playbackSlider"));
  m_slider->setRange(0, kSliderSteps);
  m_slider->setToolTip(tr("Playback time: drag to seek"));
  l->addWidget(m_slider, 1);
  m_speed = new QComboBox(this);
  m_speed->setObjectName(QStringLiteral("playbackSpeed"));
  m_speed->setToolTip(tr("Playback speed (playback seconds per second)"));
  for (double s : speeds()) m_speed->addItem(QStringLiteral("%1×").arg(s), s);
  m_speed->setCurrentIndex(static_cast<int>(speeds().indexOf(1.0)));
  l->addWidget(m_speed);
  m_label = new QLabel(this);
  m_label->setObjectName(QStringLiteral("playbackTime"));
  m_label->setMinimumWidth(fontMetrics().horizontalAdvance(QStringLiteral("t = 0000.000 / 0000.000 s")) + 8);
  l->addWidget(m_label);
  setFocusPolicy(Qt::StrongFocus);

  connect(m_play, &QToolButton::clicked, m_clock, &PlaybackClock::togglePlay);
  connect(m_back, &QToolButton::clicked, m_clock, &PlaybackClock::stepBack);
  connect(m_forward, &QToolButton::clicked, m_clock, &PlaybackClock::stepForward);
  connect(m_slider, &QSlider::valueChanged, this, [this](int v) {
    if (m_syncing) return;
    const double span = m_clock->end() - m_clock->start();
    m_clock->seek(m_clock->start() + span * v / kSliderSteps);
  });
  connect(m_speed, qOverload<int>(&QComboBox::currentIndexChanged), this,
          [this](int i) { m_clock->setSpeed(m_speed->itemData(i).toDouble()); });
  connect(m_clock, &PlaybackClock::timeChanged, this, &PlaybackBar::syncFromClock);
  connect(m_clock, &PlaybackClock::rangeChanged, this, &PlaybackBar::syncFromClock);
  connect(m_clock, &PlaybackClock::playingChanged, this, &PlaybackBar::syncFromClock);
  connect(m_clock, &PlaybackClock::speedChanged, this, [this](double s) {
    const int i = m_speed->findData(s);
    if (i >= 0 && i != m_speed->currentIndex()) {
      const QSignalBlocker b(m_speed);
      m_speed->setCurrentIndex(i);
    }
  });
  syncFromClock();
}

QList<double> PlaybackBar::speeds() { return {0.1, 0.25, 0.5, 1.0, 2.0, 5.0, 10.0}; }

void PlaybackBar::setCaption(const QString& text) {
  m_caption = text;
  syncFromClock();
}

void PlaybackBar::syncFromClock() {
  m_syncing = true;
  const double span = m_clock->end() - m_clock->start();
  m_slider->setEnabled(span > 0.0);
  m_play->setEnabled(span > 0.0);
  m_slider->setValue(span > 0.0 ? static_cast<int>(std::lround((m_clock->time() - m_clock->start()) / span * kSliderSteps))
                                : 0);
  m_play->setIcon(style()->standardIcon(m_clock->isPlaying() ? QStyle::SP_MediaPause : QStyle::SP_MediaPlay));
  QString text = tr("t = %1 / %2 s").arg(m_clock->time(), 0, 'f', 3).arg(m_clock->end(), 0, 'f', 3);
  if (!m_caption.isEmpty()) text += QStringLiteral("   ") + m_caption;
  m_label->setText(text);
  m_syncing = false;
}

void PlaybackBar::keyPressEvent(QKeyEvent* e) {
  switch (e->key()) {
    case Qt::Key_Space:
      m_clock->togglePlay();
      break;
    case Qt::Key_Left:
      m_clock->stepBack();
      break;
    case Qt::Key_Right:
      m_clock->stepForward();
      break;
    default:
      QWidget::keyPressEvent(e);
  }
}

}  // namespace pickline::widgets
