// The network side and the clock of pickline-robot-sim (docs/robot-sim.md, sections 3, 4, 8).
#include "SimServer.h"

#include <QModbusDataUnit>
#include <algorithm>
#include <cctype>
#include <cmath>
#include <limits>

#include "pickline/link/dobot_feedback.hpp"
#include "pickline/link/dobot_status.hpp"

namespace pickline::robotsim {

namespace {

const char* channelName(Channel c) {
  switch (c) {
    case Channel::Dashboard: return "dashboard";
    case Channel::Motion: return "motion";
    case Channel::Feedback: return "feedback";
    case Channel::Epson: return "epson";
    case Channel::Detections: return "detections";
  }
  return "?";
}

const char* channelFlag(Channel c) {
  switch (c) {
    case Channel::Dashboard: return "--dashboard-port";
    case Channel::Motion: return "--motion-port";
    case Channel::Feedback: return "--feedback-port";
    case Channel::Epson: return "--epson-port";
    case Channel::Detections: return "--detections-port";
  }
  return "?";
}

bool hits(FaultTarget target, Channel c) {
  if (target == FaultTarget::All) return true;
  switch (c) {
    case Channel::Dashboard: return target == FaultTarget::Dashboard;
    case Channel::Motion: return target == FaultTarget::Motion;
    case Channel::Feedback: return target == FaultTarget::Feedback;
    case Channel::Epson: return target == FaultTarget::Epson;
    case Channel::Detections: return target == FaultTarget::Detections;
  }
  return false;
}

std::string lower(const std::string& s) {
  std::string out = s;
  std::transform(out.begin(), out.end(), out.begin(), [](unsigned char ch) { return static_cast<char>(std::tolower(ch)); });
  return out;
}

// Logs the Modbus clients the server accepts.
class EncoderObserver final : public QModbusTcpConnectionObserver {
 public:
  explicit EncoderObserver(std::function<void(QTcpSocket*)> onAccept) : m_onAccept(std::move(onAccept)) {}
  bool acceptNewConnection(QTcpSocket* client) override {
    m_onAccept(client);
    return true;
  }

 private:
  std::function<void(QTcpSocket*)> m_onAccept;
};

// The encoder's Modbus server: before a read is served, the simulation catches up with the wall
// clock, so the count is that of the instant of the read (to one 1 ms step), not of the last
// timer tick (up to K ms of simulated time older at --time-scale K).
class EncoderServer final : public QModbusTcpServer {
 public:
  EncoderServer(std::function<void()> beforeRead, QObject* parent)
      : QModbusTcpServer(parent), m_beforeRead(std::move(beforeRead)) {}

 protected:
  bool readData(QModbusDataUnit* newData) const override {
    m_beforeRead();
    return QModbusTcpServer::readData(newData);
  }

 private:
  std::function<void()> m_beforeRead;
};

constexpr double kForever = std::numeric_limits<double>::infinity();

}  // namespace

SimServer::SimServer(ServerSettings settings, RobotController& robot, BeltWorld& world, EpsonEndpoint& epson,
                     GroundTruthLog& log, QObject* parent)
    : QObject(parent), m_settings(std::move(settings)), m_robot(robot), m_world(world), m_epson(epson), m_log(log),
      m_rng(m_settings.seed ^ 0x5DEECE66DULL) {
  m_timer.setTimerType(Qt::PreciseTimer);
  m_timer.setInterval(1);
  connect(&m_timer, &QTimer::timeout, this, &SimServer::tick);
}

SimServer::~SimServer() {
  m_timer.stop();
  for (auto& [socket, c] : m_connections) QObject::disconnect(socket, nullptr, this, nullptr);
  if (m_modbus) m_modbus->disconnectDevice();
}

quint16 SimServer::port(Channel channel) const { return m_boundPorts[static_cast<std::size_t>(channel)]; }

bool SimServer::listenChannel(Channel channel, QString& error) {
  const auto i = static_cast<std::size_t>(channel);
  if (!m_servers[i]) {
    m_servers[i] = new QTcpServer(this);
    connect(m_servers[i], &QTcpServer::newConnection, this, [this, channel] { onNewConnection(channel); });
  }
  const quint16 wanted = m_boundPorts[i] != 0 ? m_boundPorts[i] : m_settings.ports[i];
  if (!m_servers[i]->listen(m_settings.listen, wanted)) {
    error = QString::number(wanted) + ": " + m_servers[i]->errorString();
    return false;
  }
  m_boundPorts[i] = m_servers[i]->serverPort();
  return true;
}

bool SimServer::listenEncoder(QString& error) {
  if (!m_modbus) {
    m_modbus = new EncoderServer([this] { catchUp(); }, this);
    m_modbus->installConnectionObserver(new EncoderObserver([this](QTcpSocket* s) {
      logConnection(Channel::Detections, "encoder_open", s->peerAddress().toString() + ":" + QString::number(s->peerPort()));
    }));
    connect(m_modbus, &QModbusTcpServer::modbusClientDisconnected, this, [this](QTcpSocket* s) {
      logConnection(Channel::Detections, "encoder_closed", s ? s->peerAddress().toString() : QString());
    });
    QModbusDataUnitMap map;
    const auto table = m_settings.registers.table == link::RegisterTable::Holding ? QModbusDataUnit::HoldingRegisters
                                                                                  : QModbusDataUnit::InputRegisters;
    map.insert(table, {table, m_settings.registers.address, static_cast<quint16>(m_settings.registers.register_count())});
    m_modbus->setMap(map);
    m_modbus->setServerAddress(m_settings.registers.unit_id);
  }
  quint16 port = m_encoderPort != 0 ? m_encoderPort : m_settings.encoderPort;
  if (port == 0) {
    // QModbusTcpServer does not report the port it bound: take a free one first.
    QTcpServer probe;
    if (!probe.listen(m_settings.listen, 0)) {
      error = probe.errorString();
      return false;
    }
    port = probe.serverPort();
    probe.close();
  }
  m_modbus->setConnectionParameter(QModbusDevice::NetworkAddressParameter, m_settings.listen.toString());
  m_modbus->setConnectionParameter(QModbusDevice::NetworkPortParameter, port);
  if (!m_modbus->connectDevice()) {
    error = QString::number(port) + ": " + m_modbus->errorString();
    return false;
  }
  m_encoderPort = port;
  m_encoderFirst = true;
  updateEncoder();
  return true;
}

bool SimServer::start(QString& flag, QString& error) {
  for (int i = 0; i < kChannelCount; ++i) {
    const auto channel = static_cast<Channel>(i);
    if (!listenChannel(channel, error)) {
      flag = channelFlag(channel);
      return false;
    }
  }
  if (!listenEncoder(error)) {
    flag = "--encoder-port";
    return false;
  }
  m_wall.start();
  m_step = 0;
  m_running = true;
  if (!m_settings.streamOnEnable) m_world.startStream(m_settings.streamDelay);
  for (const FaultSpec& f : m_settings.faults) applyFault(f, "flag");
  m_timer.start();
  return true;
}

void SimServer::stop() {
  m_running = false;
  m_timer.stop();
}

void SimServer::logConnection(Channel channel, const char* state, const QString& peer) {
  const std::string s = state;
  if (s.rfind("encoder_", 0) == 0) {
    m_log.write(now(), "connection", {{"port", "encoder"}, {"state", s.substr(8)}, {"peer", peer.toStdString()}});
    return;
  }
  m_log.write(now(), "connection", {{"port", channelName(channel)}, {"state", state}, {"peer", peer.toStdString()}});
}

std::vector<SimServer::Connection*> SimServer::connections(Channel channel) {
  std::vector<Connection*> out;
  for (auto& [socket, c] : m_connections)
    if (c->channel == channel && c->socket) out.push_back(c.get());
  return out;
}

void SimServer::purgeDead() {
  for (auto it = m_connections.begin(); it != m_connections.end();)
    it = it->second->socket ? std::next(it) : m_connections.erase(it);
}

void SimServer::onNewConnection(Channel channel) {
  purgeDead();
  QTcpServer* server = m_servers[static_cast<std::size_t>(channel)];
  while (QTcpSocket* s = server->nextPendingConnection()) {
    const QString peer = s->peerAddress().toString() + ":" + QString::number(s->peerPort());
    if (channel == Channel::Epson && m_epsonClient) {
      // One Remote Ethernet client at a time: the second is closed at once.
      logConnection(channel, "refused", peer);
      s->abort();
      s->deleteLater();
      continue;
    }
    s->setSocketOption(QAbstractSocket::LowDelayOption, 1);
    auto c = std::make_unique<Connection>();
    c->socket = s;
    c->channel = channel;
    c->lastReceived = now();
    m_connections[s] = std::move(c);
    connect(s, &QTcpSocket::readyRead, this, [this, s] { onReadyRead(s); });
    connect(s, &QTcpSocket::disconnected, this, [this, s] { onDisconnected(s); });
    logConnection(channel, "open", peer);
    if (channel == Channel::Epson) {
      m_epsonClient = s;
      m_epson.clientConnected();
    }
  }
}

void SimServer::onDisconnected(QTcpSocket* socket) {
  const auto it = m_connections.find(socket);
  if (it == m_connections.end() || !it->second->socket) return;
  logConnection(it->second->channel, "closed", socket->peerAddress().toString() + ":" + QString::number(socket->peerPort()));
  if (socket == m_epsonClient) m_epsonClient = nullptr;
  for (auto s = m_syncOwner.begin(); s != m_syncOwner.end();) s = s->second == socket ? m_syncOwner.erase(s) : std::next(s);
  it->second->socket.clear();  // removed by purgeDead()
  QObject::disconnect(socket, nullptr, this, nullptr);
  socket->deleteLater();
}

void SimServer::onReadyRead(QTcpSocket* socket) {
  const auto it = m_connections.find(socket);
  if (it == m_connections.end()) return;
  Connection& c = *it->second;
  const QByteArray data = socket->readAll();
  c.lastReceived = now();
  const std::string_view bytes(data.constData(), static_cast<std::size_t>(data.size()));
  if (c.channel == Channel::Dashboard || c.channel == Channel::Motion) {
    link::DecodeBatch<link::DobotRequest> batch;
    c.requests.feed(bytes, batch);
    for (const auto& f : batch.faults)
      m_log.write(now(), "malformed", {{"port", channelName(c.channel)}, {"kind", link::to_string(f.kind)},
                                       {"reason", f.reason}, {"excerpt", f.excerpt}});
    for (const auto& r : batch.messages) {
      if (!c.socket) break;  // a command closed this connection
      handleDobot(c, r);
    }
  } else if (c.channel == Channel::Epson) {
    link::DecodeBatch<std::string> batch;
    c.lines.feed(bytes, batch);
    for (const auto& f : batch.faults)
      m_log.write(now(), "malformed", {{"port", "epson"}, {"kind", link::to_string(f.kind)}, {"reason", f.reason}});
    for (const auto& line : batch.messages) {
      const std::string reply = m_epson.handleLine(line, now());
      send(c, QByteArray::fromStdString(reply));
    }
  }
  // Feedback and detections clients have nothing to say: their bytes are ignored.
}

void SimServer::pushReply(Connection& c, const link::DobotReply& reply, bool ready, std::uint64_t token) {
  PendingReply p;
  p.ready = ready;
  p.token = token;
  p.bytes = ready ? QByteArray::fromStdString(link::encode_reply(reply)) : QByteArray::fromStdString(reply.echo);
  c.replies.push_back(std::move(p));
  pumpReplies(c);
}

void SimServer::pumpReplies(Connection& c) {
  while (!c.replies.empty() && c.replies.front().ready) {
    send(c, c.replies.front().bytes);
    c.replies.pop_front();
  }
}

void SimServer::handleDobot(Connection& c, const link::DobotRequest& request) {
  const double t = now();
  const std::string name = lower(request.name);
  if (c.channel == Channel::Dashboard && (name == "simfault" || name == "simtime")) {
    handleSimCommand(c, request, name);
    return;
  }
  if (m_refuseUntil && t < *m_refuseUntil) {
    const link::DobotReply rep{m_refuseId, "", request.text};
    m_log.write(t, "command", {{"port", channelName(c.channel)}, {"text", request.text}, {"error_id", m_refuseId},
                               {"reply", link::encode_reply(rep)}, {"refused_by_fault", true}});
    pushReply(c, rep);
    return;
  }
  if (c.channel == Channel::Dashboard) {
    const link::DobotReply rep = m_robot.dashboard(request, t);
    m_log.write(t, "command", {{"port", "dashboard"}, {"text", request.text}, {"error_id", rep.error_id},
                               {"reply", link::encode_reply(rep)}});
    pushReply(c, rep);
    return;
  }
  const std::uint64_t token = m_nextToken++;
  const std::optional<link::DobotReply> rep = m_robot.motion(request, t, token);
  if (rep) {
    m_log.write(t, "command", {{"port", "motion"}, {"text", request.text}, {"error_id", rep->error_id},
                               {"reply", link::encode_reply(*rep)}});
    pushReply(c, *rep);
    return;
  }
  m_log.write(t, "command", {{"port", "motion"}, {"text", request.text}, {"pending", true}});
  m_syncOwner[token] = c.socket.data();
  pushReply(c, link::DobotReply{0, "", request.text}, false, token);
}

void SimServer::handleSimCommand(Connection& c, const link::DobotRequest& request, const std::string& name) {
  const double t = now();
  link::DobotReply rep{0, "", request.text};
  if (name == "simtime") {
    if (!request.params.empty()) rep.error_id = link::kErrorParameterCount;
    else rep.values = link::format_number(t);
  } else {
    const FaultParse parsed = parseFault(request.params);
    if (!parsed.ok()) {
      rep.error_id = parsed.errorId;
      m_log.write(t, "command", {{"port", "dashboard"}, {"text", request.text}, {"error_id", rep.error_id},
                                 {"reply", link::encode_reply(rep)}, {"reason", parsed.message}});
      pushReply(c, rep);
      return;
    }
    // Reply first, so that a fault that closes this connection still answers; but a port that
    // goes down stops listening before the client can see the reply and reconnect.
    if (parsed.spec.kind == FaultSpec::Kind::Down) setListening(parsed.spec.target, false);
    m_log.write(t, "command", {{"port", "dashboard"}, {"text", request.text}, {"error_id", 0}, {"reply", link::encode_reply(rep)}});
    pushReply(c, rep);
    applyFault(parsed.spec, "command");
    return;
  }
  m_log.write(t, "command", {{"port", "dashboard"}, {"text", request.text}, {"error_id", rep.error_id},
                             {"reply", link::encode_reply(rep)}});
  pushReply(c, rep);
}

void SimServer::applyFault(const FaultSpec& spec, const char* source) {
  const double t = now();
  m_log.write(t, "fault", {{"spec", spec.text}, {"source", source}});
  switch (spec.kind) {
    case FaultSpec::Kind::Drop:
      if (spec.seconds <= 0.0) closeTarget(spec.target, "drop");
      else m_scheduled.push_back({t + spec.seconds, spec, false});
      break;
    case FaultSpec::Kind::Down:
      // Stop listening first: a client that sees its connection drop and reconnects at once
      // must find the port closed.
      setListening(spec.target, false);
      closeTarget(spec.target, "down");
      m_scheduled.push_back({t + spec.seconds, spec, true});
      break;
    case FaultSpec::Kind::Stall:
      m_stallUntil = spec.seconds > 0.0 ? t + spec.seconds : kForever;
      break;
    case FaultSpec::Kind::Refuse:
      m_refuseUntil = spec.seconds > 0.0 ? t + spec.seconds : kForever;
      m_refuseId = spec.id;
      break;
    case FaultSpec::Kind::Alarm: {
      const link::DobotAlarmTable table;
      const link::DobotAlarm a = table.describe(spec.servo > 0 ? link::AlarmSource::Servo : link::AlarmSource::Controller,
                                                spec.id, spec.servo);
      m_robot.raiseAlarm(spec.id, spec.servo, a.text, t);
      break;
    }
    case FaultSpec::Kind::Estop:
      m_robot.emergencyStop(t, "SimFault");
      break;
    case FaultSpec::Kind::Pause:
      m_robot.setPaused(true, t, "SimFault");
      break;
    case FaultSpec::Kind::Latency:
      m_latencyMs = spec.latencyMs;
      m_jitterMs = spec.jitterMs;
      break;
    case FaultSpec::Kind::Split:
      m_splitMax = spec.count;
      break;
    case FaultSpec::Kind::Coalesce:
      m_coalesce = spec.count;
      break;
    case FaultSpec::Kind::Clear:
      m_stallUntil.reset();
      m_refuseUntil.reset();
      m_latencyMs = m_jitterMs = 0.0;
      m_splitMax = 0;
      m_coalesce = 1;
      for (const auto& s : m_scheduled)
        if (s.relisten) setListening(s.spec.target, true);
      m_scheduled.clear();
      for (auto& [socket, c] : m_connections)
        if (!c->coalesced.isEmpty()) {
          send(*c, c->coalesced);
          c->coalesced.clear();
          c->coalescedItems = 0;
        }
      break;
  }
}

void SimServer::closeTarget(FaultTarget target, const char* why) {
  std::vector<QTcpSocket*> victims;
  for (auto& [socket, c] : m_connections)
    if (hits(target, c->channel)) victims.push_back(socket);
  for (QTcpSocket* s : victims) {
    const auto it = m_connections.find(s);
    if (it == m_connections.end()) continue;
    if (!it->second->socket) continue;
    m_log.write(now(), "connection", {{"port", channelName(it->second->channel)}, {"state", "dropped"}, {"why", why}});
    QObject::disconnect(s, nullptr, this, nullptr);
    if (s == m_epsonClient) m_epsonClient = nullptr;
    for (auto o = m_syncOwner.begin(); o != m_syncOwner.end();) o = o->second == s ? m_syncOwner.erase(o) : std::next(o);
    // The Connection may be in use up the stack (a SimFault read from it): it is removed by
    // purgeDead() from the event loop.
    it->second->socket.clear();
    it->second->outbox.clear();
    s->abort();
    s->deleteLater();
  }
  if ((target == FaultTarget::Encoder || target == FaultTarget::All) && m_modbus &&
      m_modbus->state() == QModbusDevice::ConnectedState) {
    m_log.write(now(), "connection", {{"port", "encoder"}, {"state", "dropped"}, {"why", why}});
    m_modbus->disconnectDevice();
    QString error;
    if (!listenEncoder(error)) m_log.write(now(), "error", {{"what", "encoder relisten failed: " + error.toStdString()}});
  }
}

void SimServer::setListening(FaultTarget target, bool on) {
  for (int i = 0; i < kChannelCount; ++i) {
    const auto channel = static_cast<Channel>(i);
    if (!hits(target, channel)) continue;
    if (on) {
      QString error;
      if (!m_servers[static_cast<std::size_t>(i)]->isListening() && !listenChannel(channel, error))
        m_log.write(now(), "error", {{"what", std::string("relisten ") + channelName(channel) + ": " + error.toStdString()}});
    } else {
      m_servers[static_cast<std::size_t>(i)]->close();
    }
    m_log.write(now(), "listening", {{"port", channelName(channel)}, {"on", on}});
  }
  if (target == FaultTarget::Encoder || target == FaultTarget::All) {
    if (on) {
      QString error;
      if (m_modbus->state() != QModbusDevice::ConnectedState && !listenEncoder(error))
        m_log.write(now(), "error", {{"what", "encoder relisten failed: " + error.toStdString()}});
    } else {
      m_modbus->disconnectDevice();
    }
    m_log.write(now(), "listening", {{"port", "encoder"}, {"on", on}});
  }
}

void SimServer::send(Connection& c, const QByteArray& bytes) {
  if (!c.socket || bytes.isEmpty()) return;
  const qint64 nowNs = wallNs();
  qint64 delayNs = 0;
  if (m_latencyMs > 0.0) {
    std::uniform_real_distribution<double> u(-1.0, 1.0);
    const double ms = std::max(0.0, m_latencyMs + m_jitterMs * u(m_rng));
    delayNs = static_cast<qint64>(ms / m_settings.timeScale * 1e6);
  }
  qint64 due = std::max(nowNs + delayNs, c.lastDueNs);
  if (m_splitMax > 0) {
    std::uniform_int_distribution<int> size(1, m_splitMax);
    for (qsizetype pos = 0; pos < bytes.size();) {
      const qsizetype n = std::min<qsizetype>(size(m_rng), bytes.size() - pos);
      c.outbox.push_back({due, bytes.mid(pos, n)});
      pos += n;
      due += 1'000'000;  // pieces 1 ms (wall) apart, so the peer reads them separately
    }
    c.lastDueNs = due - 1'000'000;
  } else {
    c.outbox.push_back({due, bytes});
    c.lastDueNs = due;
  }
  // Write what is due now.
  bool wrote = false;
  while (!c.outbox.empty() && c.outbox.front().dueNs <= nowNs) {
    c.socket->write(c.outbox.front().bytes);
    c.outbox.pop_front();
    wrote = true;
  }
  if (wrote) c.socket->flush();
}

void SimServer::sendItem(Connection& c, const QByteArray& bytes) {
  if (m_coalesce <= 1) {
    send(c, bytes);
    return;
  }
  c.coalesced += bytes;
  if (++c.coalescedItems >= m_coalesce) {
    send(c, c.coalesced);
    c.coalesced.clear();
    c.coalescedItems = 0;
  }
}

void SimServer::flushOutboxes() {
  const qint64 nowNs = wallNs();
  for (auto& [socket, c] : m_connections) {
    if (!c->socket) continue;
    bool wrote = false;
    while (!c->outbox.empty() && c->outbox.front().dueNs <= nowNs) {
      c->socket->write(c->outbox.front().bytes);
      c->outbox.pop_front();
      wrote = true;
    }
    if (wrote) c->socket->flush();
  }
}

void SimServer::updateEncoder() {
  if (!m_modbus || m_modbus->state() != QModbusDevice::ConnectedState) return;
  const std::uint32_t raw = m_world.encoderRaw(now());
  if (!m_encoderFirst && raw == m_lastEncoderRaw) return;
  m_encoderFirst = false;
  m_lastEncoderRaw = raw;
  const auto table = m_settings.registers.table == link::RegisterTable::Holding ? QModbusDataUnit::HoldingRegisters
                                                                                : QModbusDataUnit::InputRegisters;
  const auto regs = link::split_count(raw, m_settings.registers);
  const auto address = static_cast<quint16>(m_settings.registers.address);
  m_modbus->setData(table, address, regs[0]);
  if (m_settings.registers.register_count() == 2) m_modbus->setData(table, static_cast<quint16>(address + 1), regs[1]);
}

void SimServer::stepOnce() {
  ++m_step;
  const double t = now();
  // Scheduled faults.
  for (std::size_t i = 0; i < m_scheduled.size();) {
    if (m_scheduled[i].at > t) {
      ++i;
      continue;
    }
    const Scheduled s = m_scheduled[i];
    m_scheduled.erase(m_scheduled.begin() + static_cast<std::ptrdiff_t>(i));
    if (s.relisten) setListening(s.spec.target, true);
    else closeTarget(s.spec.target, "drop");
  }
  if (m_stallUntil && t >= *m_stallUntil) {
    m_stallUntil.reset();
    m_log.write(t, "fault_end", {{"kind", "stall"}});
  }
  if (m_refuseUntil && t >= *m_refuseUntil) {
    m_refuseUntil.reset();
    m_log.write(t, "fault_end", {{"kind", "refuse"}});
  }
  // The Epson controller drops a silent client.
  if (m_epsonClient) {
    const auto it = m_connections.find(m_epsonClient.data());
    if (it != m_connections.end() && t - it->second->lastReceived > m_settings.epsonTimeout) {
      m_log.write(t, "epson_timeout", {{"silent_s", t - it->second->lastReceived}});
      closeTarget(FaultTarget::Epson, "epson silence timeout");
    }
  }
  if (m_settings.streamOnEnable && !m_world.streamStarted() && m_robot.everEnabled())
    m_world.startStream(t + m_settings.streamDelay);

  m_robot.step(t);
  for (const SyncDone& done : m_robot.takeSyncDone()) {
    const auto owner = m_syncOwner.find(done.token);
    if (owner == m_syncOwner.end()) continue;
    QTcpSocket* socket = owner->second;
    m_syncOwner.erase(owner);
    const auto it = m_connections.find(socket);
    if (it == m_connections.end()) continue;
    Connection& c = *it->second;
    for (PendingReply& p : c.replies)
      if (!p.ready && p.token == done.token) {
        const std::string echo = p.bytes.toStdString();
        const link::DobotReply rep{done.errorId, "", echo};
        p.bytes = QByteArray::fromStdString(link::encode_reply(rep));
        p.ready = true;
        m_log.write(t, "command", {{"port", "motion"}, {"text", echo}, {"error_id", done.errorId},
                                   {"reply", p.bytes.toStdString()}, {"completed", true}});
      }
    pumpReplies(c);
  }

  m_world.detectionClients = static_cast<int>(connections(Channel::Detections).size());
  std::vector<DueDetection> due;
  m_world.step(t, due);
  for (const DueDetection& d : due)
    for (Connection* c : connections(Channel::Detections)) sendItem(*c, QByteArray::fromStdString(d.line));

  if (m_step % m_settings.feedbackPeriodMs == 0 && !m_stallUntil) {
    const auto feedbackConns = connections(Channel::Feedback);
    if (!feedbackConns.empty()) {
      const QByteArray packet = QByteArray::fromStdString(link::encode_feedback(m_robot.feedback(t)));
      for (Connection* c : feedbackConns) sendItem(*c, packet);
    }
  }
  if (m_settings.duration && t >= *m_settings.duration) {
    stop();
    emit finished();
  }
}

std::int64_t SimServer::targetStep() const {
  return static_cast<std::int64_t>(std::floor(m_settings.timeScale * static_cast<double>(wallNs()) / 1e6));
}

void SimServer::tick() {
  if (!m_running) return;
  purgeDead();
  // Requests that arrived while the process was not scheduled are read before the steps they
  // waited through are caught up with: a client that kept the motion queue ahead in wall time
  // finds it not run dry.
  std::vector<QTcpSocket*> pending;
  for (const auto& [socket, c] : m_connections)
    if (c->socket && socket->bytesAvailable() > 0) pending.push_back(socket);
  for (QTcpSocket* socket : pending) onReadyRead(socket);
  const auto target = targetStep();
  while (m_running && m_step < target) stepOnce();
  updateEncoder();
  flushOutboxes();
}

void SimServer::catchUp() {
  // Inside the Modbus server's request handling: no step that could close a port (a scheduled
  // drop or relisten) runs here; the timer's tick does those.
  if (m_running) {
    const auto target = targetStep();
    double firstScheduled = kForever;
    for (const Scheduled& s : m_scheduled) firstScheduled = std::min(firstScheduled, s.at);
    while (m_running && m_step < target && static_cast<double>(m_step + 1) * 0.001 < firstScheduled) stepOnce();
  }
  updateEncoder();
}

}  // namespace pickline::robotsim
