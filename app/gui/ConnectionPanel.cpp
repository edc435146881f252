// The connection panel: editors for the three live sources, their state and latency, the
// reconnect options. Everything it shows is read from LiveConnections (refresh every 200 ms and
// on every state change); the only thing it does is connect and disconnect.
#include "ConnectionPanel.h"

#include <QCheckBox>
#include <QDoubleSpinBox>
#include <QFormLayout>
#include <QGridLayout>
#include <QGroupBox>
#include <QHBoxLayout>
#include <QLabel>
#include <QLineEdit>
#include <QPushButton>
#include <QRegularExpression>
#include <QSettings>
#include <QSpinBox>
#include <QTimer>
#include <algorithm>
#include <QVBoxLayout>

namespace pickline::gui {

namespace {

QSpinBox* portBox(QWidget* parent, const QString& name) {
  auto* b = new QSpinBox(parent);
  b->setRange(1, 65535);
  b->setObjectName(name);
  return b;
}

QString stateName(comms::LinkState s) {
  switch (s) {
    case comms::LinkState::Disconnected:
      return QObject::tr("disconnected");
    case comms::LinkState::Connecting:
      return QObject::tr("connecting");
    case comms::LinkState::Connected:
      return QObject::tr("connected");
    case comms::LinkState::WaitingToReconnect:
      return QObject::tr("waiting");
    case comms::LinkState::Failed:
      return QObject::tr("failed");
  }
  return {};
}

QString stateColor(comms::LinkState s) {
  switch (s) {
    case comms::LinkState::Connected:
      return QStringLiteral("#2a9d4f");
    case comms::LinkState::Connecting:
    case comms::LinkState::WaitingToReconnect:
      return QStringLiteral("#d08a00");
    case comms::LinkState::Failed:
      return QStringLiteral("#c62828");
    case comms::LinkState::Disconnected:
      break;
  }
  return QStringLiteral("#666666");
}

}  // namespace

ConnectionPanel::ConnectionPanel(LiveConnections* live, bool useSettings, QWidget* parent)
    : QWidget(parent), m_live(live), m_useSettings(useSettings), m_refresh(new QTimer(this)) {
  setObjectName(QStringLiteral("connectionPanel"));
  auto* top = new QVBoxLayout(this);
  top->setContentsMargins(6, 6, 6, 6);
  const struct {
    LiveSource source;
    QString title;
    QStringList portNames;
  } rows[] = {
      {LiveSource::Robot, tr("Robot (Dobot TCP/IP)"), {tr("dashboard"), tr("motion"), tr("feedback")}},
      {LiveSource::Encoder, tr("Belt encoder (Modbus TCP)"), {tr("port")}},
      {LiveSource::Detections, tr("Detections (camera)"), {tr("port")}},
  };
  for (const auto& r : rows) {
    const int i = static_cast<int>(r.source);
    const QString key = toString(r.source);
    auto* box = new QGroupBox(r.title, this);
    auto* g = new QGridLayout(box);
    g->setContentsMargins(6, 4, 6, 4);
    g->setVerticalSpacing(3);
    Row& row = m_rows[i];
    g->addWidget(new QLabel(tr("address"), box), 0, 0);
    row.host = new QLineEdit(box);
    row.host->setObjectName(key + QStringLiteral("Host"));
    g->addWidget(row.host, 0, 1, 1, 3);
    for (int p = 0; p < r.portNames.size(); ++p) {
      auto* l = new QLabel(r.portNames[p], box);
      row.ports[p] = portBox(box, key + QStringLiteral("Port%1").arg(p));
      auto* h = new QHBoxLayout;
      h->addWidget(l);
      h->addWidget(row.ports[p], 1);
      g->addLayout(h, 1, 1 + p);
    }
    if (r.source == LiveSource::Encoder) {
      m_countsPerMm = new QDoubleSpinBox(box);
      m_countsPerMm->setObjectName(QStringLiteral("countsPerMm"));
      m_countsPerMm->setRange(-1e6, 1e6);
      m_countsPerMm->setDecimals(3);
      m_countsPerMm->setSuffix(tr(" counts/mm"));
      g->addWidget(m_countsPerMm, 1, 2, 1, 2);
    }
    g->addWidget(new QLabel(tr("state"), box), 2, 0);
    row.state = new QLabel(box);
    row.state->setObjectName(key + QStringLiteral("State"));
    row.state->setTextInteractionFlags(Qt::TextSelectableByMouse);
    g->addWidget(row.state, 2, 1, 1, 2);
    row.button = new QPushButton(tr("Connect"), box);
    row.button->setObjectName(key + QStringLiteral("Connect"));
    g->addWidget(row.button, 2, 3);
    g->addWidget(new QLabel(tr("round trip"), box), 3, 0);
    row.latency = new QLabel(box);
    row.latency->setObjectName(key + QStringLiteral("Latency"));
    g->addWidget(row.latency, 3, 1, 1, 3);
    row.detail = new QLabel(box);
    row.detail->setObjectName(key + QStringLiteral("Detail"));
    row.detail->setWordWrap(true);
    row.detail->setStyleSheet(QStringLiteral("color: #555"));
    g->addWidget(row.detail, 4, 0, 1, 4);
    g->setColumnStretch(1, 1);
    g->setColumnStretch(2, 1);
    top->addWidget(box);
    connect(row.button, &QPushButton::clicked, this, [this, s = r.source] { toggle(s); });
  }

  auto* opts = new QGroupBox(tr("Link options (apply at the next connect)"), this);
  auto* f = new QFormLayout(opts);
  f->setContentsMargins(6, 4, 6, 4);
  m_autoReconnect = new QCheckBox(tr("reconnect after a loss, with backoff"), opts);
  m_autoReconnect->setObjectName(QStringLiteral("autoReconnect"));
  f->addRow(tr("auto-reconnect"), m_autoReconnect);
  auto* bh = new QHBoxLayout;
  m_backoffInitial = new QSpinBox(opts);
  m_backoffInitial->setObjectName(QStringLiteral("backoffInitial"));
  m_backoffInitial->setRange(1, 60000);
  m_backoffInitial->setSuffix(tr(" ms"));
  m_backoffMax = new QSpinBox(opts);
  m_backoffMax->setObjectName(QStringLiteral("backoffMax"));
  m_backoffMax->setRange(1, 3600000);
  m_backoffMax->setSuffix(tr(" ms"));
  bh->addWidget(m_backoffInitial, 1);
  bh->addWidget(new QLabel(tr("×2 up to"), opts));
  bh->addWidget(m_backoffMax, 1);
  f->addRow(tr("backoff"), bh);
  m_heartbeat = new QSpinBox(opts);
  m_heartbeat->setObjectName(QStringLiteral("heartbeat"));
  m_heartbeat->setRange(10, 600000);
  m_heartbeat->setSuffix(tr(" ms"));
  m_heartbeat->setToolTip(
      tr("No feedback packet (robot) or no answered poll (encoder) for this long counts as a lost link. "
         "The camera has none: it is silent while the belt is empty."));
  f->addRow(tr("heartbeat timeout"), m_heartbeat);
  top->addWidget(opts);
  auto* all = new QHBoxLayout;
  auto* connectAll = new QPushButton(tr("Connect all"), this);
  connectAll->setObjectName(QStringLiteral("connectAll"));
  auto* disconnectAll = new QPushButton(tr("Disconnect all"), this);
  disconnectAll->setObjectName(QStringLiteral("disconnectAll"));
  all->addWidget(connectAll);
  all->addWidget(disconnectAll);
  top->addLayout(all);
  top->addStretch(1);
  connect(connectAll, &QPushButton::clicked, this, [this] {
    m_live->setSettings(editedSettings());
    saveSettings();
    m_live->connectAll();
  });
  connect(disconnectAll, &QPushButton::clicked, this, [this] { m_live->disconnectAll(); });

  LiveSettings s;
  if (m_useSettings) {
    QSettings qs;
    s.load(qs);
  }
  setSettings(s);
  connect(m_live, &LiveConnections::stateChanged, this, [this](LiveSource src) { refreshRow(src); });
  connect(m_live, &LiveConnections::errorOccurred, this, [this](LiveSource src, const QString&) { refreshRow(src); });
  connect(m_refresh, &QTimer::timeout, this, &ConnectionPanel::refresh);
  m_refresh->start(200);
  refresh();
}

ConnectionPanel::~ConnectionPanel() { saveSettings(); }

LiveSettings ConnectionPanel::editedSettings() const {
  LiveSettings s = m_live ? m_live->settings() : LiveSettings{};
  s.robotHost = m_rows[0].host->text().trimmed();
  s.dashboardPort = static_cast<quint16>(m_rows[0].ports[0]->value());
  s.motionPort = static_cast<quint16>(m_rows[0].ports[1]->value());
  s.feedbackPort = static_cast<quint16>(m_rows[0].ports[2]->value());
  s.encoderHost = m_rows[1].host->text().trimmed();
  s.encoderPort = static_cast<quint16>(m_rows[1].ports[0]->value());
  s.countsPerMm = m_countsPerMm->value() == 0.0 ? s.countsPerMm : m_countsPerMm->value();
  s.detectionsHost = m_rows[2].host->text().trimmed();
  s.detectionsPort = static_cast<quint16>(m_rows[2].ports[0]->value());
  s.autoReconnect = m_autoReconnect->isChecked();
  s.backoffInitialMs = m_backoffInitial->value();
  s.backoffMaxMs = std::max(m_backoffMax->value(), m_backoffInitial->value());
  s.heartbeatMs = m_heartbeat->value();
  return s;
}

void ConnectionPanel::setSettings(const LiveSettings& s) {
  m_rows[0].host->setText(s.robotHost);
  m_rows[0].ports[0]->setValue(s.dashboardPort);
  m_rows[0].ports[1]->setValue(s.motionPort);
  m_rows[0].ports[2]->setValue(s.feedbackPort);
  m_rows[1].host->setText(s.encoderHost);
  m_rows[1].ports[0]->setValue(s.encoderPort);
  m_countsPerMm->setValue(s.countsPerMm);
  m_rows[2].host->setText(s.detectionsHost);
  m_rows[2].ports[0]->setValue(s.detectionsPort);
  m_autoReconnect->setChecked(s.autoReconnect);
  m_backoffInitial->setValue(s.backoffInitialMs);
  m_backoffMax->setValue(s.backoffMaxMs);
  m_heartbeat->setValue(s.heartbeatMs);
  m_live->setSettings(s);
}

void ConnectionPanel::saveSettings() const {
  if (!m_useSettings) return;
  QSettings qs;
  editedSettings().save(qs);
}

void ConnectionPanel::toggle(LiveSource source) {
  if (m_live->isActive(source)) {
    m_live->disconnectSource(source);
  } else {
    m_live->setSettings(editedSettings());
    saveSettings();
    m_live->connectSource(source);
  }
  refreshRow(source);
}

void ConnectionPanel::refresh() {
  for (auto s : {LiveSource::Robot, LiveSource::Encoder, LiveSource::Detections}) refreshRow(s);
}

QString ConnectionPanel::stateText(LiveSource source) const {
  return m_rows[static_cast<int>(source)].state->text().remove(QRegularExpression(QStringLiteral("<[^>]*>")));
}
QString ConnectionPanel::latencyText(LiveSource source) const {
  return m_rows[static_cast<int>(source)].latency->text();
}
QString ConnectionPanel::detailText(LiveSource source) const {
  return m_rows[static_cast<int>(source)].detail->text();
}
QPushButton* ConnectionPanel::connectButton(LiveSource source) const {
  return m_rows[static_cast<int>(source)].button;
}

void ConnectionPanel::refreshRow(LiveSource source) {
  Row& row = m_rows[static_cast<int>(source)];
  const bool active = m_live->isActive(source);
  const LiveStatus st = m_live->status(source);
  QString state = stateName(st.state);
  if (st.state == comms::LinkState::WaitingToReconnect)
    state = tr("waiting (attempt %1, next in %2 s)").arg(st.attempt).arg(st.nextDelayS, 0, 'f', 2);
  const QString html = QStringLiteral("<b style='color:%1'>%2</b>").arg(stateColor(st.state), state.toHtmlEscaped());
  if (row.state->text() != html) row.state->setText(html);
  QString latency;
  if (source == LiveSource::Detections)
    latency = st.lastMessageAgeMs < 0 ? tr("one-way stream (no line yet)")
                                      : tr("one-way stream, last line %1 s ago").arg(st.lastMessageAgeMs * 1e-3, 0, 'f', 1);
  else if (st.rttLastMs < 0)
    latency = QStringLiteral("—");
  else
    latency = tr("%1 ms (p95 %2 ms)").arg(st.rttLastMs, 0, 'f', 2).arg(st.rttP95Ms, 0, 'f', 2);
  if (row.latency->text() != latency) row.latency->setText(latency);
  QString detail;
  if (active) {
    const char* what = source == LiveSource::Robot     ? "feedback packets"
                       : source == LiveSource::Encoder ? "encoder readings"
                                                       : "detections";
    detail = tr("%1 %2, %3 connection(s)").arg(st.messages).arg(QLatin1String(what)).arg(st.connects);
    if (source == LiveSource::Robot && m_live->robot() && m_live->robot()->hasFeedback())
      detail += tr(", mode %1 (%2)")
                    .arg(m_live->robot()->robotMode())
                    .arg(QString::fromLatin1(link::to_string(m_live->robot()->lastFeedback().state.condition)));
    if (source == LiveSource::Encoder && m_live->encoder() && m_live->encoder()->hasSample())
      detail += tr(", belt %1 mm/s").arg(m_live->encoder()->latest().speedMmPerS, 0, 'f', 1);
  }
  if (!st.lastError.isEmpty()) detail += (detail.isEmpty() ? QString() : QStringLiteral("\n")) + tr("last error: %1").arg(st.lastError);
  if (row.detail->text() != detail) row.detail->setText(detail);
  const QString button = active ? tr("Disconnect") : tr("Connect");
  if (row.button->text() != button) row.button->setText(button);
  row.host->setEnabled(!active);
  for (auto* p : row.ports)
    if (p) p->setEnabled(!active);
}

}  // namespace pickline::gui
