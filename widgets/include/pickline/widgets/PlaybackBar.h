#pragma once
//! \file Controls of a PlaybackClock: play / pause, step back / forward, a time slider over the
//! clock's range, the speed (0.1x to 10x) and the time as text. The bar drives the clock and
//! follows it (the clock may be driven from elsewhere too). Keys when focused: Space play/pause,
//! Left / Right one step.

#include <QWidget>

class QComboBox;
class QLabel;
class QSlider;
class QToolButton;

namespace pickline::widgets {

class PlaybackClock;

class PlaybackBar : public QWidget {
  Q_OBJECT
 public:
  //! Slider resolution: positions over the clock's range.
  static constexpr int kSliderSteps = 10000;

  explicit PlaybackBar(PlaybackClock* clock, QWidget* parent = nullptr);

  [[nodiscard]] PlaybackClock* clock() const { return m_clock; }
  //! The speeds offered [x].
  [[nodiscard]] static QList<double> speeds();
  //! Text after the time (e.g. "run of 500 workpieces"); shown in the label.
  void setCaption(const QString& text);

  [[nodiscard]] QToolButton* playButton() const { return m_play; }
  [[nodiscard]] QSlider* slider() const { return m_slider; }
  [[nodiscard]] QComboBox* speedBox() const { return m_speed; }
  [[nodiscard]] QLabel* timeLabel() const { return m_label; }

 protected:
  void keyPressEvent(QKeyEvent* event) override;

 private:
  void syncFromClock();
  PlaybackClock* m_clock;
  QToolButton* m_play{nullptr};
  QToolButton* m_back{nullptr};
  QToolButton* m_forward{nullptr};
  QSlider* m_slider{nullptr};
  QComboBox* m_speed{nullptr};
  QLabel* m_label{nullptr};
  QString m_caption;
  bool m_syncing{false};
};

}  // namespace pickline::widgets
