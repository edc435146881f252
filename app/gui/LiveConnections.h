#pragma once
//! \file The GUI's live sources on the link library (app/link): the robot (DobotSession: dashboard,
//! motion, 8 ms feedback), the belt encoder (EncoderSession, Modbus TCP) and the camera's
//! detections (DetectionsSession). One LinkManager runs every link on its worker thread; this
//! object only creates the sessions from the settings, forwards their data and answers what the
//! connection panel shows (state, round-trip latency, last error, reconnect attempts). A
//! RobotMode() request every probePeriodMs measures the dashboard round trip while connected.

#include <QObject>
#include <QString>
#include <memory>

#include "DetectionsSession.h"
#include "DobotSession.h"
#include "EncoderSession.h"
#include "LinkManager.h"

class QSettings;
class QTimer;

namespace pickline::gui {

//! The three live sources of the panel.
enum class LiveSource { Robot = 0, Encoder = 1, Detections = 2 };
//! "robot", "encoder", "detections".
[[nodiscard]] QString toString(LiveSource source);

//! Everything the connection panel edits (persisted with QSettings under "live/").
struct LiveSettings {
  QString robotHost{QStringLiteral("127.0.0.1")};       //!< Dobot controller address
  quint16 dashboardPort{29999};                          //!< Dobot dashboard port
  quint16 motionPort{30003};                             //!< Dobot motion port
  quint16 feedbackPort{30004};                           //!< Dobot real-time feedback port (8 ms)
  QString encoderHost{QStringLiteral("127.0.0.1")};     //!< PLC / encoder address
  quint16 encoderPort{502};                              //!< Modbus TCP port
  double countsPerMm{100.0};                             //!< encoder counts per mm of belt [1/mm]
  QString detectionsHost{QStringLiteral("127.0.0.1")};  //!< camera address
  quint16 detectionsPort{5030};                          //!< detections port
  bool autoReconnect{true};                              //!< reconnect after a loss (backoff)
  int backoffInitialMs{200};                             //!< first reconnect delay [ms], >= 1
  int backoffMaxMs{5000};                                //!< reconnect delay cap [ms], >= backoffInitialMs
  int heartbeatMs{500};  //!< no feedback packet (robot) / no poll answer (encoder) for this long = link lost [ms]
  int probePeriodMs{500};  //!< RobotMode() round-trip probe period [ms]

  void load(QSettings& settings);
  void save(QSettings& settings) const;
  //! Overrides members from "key=value,key=value" (keys: host (all three), robot_host,
  //! dashboard, motion, feedback, encoder_host, encoder, counts_per_mm, detections_host,
  //! detections, heartbeat_ms, backoff_ms, backoff_max_ms, reconnect (0/1)). Returns an error
  //! naming the key, or "".
  [[nodiscard]] QString applySpec(const QString& spec);
  //! The link library's reconnect schedule of these settings.
  [[nodiscard]] link::ReconnectBackoff backoff() const;
  bool operator==(const LiveSettings&) const = default;
};

//! What the panel shows of one source.
struct LiveStatus {
  comms::LinkState state{comms::LinkState::Disconnected};  //!< worst state of the source's links
  double rttLastMs{-1.0};     //!< last round trip [ms]; -1: none (yet, or a one-way stream)
  double rttP95Ms{-1.0};      //!< 95th percentile of the last 512 [ms]
  double lastMessageAgeMs{-1.0};  //!< age of the last received bytes [ms]; -1: nothing yet
  int attempt{0};             //!< reconnect attempts since the last connection
  double nextDelayS{0.0};     //!< delay of the next reconnect attempt [s] (while waiting)
  quint64 connects{0};        //!< successful connections (over every link of the source)
  quint64 messages{0};        //!< feedback packets / encoder readings / detection lines
  QString lastError;          //!< the last link error (e.g. "... heartbeat timeout ..."), "" if none
};

class LiveConnections : public QObject {
  Q_OBJECT
 public:
  explicit LiveConnections(QObject* parent = nullptr);
  ~LiveConnections() override;

  [[nodiscard]] const LiveSettings& settings() const { return m_settings; }
  //! New settings apply at the next connect of each source.
  void setSettings(const LiveSettings& settings);

  //! (Re)creates the source's session from the settings and connects it.
  void connectSource(LiveSource source);
  void disconnectSource(LiveSource source);
  void connectAll();
  void disconnectAll();
  //! True between connectSource() and disconnectSource() (also while reconnecting).
  [[nodiscard]] bool isActive(LiveSource source) const;
  [[nodiscard]] LiveStatus status(LiveSource source) const;

  [[nodiscard]] comms::LinkManager* manager() const { return m_manager.get(); }
  [[nodiscard]] comms::DobotSession* robot() const { return m_robot.get(); }
  [[nodiscard]] comms::EncoderSession* encoder() const { return m_encoder.get(); }
  [[nodiscard]] comms::DetectionsSession* detections() const { return m_detections.get(); }

 signals:
  //! A link of the source changed state (or the source was created / removed).
  void stateChanged(pickline::gui::LiveSource source);
  //! A link of the source reported an error (the text names the link and the cause).
  void errorOccurred(pickline::gui::LiveSource source, const QString& message);
  void robotFeedback(const pickline::comms::DobotFeedbackSample& sample);
  void encoderSample(const pickline::comms::EncoderSample& sample);
  void detectionReceived(const pickline::comms::DetectionSample& sample);

 private:
  void watch(LiveSource source, comms::LinkInterface* link);
  void probe();
  [[nodiscard]] QList<comms::LinkInterface*> linksOf(LiveSource source) const;

  LiveSettings m_settings;
  std::unique_ptr<comms::LinkManager> m_manager;
  std::unique_ptr<comms::DobotSession> m_robot;
  std::unique_ptr<comms::EncoderSession> m_encoder;
  std::unique_ptr<comms::DetectionsSession> m_detections;
  QString m_lastError[3];
  quint64 m_messages[3]{0, 0, 0};
  QTimer* m_probe{nullptr};
};

}  // namespace pickline::gui

Q_DECLARE_METATYPE(pickline::gui::LiveSource)
