// Detections session: decoder per stream, counters across reconnects.
#include "DetectionsSession.h"

namespace pickline::comms {

DetectionsSession::DetectionsSession(LinkManager& manager, DetectionsSessionConfig config, QObject* parent)
    : QObject(parent), m_manager(&manager) {
  qRegisterMetaType<pickline::comms::DetectionSample>();
  qRegisterMetaType<pickline::link::DetectionFault>();
  m_link = manager.createLink(config.link);
  connect(m_link, &LinkInterface::bytesReceived, this, &DetectionsSession::onBytes);
  connect(m_link, &LinkInterface::connected, this, [this] { m_decoder.drop_pending(); });
}

DetectionsSession::~DetectionsSession() {
  // The session created its links: close and delete them with it (unless the manager went first).
  for (LinkInterface* l : {static_cast<LinkInterface*>(m_link.data())})
    if (m_manager && l) m_manager->destroyLink(l);
}

void DetectionsSession::connectSession() {
  if (m_link) m_link->connectLink();
}
void DetectionsSession::disconnectSession() {
  if (m_link) m_link->disconnectLink();
}

void DetectionsSession::onBytes(const LinkChunk& chunk) {
  std::vector<link::Detection> detections;
  std::vector<link::DetectionFault> faults;
  m_decoder.feed(std::string_view(chunk.data.constData(), static_cast<std::size_t>(chunk.data.size())),
                 detections, faults);
  if (m_link) m_link->noteMessagesReceived(detections.size() + faults.size());
  for (auto& d : detections) emit detectionReceived(DetectionSample{std::move(d), chunk.receivedNs});
  for (const auto& f : faults) emit malformedLine(f);
}

}  // namespace pickline::comms
