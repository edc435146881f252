#pragma once
//! \file The camera's detection stream (`id,kind,x_mm,y_mm,angle_deg,encoder_count` lines) over a
//! TCP link: valid detections go to consumers, malformed lines are counted and reported, the
//! stream goes on; after a reconnect the half line of the old connection is dropped.

#include <QObject>
#include <QPointer>

#include "LinkManager.h"
#include "pickline/link/detections.hpp"

namespace pickline::comms {

//! Settings of the detections session (defaults: port 5030, no heartbeat: cameras are silent
//! while the belt is empty).
struct DetectionsSessionConfig {
  //! The TCP link.
  TcpLinkConfig link = [] {
    TcpLinkConfig c;
    c.name = QStringLiteral("detections");
    c.port = 5030;
    return c;
  }();
};

//! One detection with the time its line arrived.
struct DetectionSample {
  link::Detection detection;  //!< as sent by the camera
  qint64 receivedNs{0};       //!< when the link thread read the line's last bytes
};

class DetectionsSession : public QObject {
  Q_OBJECT
 public:
  DetectionsSession(LinkManager& manager, DetectionsSessionConfig config, QObject* parent = nullptr);
  ~DetectionsSession() override;
  [[nodiscard]] LinkInterface* link() const { return m_link; }
  void connectSession();
  void disconnectSession();
  //! Counters over every connection (lines, detections, malformed per reason).
  [[nodiscard]] const link::DetectionStats& stats() const { return m_decoder.stats(); }

 signals:
  void detectionReceived(const pickline::comms::DetectionSample& sample);
  void malformedLine(const pickline::link::DetectionFault& fault);

 private:
  void onBytes(const LinkChunk& chunk);
  QPointer<LinkManager> m_manager;
  QPointer<LinkInterface> m_link;
  link::DetectionStreamDecoder m_decoder;
};

}  // namespace pickline::comms

Q_DECLARE_METATYPE(pickline::comms::DetectionSample)
Q_DECLARE_METATYPE(pickline::link::DetectionFault)
