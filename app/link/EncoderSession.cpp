// Encoder session: each chunk is the registers of one poll (big-endian words); a wrong length is a
// protocol fault. The unwrapper is kept across reconnects: the PLC's counter keeps counting while
// the link is down, and the continuous count stays right as long as the belt moved less than half
// the counter's range meanwhile (docs/link-protocols.md).
#include "EncoderSession.h"

namespace pickline::comms {

EncoderSession::EncoderSession(LinkManager& manager, EncoderSessionConfig config, QObject* parent)
    : QObject(parent),
      m_manager(&manager),
      m_config(std::move(config)),
      m_unwrapper(m_config.link.registers.counter_bits),
      m_speed(m_config.speed) {
  qRegisterMetaType<pickline::comms::EncoderSample>();
  m_link = manager.createLink(m_config.link);
  connect(m_link, &LinkInterface::bytesReceived, this, &EncoderSession::onBytes);
}

EncoderSession::~EncoderSession() {
  // The session created its links: close and delete them with it (unless the manager went first).
  for (LinkInterface* l : {static_cast<LinkInterface*>(m_link.data())})
    if (m_manager && l) m_manager->destroyLink(l);
}

void EncoderSession::connectSession() {
  if (m_link) m_link->connectLink();
}
void EncoderSession::disconnectSession() {
  if (m_link) m_link->disconnectLink();
}

double EncoderSession::positionAt(qint64 timeNs) const {
  if (!hasSample()) return 0.0;
  return m_speed.position_at(static_cast<double>(timeNs - m_t0) * 1e-9);
}

double EncoderSession::positionOfRawCount(qint64 rawCount) const {
  const auto raw = static_cast<std::uint32_t>(static_cast<std::uint64_t>(rawCount) & 0xFFFFFFFFull);
  return m_config.scale.to_mm(m_unwrapper.unwrap_near(raw, m_last.count));
}

void EncoderSession::onBytes(const LinkChunk& chunk) {
  const int words = m_config.link.registers.register_count();
  if (chunk.data.size() != 2 * words) {
    emit protocolFault(
        QStringLiteral("encoder poll returned %1 bytes, expected %2").arg(chunk.data.size()).arg(2 * words));
    return;
  }
  std::array<std::uint16_t, 2> regs{0, 0};
  for (int i = 0; i < words; ++i) {
    const auto hi = static_cast<std::uint8_t>(chunk.data[2 * i]);
    const auto lo = static_cast<std::uint8_t>(chunk.data[2 * i + 1]);
    regs[static_cast<std::size_t>(i)] = static_cast<std::uint16_t>((hi << 8) | lo);
  }
  const std::uint32_t raw = link::combine_registers(
      std::span<const std::uint16_t>(regs.data(), static_cast<std::size_t>(words)), m_config.link.registers);
  const qint64 t =
      chunk.requestNs > 0 ? chunk.requestNs + (chunk.receivedNs - chunk.requestNs) / 2 : chunk.receivedNs;
  if (!hasSample()) m_t0 = t;
  EncoderSample s;
  s.timeNs = t;
  s.requestNs = chunk.requestNs;
  s.replyNs = chunk.receivedNs;
  s.raw = raw;
  s.count = m_unwrapper.update(raw);
  s.positionMm = m_config.scale.to_mm(s.count);
  m_speed.add(static_cast<double>(t - m_t0) * 1e-9, s.positionMm);
  s.speedValid = m_speed.ready();
  s.speedMmPerS = m_speed.speed();
  s.sequence = m_last.sequence + 1;
  m_last = s;
  emit sampleReceived(m_last);
}

}  // namespace pickline::comms
