#pragma once
//! \file Types shared by every link: connection state, statistics, a received chunk with its
//! time stamps, and the recorder hook (issue 10's replay reads what a recorder wrote).

#include <QByteArray>
#include <QMetaType>
#include <QString>
#include <cstdint>
#include <vector>

namespace pickline::comms {

//! Nanoseconds of the monotonic clock that every link stamps its chunks with (std::chrono::steady_clock).
//! With a ClockHook installed, reads on the hook's thread go through it (record and replay).
[[nodiscard]] qint64 monotonicNs();

//! Sees every monotonicNs() read made on one thread (the thread that installed it): a recorder
//! writes each value down, a deterministic replay returns the recorded values in the same order
//! (docs/recording.md). Reads on other threads (the links' worker) are not hooked.
class ClockHook {
 public:
  virtual ~ClockHook() = default;
  //! `real`: the clock's value; returns what the caller gets.
  virtual qint64 onRead(qint64 real) = 0;
};
//! Installs `hook` for monotonicNs() reads on the calling thread (nullptr removes it). One hook
//! at a time; the caller keeps it alive until it is removed.
void setMonotonicClockHook(ClockHook* hook);
//! The steady clock, never hooked [ns].
[[nodiscard]] qint64 rawMonotonicNs();

//! Connection state of a link.
enum class LinkState {
  Disconnected,        //!< not connected and not trying (start state, or after disconnectLink())
  Connecting,          //!< an attempt is in progress
  Connected,           //!< up
  WaitingToReconnect,  //!< lost or refused; the next attempt is scheduled (backoff)
  Failed,              //!< gave up: the backoff's attempt budget is used up
};
//! "disconnected", "connecting", "connected", "waiting", "failed".
[[nodiscard]] QString toString(LinkState state);

//! One read of a transport, as delivered to the protocol decoder.
struct LinkChunk {
  QByteArray data;       //!< the bytes, in stream order
  qint64 receivedNs{0};  //!< monotonicNs() when the link thread read them
  qint64 requestNs{0};   //!< for request/reply transports (Modbus polls): when the request left; else 0
  quint64 sequence{0};   //!< chunk number on this link since construction (1, 2, ...)
};

//! Round-trip times kept for the statistics (the last 512).
class RoundTripWindow {
 public:
  void add(double ms);
  [[nodiscard]] double last() const { return m_last; }
  [[nodiscard]] double mean() const;
  [[nodiscard]] double percentile(double q) const;  //!< nearest rank, q in [0, 1]
  [[nodiscard]] quint64 count() const { return m_count; }

 private:
  std::vector<double> m_samples;
  std::size_t m_next{0};
  quint64 m_count{0};
  double m_last{0.0};
};

//! Counters of a link (a snapshot; LinkInterface::statistics()).
struct LinkStatistics {
  quint64 bytesReceived{0};      //!< [bytes]
  quint64 bytesSent{0};          //!< [bytes] accepted for sending
  quint64 chunksReceived{0};     //!< reads delivered
  quint64 messagesReceived{0};   //!< protocol messages (counted by the session)
  quint64 messagesSent{0};       //!< protocol messages (counted by the session)
  quint64 writesRejected{0};     //!< writes refused: not connected, or the send queue bound reached
  quint64 connects{0};           //!< successful connections
  quint64 reconnectAttempts{0};  //!< attempts scheduled by the backoff
  quint64 errors{0};             //!< errorOccurred() emissions
  qint64 lastReceivedNs{0};      //!< monotonicNs() of the last chunk (0 = never)
  double rttLastMs{0.0};         //!< last round trip reported by the session [ms]
  double rttMeanMs{0.0};         //!< mean of the last 512 [ms]
  double rttP95Ms{0.0};          //!< 95th percentile of the last 512 [ms]
  quint64 rttSamples{0};         //!< round trips reported
  //! Age of the last received chunk at `nowNs` [ms]; -1 when nothing was received yet.
  [[nodiscard]] double lastMessageAgeMs(qint64 nowNs) const {
    return lastReceivedNs == 0 ? -1.0 : static_cast<double>(nowNs - lastReceivedNs) * 1e-6;
  }
};

class LinkInterface;
//! Sees a link's received chunks and its connected()/disconnected() signals on the consumers'
//! thread, just before they are emitted there (LinkInterface::setSignalTap): a recording made
//! with it shows each at the place in the consumers' event order where they took it.
class SignalTap {
 public:
  virtual ~SignalTap() = default;
  virtual void tapChunk(LinkInterface* link, const LinkChunk& chunk) = 0;
  virtual void tapSignal(LinkInterface* link, bool connected) = 0;
};

//! Direction of a recorded chunk.
enum class RecordDirection { Received, Sent };

//! Receives every chunk a link reads or writes, with its time stamp, on the link's thread (so an
//! implementation must be thread-safe). A recorder writes the log a ReplayLink plays back.
class LinkRecorder {
 public:
  virtual ~LinkRecorder() = default;
  virtual void record(const QString& linkName, RecordDirection direction, const QByteArray& data,
                      qint64 ns) = 0;
};

}  // namespace pickline::comms

Q_DECLARE_METATYPE(pickline::comms::LinkChunk)
Q_DECLARE_METATYPE(pickline::comms::LinkState)
