#pragma once
//! \file The connection panel (a dock of the main window): robot (Dobot: address, dashboard /
//! motion / feedback ports), belt encoder (Modbus TCP: address, port, counts per mm) and camera
//! detections (address, port), each with its state, round-trip latency and a Connect /
//! Disconnect button; auto-reconnect with its backoff and the heartbeat timeout for all. It only
//! shows and commands: the links are LiveConnections' (the link library, on its own thread).
//! The settings are saved with QSettings ("live/...") when a source is connected and when the
//! panel closes.

#include <QPointer>
#include <QWidget>

#include "LiveConnections.h"

class QCheckBox;
class QLabel;
class QLineEdit;
class QPushButton;
class QSpinBox;
class QDoubleSpinBox;
class QTimer;

namespace pickline::gui {

class ConnectionPanel : public QWidget {
  Q_OBJECT
 public:
  //! `useSettings`: load the settings from QSettings now and save them on connect / destruction.
  ConnectionPanel(LiveConnections* live, bool useSettings, QWidget* parent = nullptr);
  ~ConnectionPanel() override;

  [[nodiscard]] LiveConnections* connections() const { return m_live; }
  //! The settings as edited in the panel.
  [[nodiscard]] LiveSettings editedSettings() const;
  //! Shows `settings` in the editors (and hands them to the connections).
  void setSettings(const LiveSettings& settings);

  //! What the panel shows (tests read these): "connected", "waiting (attempt 2, 0.4 s)", ...
  [[nodiscard]] QString stateText(LiveSource source) const;
  //! "1.2 ms (p95 2.0 ms)", "one-way stream", "—".
  [[nodiscard]] QString latencyText(LiveSource source) const;
  [[nodiscard]] QString detailText(LiveSource source) const;
  [[nodiscard]] QPushButton* connectButton(LiveSource source) const;

  //! Connects / disconnects a source with the edited settings (what the button does).
  void toggle(LiveSource source);
  //! Re-reads every source's status now (the panel also does it every 200 ms).
  void refresh();

 private:
  struct Row {
    QLineEdit* host{nullptr};
    QSpinBox* ports[3]{nullptr, nullptr, nullptr};
    QLabel* state{nullptr};
    QLabel* latency{nullptr};
    QLabel* detail{nullptr};
    QPushButton* button{nullptr};
  };
  void refreshRow(LiveSource source);
  void saveSettings() const;

  // A guarded pointer: the window deletes its LiveConnections (created first) before this dock,
  // and the destructor still saves the edited settings.
  QPointer<LiveConnections> m_live;
  bool m_useSettings;
  Row m_rows[3];
  QDoubleSpinBox* m_countsPerMm{nullptr};
  QCheckBox* m_autoReconnect{nullptr};
  QSpinBox* m_backoffInitial{nullptr};
  QSpinBox* m_backoffMax{nullptr};
  QSpinBox* m_heartbeat{nullptr};
  QTimer* m_refresh{nullptr};
};

}  // namespace pickline::gui
