#pragma once
//! \file The conveyor encoder: Modbus TCP polls (ModbusEncoderLink) -> raw count -> continuous
//! count (wrap-around undone) -> belt position [mm] and speed [mm/s] (least squares over a
//! window, pickline::link::BeltSpeedEstimator). A sample's time is the middle of its poll's
//! request and reply: the best estimate of when the PLC read its counter.

#include <QObject>
#include <QPointer>

#include "LinkManager.h"
#include "pickline/link/encoder.hpp"

namespace pickline::comms {

//! Settings of the encoder session.
struct EncoderSessionConfig {
  ModbusLinkConfig link;             //!< address, registers, poll period, timeouts, backoff
  link::EncoderScale scale;          //!< counts per mm (sign = direction)
  link::SpeedEstimatorConfig speed;  //!< speed window
};

//! One reading of the belt.
struct EncoderSample {
  qint64 timeNs{0};         //!< sample time (monotonicNs, middle of the poll)
  qint64 requestNs{0};      //!< the poll's request left (monotonicNs; 0 when unknown): the count is no older
  qint64 replyNs{0};        //!< its reply arrived (monotonicNs): the count is no newer
  quint32 raw{0};           //!< counter value as read
  qint64 count{0};          //!< continuous count (first reading = its raw value)
  double positionMm{0.0};   //!< count / counts_per_mm [mm]
  double speedMmPerS{0.0};  //!< belt speed [mm/s] (0 until speedValid)
  bool speedValid{false};   //!< the estimator has two samples in its window
  quint64 sequence{0};      //!< reading number since the session started
};

class EncoderSession : public QObject {
  Q_OBJECT
 public:
  EncoderSession(LinkManager& manager, EncoderSessionConfig config, QObject* parent = nullptr);
  ~EncoderSession() override;

  [[nodiscard]] const EncoderSessionConfig& config() const { return m_config; }
  [[nodiscard]] LinkInterface* link() const { return m_link; }
  void connectSession();
  void disconnectSession();

  [[nodiscard]] bool hasSample() const { return m_last.sequence > 0; }
  [[nodiscard]] const EncoderSample& latest() const { return m_last; }
  //! Belt position extrapolated to `timeNs` [mm].
  [[nodiscard]] double positionAt(qint64 timeNs) const;
  //! Position [mm] of a raw count latched near now (a camera's encoder_count), in the same
  //! continuous frame as latest().positionMm.
  [[nodiscard]] double positionOfRawCount(qint64 rawCount) const;
  [[nodiscard]] quint64 wraps() const { return m_unwrapper.wraps(); }

 signals:
  void sampleReceived(const pickline::comms::EncoderSample& sample);
  void protocolFault(const QString& reason);

 private:
  void onBytes(const LinkChunk& chunk);

  QPointer<LinkManager> m_manager;
  const EncoderSessionConfig m_config;
  QPointer<LinkInterface> m_link;
  link::CounterUnwrapper m_unwrapper;
  link::BeltSpeedEstimator m_speed;
  qint64 m_t0{0};
  EncoderSample m_last;
};

}  // namespace pickline::comms

Q_DECLARE_METATYPE(pickline::comms::EncoderSample)
