#pragma once
// The network side of pickline-robot-sim: the TCP servers (Dobot dashboard, motion, feedback;
// Epson; detections), the Modbus TCP encoder server, the simulated clock (a 1 ms wall timer that
// steps the simulation K ms per wall ms), and the network faults (drop, down, latency and jitter,
// split and coalesced writes). docs/robot-sim.md is the contract.
#include <QElapsedTimer>
#include <QHostAddress>
#include <QModbusTcpServer>
#include <QObject>
#include <QPointer>
#include <QTcpServer>
#include <QTcpSocket>
#include <QTimer>
#include <array>
#include <deque>
#include <map>
#include <memory>
#include <optional>
#include <random>

#include "BeltWorld.h"
#include "EpsonEndpoint.h"
#include "FaultSpec.h"
#include "GroundTruthLog.h"
#include "RobotController.h"
#include "pickline/link/dobot_text.hpp"
#include "pickline/link/encoder.hpp"
#include "pickline/link/epson_remote.hpp"

namespace pickline::robotsim {

//! The TCP channels (the encoder is Modbus).
enum class Channel { Dashboard = 0, Motion, Feedback, Epson, Detections };
inline constexpr int kChannelCount = 5;

struct ServerSettings {
  QHostAddress listen{QHostAddress::LocalHost};
  std::array<quint16, kChannelCount> ports{29999, 30003, 30004, 5000, 5030};
  quint16 encoderPort{5020};
  double timeScale{1.0};            //!< K
  int feedbackPeriodMs{8};          //!< simulated ms
  std::optional<double> duration;   //!< simulated seconds
  bool streamOnEnable{false};       //!< --stream-start enable
  double streamDelay{0.0};          //!< simulated seconds
  link::EncoderRegisters registers; //!< encoder layout
  double epsonTimeout{60.0};        //!< simulated seconds
  std::vector<FaultSpec> faults;    //!< from --fault
  std::uint64_t seed{1};            //!< jitter and split sizes
};

class SimServer : public QObject {
  Q_OBJECT
 public:
  SimServer(ServerSettings settings, RobotController& robot, BeltWorld& world, EpsonEndpoint& epson,
            GroundTruthLog& log, QObject* parent = nullptr);
  ~SimServer() override;

  //! Listens on every port; false with `flag` (the option naming the port) and `error`.
  bool start(QString& flag, QString& error);
  [[nodiscard]] quint16 port(Channel channel) const;
  [[nodiscard]] quint16 encoderPort() const { return m_encoderPort; }
  //! Simulated time of the last step [s].
  [[nodiscard]] double now() const { return static_cast<double>(m_step) * 0.001; }
  //! Applies a fault at the present simulated time.
  void applyFault(const FaultSpec& spec, const char* source);
  //! Stops the clock (summary is the caller's).
  void stop();

 signals:
  void finished();

 private:
  struct Outgoing {
    qint64 dueNs{0};
    QByteArray bytes;
  };
  struct PendingReply {
    bool ready{false};
    QByteArray bytes;
    std::uint64_t token{0};
  };
  struct Connection {
    QPointer<QTcpSocket> socket;
    Channel channel{Channel::Dashboard};
    link::DobotRequestDecoder requests;
    link::LineDecoder lines;
    std::deque<PendingReply> replies;  // motion: in request order (Sync waits)
    std::deque<Outgoing> outbox;
    qint64 lastDueNs{0};
    QByteArray coalesced;
    int coalescedItems{0};
    double lastReceived{0.0};  // simulated time of the last bytes (Epson silence)
  };

  void onNewConnection(Channel channel);
  void purgeDead();
  void onReadyRead(QTcpSocket* socket);
  void onDisconnected(QTcpSocket* socket);
  void handleDobot(Connection& c, const link::DobotRequest& request);
  void handleSimCommand(Connection& c, const link::DobotRequest& request, const std::string& name);
  void pushReply(Connection& c, const link::DobotReply& reply, bool ready = true, std::uint64_t token = 0);
  void pumpReplies(Connection& c);
  void send(Connection& c, const QByteArray& bytes);
  void sendItem(Connection& c, const QByteArray& bytes);  // feedback / detections: coalescing
  void flushOutboxes();
  void tick();
  void catchUp();  // steps up to the wall clock and refreshes the encoder (before a Modbus read)
  [[nodiscard]] std::int64_t targetStep() const;
  void stepOnce();
  void closeTarget(FaultTarget target, const char* why);
  void setListening(FaultTarget target, bool on);
  bool listenChannel(Channel channel, QString& error);
  bool listenEncoder(QString& error);
  void updateEncoder();
  void logConnection(Channel channel, const char* state, const QString& peer);
  [[nodiscard]] qint64 wallNs() const { return m_wall.nsecsElapsed(); }
  [[nodiscard]] std::vector<Connection*> connections(Channel channel);

  ServerSettings m_settings;
  RobotController& m_robot;
  BeltWorld& m_world;
  EpsonEndpoint& m_epson;
  GroundTruthLog& m_log;

  std::array<QTcpServer*, kChannelCount> m_servers{};
  std::array<quint16, kChannelCount> m_boundPorts{};
  QModbusTcpServer* m_modbus{nullptr};
  quint16 m_encoderPort{0};
  std::map<QTcpSocket*, std::unique_ptr<Connection>> m_connections;
  QPointer<QTcpSocket> m_epsonClient;

  QTimer m_timer;
  QElapsedTimer m_wall;
  std::int64_t m_step{0};
  bool m_running{false};
  std::uint64_t m_nextToken{1};
  std::map<std::uint64_t, QTcpSocket*> m_syncOwner;

  // Faults (simulated times).
  std::optional<double> m_stallUntil;  // infinity = until clear
  std::optional<double> m_refuseUntil;
  int m_refuseId{-1};
  double m_latencyMs{0.0}, m_jitterMs{0.0};
  int m_splitMax{0};
  int m_coalesce{1};
  struct Scheduled {
    double at{0.0};
    FaultSpec spec;
    bool relisten{false};
  };
  std::vector<Scheduled> m_scheduled;
  std::mt19937_64 m_rng;
  std::uint32_t m_lastEncoderRaw{0xFFFFFFFFU};
  bool m_encoderFirst{true};
};

}  // namespace pickline::robotsim
