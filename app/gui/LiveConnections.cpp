// The GUI's live sources: sessions of the link library created from the panel's settings. The
// links run on the LinkManager's worker thread; the sessions (protocol state) and this object live
// on the GUI thread and receive the links' data through queued signals (docs/link-layer.md).
#include "LiveConnections.h"

#include <QSettings>
#include <QTimer>
#include <algorithm>

namespace pickline::gui {

QString toString(LiveSource source) {
  switch (source) {
    case LiveSource::Robot:
      return QStringLiteral("robot");
    case LiveSource::Encoder:
      return QStringLiteral("encoder");
    case LiveSource::Detections:
      return QStringLiteral("detections");
  }
  return {};
}

void LiveSettings::load(QSettings& s) {
  const LiveSettings d;
  s.beginGroup(QStringLiteral("live"));
  robotHost = s.value(QStringLiteral("robotHost"), d.robotHost).toString();
  dashboardPort = static_cast<quint16>(s.value(QStringLiteral("dashboardPort"), d.dashboardPort).toUInt());
  motionPort = static_cast<quint16>(s.value(QStringLiteral("motionPort"), d.motionPort).toUInt());
  feedbackPort = static_cast<quint16>(s.value(QStringLiteral("feedbackPort"), d.feedbackPort).toUInt());
  encoderHost = s.value(QStringLiteral("encoderHost"), d.encoderHost).toString();
  encoderPort = static_cast<quint16>(s.value(QStringLiteral("encoderPort"), d.encoderPort).toUInt());
  countsPerMm = s.value(QStringLiteral("countsPerMm"), d.countsPerMm).toDouble();
  detectionsHost = s.value(QStringLiteral("detectionsHost"), d.detectionsHost).toString();
  detectionsPort = static_cast<quint16>(s.value(QStringLiteral("detectionsPort"), d.detectionsPort).toUInt());
  autoReconnect = s.value(QStringLiteral("autoReconnect"), d.autoReconnect).toBool();
  backoffInitialMs = std::max(1, s.value(QStringLiteral("backoffInitialMs"), d.backoffInitialMs).toInt());
  backoffMaxMs = std::max(backoffInitialMs, s.value(QStringLiteral("backoffMaxMs"), d.backoffMaxMs).toInt());
  heartbeatMs = std::max(10, s.value(QStringLiteral("heartbeatMs"), d.heartbeatMs).toInt());
  probePeriodMs = std::max(20, s.value(QStringLiteral("probePeriodMs"), d.probePeriodMs).toInt());
  s.endGroup();
}

void LiveSettings::save(QSettings& s) const {
  s.beginGroup(QStringLiteral("live"));
  s.setValue(QStringLiteral("robotHost"), robotHost);
  s.setValue(QStringLiteral("dashboardPort"), dashboardPort);
  s.setValue(QStringLiteral("motionPort"), motionPort);
  s.setValue(QStringLiteral("feedbackPort"), feedbackPort);
  s.setValue(QStringLiteral("encoderHost"), encoderHost);
  s.setValue(QStringLiteral("encoderPort"), encoderPort);
  s.setValue(QStringLiteral("countsPerMm"), countsPerMm);
  s.setValue(QStringLiteral("detectionsHost"), detectionsHost);
  s.setValue(QStringLiteral("detectionsPort"), detectionsPort);
  s.setValue(QStringLiteral("autoReconnect"), autoReconnect);
  s.setValue(QStringLiteral("backoffInitialMs"), backoffInitialMs);
  s.setValue(QStringLiteral("backoffMaxMs"), backoffMaxMs);
  s.setValue(QStringLiteral("heartbeatMs"), heartbeatMs);
  s.setValue(QStringLiteral("probePeriodMs"), probePeriodMs);
  s.endGroup();
}

QString LiveSettings::applySpec(const QString& spec) {
  for (const QString& item : spec.split(QLatin1Char(','), Qt::SkipEmptyParts)) {
    const qsizetype eq = item.indexOf(QLatin1Char('='));
    if (eq <= 0) return QStringLiteral("--connect: '%1' is not key=value").arg(item);
    const QString key = item.left(eq).trimmed();
    const QString value = item.mid(eq + 1).trimmed();
    bool ok = true;
    const auto port = [&](quint16& out) {
      const uint v = value.toUInt(&ok);
      ok = ok && v >= 1 && v <= 65535;
      if (ok) out = static_cast<quint16>(v);
    };
    const auto positive = [&](int& out, int lo) {
      const int v = value.toInt(&ok);
      ok = ok && v >= lo;
      if (ok) out = v;
    };
    if (key == QLatin1String("host")) {
      robotHost = encoderHost = detectionsHost = value;
    } else if (key == QLatin1String("robot_host")) {
      robotHost = value;
    } else if (key == QLatin1String("encoder_host")) {
      encoderHost = value;
    } else if (key == QLatin1String("detections_host")) {
      detectionsHost = value;
    } else if (key == QLatin1String("dashboard")) {
      port(dashboardPort);
    } else if (key == QLatin1String("motion")) {
      port(motionPort);
    } else if (key == QLatin1String("feedback")) {
      port(feedbackPort);
    } else if (key == QLatin1String("encoder")) {
      port(encoderPort);
    } else if (key == QLatin1String("detections")) {
      port(detectionsPort);
    } else if (key == QLatin1String("counts_per_mm")) {
      const double v = value.toDouble(&ok);
      ok = ok && v != 0.0;
      if (ok) countsPerMm = v;
    } else if (key == QLatin1String("heartbeat_ms")) {
      positive(heartbeatMs, 10);
    } else if (key == QLatin1String("backoff_ms")) {
      positive(backoffInitialMs, 1);
    } else if (key == QLatin1String("backoff_max_ms")) {
      positive(backoffMaxMs, 1);
    } else if (key == QLatin1String("reconnect")) {
      autoReconnect = value != QLatin1String("0");
    } else {
      return QStringLiteral("--connect: unknown key '%1' (host, robot_host, dashboard, motion, feedback, "
                            "encoder_host, encoder, counts_per_mm, detections_host, detections, heartbeat_ms, "
                            "backoff_ms, backoff_max_ms, reconnect)")
          .arg(key);
    }
    if (!ok)
      return QStringLiteral("--connect: %1 = '%2' is out of range (ports 1..65535, heartbeat_ms >= 10, "
                            "backoff_ms >= 1, counts_per_mm != 0)")
          .arg(key, value);
  }
  backoffMaxMs = std::max(backoffMaxMs, backoffInitialMs);
  return {};
}

link::ReconnectBackoff LiveSettings::backoff() const {
  link::ReconnectBackoff b;
  b.enabled = autoReconnect;
  b.initial_delay = backoffInitialMs * 1e-3;
  b.max_delay = std::max(backoffMaxMs, backoffInitialMs) * 1e-3;
  b.factor = 2.0;
  b.max_attempts = 0;
  return b;
}

LiveConnections::LiveConnections(QObject* parent)
    : QObject(parent), m_manager(std::make_unique<comms::LinkManager>()), m_probe(new QTimer(this)) {
  qRegisterMetaType<pickline::gui::LiveSource>();
  connect(m_probe, &QTimer::timeout, this, &LiveConnections::probe);
}

LiveConnections::~LiveConnections() {
  // Sessions first (they destroy their links through the manager), then the manager's thread.
  m_robot.reset();
  m_encoder.reset();
  m_detections.reset();
  m_manager.reset();
}

void LiveConnections::setSettings(const LiveSettings& settings) { m_settings = settings; }

void LiveConnections::watch(LiveSource source, comms::LinkInterface* link) {
  connect(link, &comms::LinkInterface::stateChanged, this, [this, source](comms::LinkState) {
    emit stateChanged(source);
  });
  connect(link, &comms::LinkInterface::errorOccurred, this, [this, source](const QString& message) {
    m_lastError[static_cast<int>(source)] = message;
    emit errorOccurred(source, message);
  });
}

void LiveConnections::connectSource(LiveSource source) {
  disconnectSource(source);
  const int i = static_cast<int>(source);
  m_lastError[i].clear();
  m_messages[i] = 0;
  switch (source) {
    case LiveSource::Robot: {
      comms::DobotSessionConfig c;
      c.host = m_settings.robotHost;
      c.dashboardPort = m_settings.dashboardPort;
      c.motionPort = m_settings.motionPort;
      c.feedbackPort = m_settings.feedbackPort;
      c.feedbackTimeoutMs = m_settings.heartbeatMs;
      c.backoff = m_settings.backoff();
      m_robot = std::make_unique<comms::DobotSession>(*m_manager, c);
      for (auto* l : linksOf(source)) watch(source, l);
      connect(m_robot.get(), &comms::DobotSession::feedbackReceived, this,
              [this](const comms::DobotFeedbackSample& s) {
                ++m_messages[0];
                emit robotFeedback(s);
              });
      m_robot->connectSession();
      m_probe->start(m_settings.probePeriodMs);
      break;
    }
    case LiveSource::Encoder: {
      comms::EncoderSessionConfig c;
      c.link.host = m_settings.encoderHost;
      c.link.port = m_settings.encoderPort;
      // The heartbeat of a polled link: polls every 10 ms, lost after heartbeatMs without an answer.
      c.link.responseTimeoutMs = std::max(10, m_settings.heartbeatMs / 3);
      c.link.failuresBeforeReconnect = 3;
      c.link.backoff = m_settings.backoff();
      c.scale.counts_per_mm = m_settings.countsPerMm;
      m_encoder = std::make_unique<comms::EncoderSession>(*m_manager, c);
      for (auto* l : linksOf(source)) watch(source, l);
      connect(m_encoder.get(), &comms::EncoderSession::sampleReceived, this,
              [this](const comms::EncoderSample& s) {
                ++m_messages[1];
                emit encoderSample(s);
              });
      m_encoder->connectSession();
      break;
    }
    case LiveSource::Detections: {
      comms::DetectionsSessionConfig c;
      c.link.host = m_settings.detectionsHost;
      c.link.port = m_settings.detectionsPort;
      c.link.backoff = m_settings.backoff();
      // No heartbeat: a camera is silent while the belt is empty (DetectionsSessionConfig).
      m_detections = std::make_unique<comms::DetectionsSession>(*m_manager, c);
      for (auto* l : linksOf(source)) watch(source, l);
      connect(m_detections.get(), &comms::DetectionsSession::detectionReceived, this,
              [this](const comms::DetectionSample& s) {
                ++m_messages[2];
                emit detectionReceived(s);
              });
      m_detections->connectSession();
      break;
    }
  }
  emit stateChanged(source);
}

void LiveConnections::disconnectSource(LiveSource source) {
  switch (source) {
    case LiveSource::Robot:
      if (!m_robot) return;
      m_probe->stop();
      m_robot.reset();
      break;
    case LiveSource::Encoder:
      if (!m_encoder) return;
      m_encoder.reset();
      break;
    case LiveSource::Detections:
      if (!m_detections) return;
      m_detections.reset();
      break;
  }
  emit stateChanged(source);
}

void LiveConnections::connectAll() {
  for (auto s : {LiveSource::Robot, LiveSource::Encoder, LiveSource::Detections}) connectSource(s);
}

void LiveConnections::disconnectAll() {
  for (auto s : {LiveSource::Robot, LiveSource::Encoder, LiveSource::Detections}) disconnectSource(s);
}

bool LiveConnections::isActive(LiveSource source) const { return !linksOf(source).isEmpty(); }

QList<comms::LinkInterface*> LiveConnections::linksOf(LiveSource source) const {
  QList<comms::LinkInterface*> out;
  switch (source) {
    case LiveSource::Robot:
      if (m_robot)
        for (comms::LinkInterface* l : {static_cast<comms::LinkInterface*>(m_robot->dashboardLink()),
                                        static_cast<comms::LinkInterface*>(m_robot->motionLink()),
                                        static_cast<comms::LinkInterface*>(m_robot->feedbackLink())})
          if (l) out.push_back(l);
      break;
    case LiveSource::Encoder:
      if (m_encoder && m_encoder->link()) out.push_back(m_encoder->link());
      break;
    case LiveSource::Detections:
      if (m_detections && m_detections->link()) out.push_back(m_detections->link());
      break;
  }
  return out;
}

LiveStatus LiveConnections::status(LiveSource source) const {
  LiveStatus st;
  const auto links = linksOf(source);
  const int i = static_cast<int>(source);
  st.lastError = m_lastError[i];
  st.messages = m_messages[i];
  if (links.isEmpty()) return st;
  // The source's state is its worst link's: failed > waiting > connecting > disconnected > connected.
  const auto rank = [](comms::LinkState s) {
    switch (s) {
      case comms::LinkState::Failed:
        return 4;
      case comms::LinkState::WaitingToReconnect:
        return 3;
      case comms::LinkState::Connecting:
        return 2;
      case comms::LinkState::Disconnected:
        return 1;
      case comms::LinkState::Connected:
        return 0;
    }
    return 0;
  };
  const qint64 now = comms::monotonicNs();
  st.state = comms::LinkState::Connected;
  for (auto* l : links) {
    const auto s = l->state();
    if (rank(s) > rank(st.state)) st.state = s;
    const auto stats = l->statistics();
    st.connects += stats.connects;
    st.attempt = std::max(st.attempt, l->attempt());
  }
  // Round trip: the dashboard's (RobotMode probes and every other request) or the Modbus polls';
  // the detections are a one-way stream. Message age: the feedback / encoder / detections link.
  comms::LinkInterface* rttLink = source == LiveSource::Robot ? links.front() : links.back();
  comms::LinkInterface* dataLink = links.back();
  const auto rs = rttLink->statistics();
  if (source != LiveSource::Detections && rs.rttSamples > 0) {
    st.rttLastMs = rs.rttLastMs;
    st.rttP95Ms = rs.rttP95Ms;
  }
  st.lastMessageAgeMs = dataLink->statistics().lastMessageAgeMs(now);
  if (st.state == comms::LinkState::WaitingToReconnect)
    st.nextDelayS = links.front()->backoff().delay(std::max(0, st.attempt - 1));
  return st;
}

void LiveConnections::probe() {
  if (!m_robot || !m_robot->isConnected()) return;
  if (m_robot->pendingRequests() > 0) return;  // one probe at a time; a slow reply is not piled on
  link::DobotCall call;
  call.command = link::DobotCommand::RobotMode;
  m_robot->send(call);
}

}  // namespace pickline::gui
