#pragma once
//! \file The one interface of every live source (QGroundControl's LinkInterface): a transport
//! that connects, reconnects with exponential backoff, delivers time-stamped chunks of bytes and
//! sends bytes under a bound. It knows nothing about the protocol: sessions decode the chunks
//! with pickline::link's codecs. Links live on the LinkManager's worker thread; their public
//! methods may be called from any thread (they are queued to the link's thread).

#include <QMutex>
#include <QObject>
#include <QTimer>
#include <atomic>
#include <memory>

#include "LinkTypes.h"
#include "pickline/link/reconnect_backoff.hpp"

namespace pickline::comms {

class LinkInterface : public QObject {
  Q_OBJECT
 public:
  LinkInterface(QString name, link::ReconnectBackoff backoff, QObject* parent = nullptr);
  ~LinkInterface() override;

  [[nodiscard]] QString name() const { return m_name; }
  //! Current state (any thread).
  [[nodiscard]] LinkState state() const { return m_state.load(); }
  [[nodiscard]] bool isConnected() const { return state() == LinkState::Connected; }
  //! Connected as the receivers of connected() / disconnected() last heard it: it changes in the
  //! call that emits them, on their thread. Sessions and the closed loop decide on this one, not
  //! on state() (which the link's thread changes at any moment), so a recorded run replays the
  //! same way (docs/recording.md).
  [[nodiscard]] bool isUp() const { return m_up.load(); }
  //! A snapshot of the counters (any thread).
  [[nodiscard]] LinkStatistics statistics() const;
  //! Reconnect attempts since the last successful connection.
  [[nodiscard]] int attempt() const { return m_attempt.load(); }
  [[nodiscard]] const link::ReconnectBackoff& backoff() const { return m_backoff; }

  //! Every chunk read or written goes to `recorder` (nullptr: none). Any thread.
  void setRecorder(std::shared_ptr<LinkRecorder> recorder);

  //! Record mode: bytesReceived(), connected() and disconnected() are emitted on `context`'s
  //! thread, each in one posted call that tells `tap` first (nullptr: emitted on the link's
  //! thread as usual). Set it before connecting. docs/recording.md.
  void setSignalTap(QObject* context, SignalTap* tap);

  //! Starts connecting (and reconnecting after a loss, per the backoff). Any thread.
  void connectLink();
  //! Closes the connection and stops reconnecting. Any thread.
  void disconnectLink();
  //! Sends `data` when connected and under the send-queue bound; otherwise the write is refused
  //! (statistics().writesRejected, writeRejected()). Any thread.
  void writeBytes(const QByteArray& data);
  //! Closes and reopens the connection now (a session that lost sync with its peer). Any thread.
  void restartLink(const QString& reason);

  //! Protocol-level accounting, called by the sessions (any thread).
  void noteMessagesReceived(quint64 count = 1);
  void noteMessageSent();
  void noteRoundTrip(double ms);

 signals:
  void connected();
  void disconnected();
  void bytesReceived(const pickline::comms::LinkChunk& chunk);
  void errorOccurred(const QString& message);
  void stateChanged(pickline::comms::LinkState state);
  void writeRejected(const QString& reason, qint64 bytes);

 protected:
  //! Transport hooks, called on the link's thread.
  virtual void startAttempt() = 0;    //!< begin one connection attempt
  virtual void closeTransport() = 0;  //!< drop the connection at once (no signals needed)
  //! Writes `data`; returns false with the reason when it must be refused.
  virtual bool transportWrite(const QByteArray& data, QString* why) = 0;

  //! For the transports: the attempt succeeded.
  void attemptSucceeded();
  //! For the transports: the connection was lost or the attempt failed; reconnects per backoff.
  void connectionLost(const QString& reason);
  //! For the transports: a read (stamped, counted, recorded, emitted).
  void deliver(QByteArray data, qint64 requestNs = 0);
  //! For replay: a read with the time stamps it was recorded with.
  void deliverStamped(QByteArray data, qint64 receivedNs, qint64 requestNs);
  //! For replay: the state the recorded link was in (stateChanged; no connected/disconnected).
  void replaySetState(LinkState state);
  //! For the transports: an error that does not (yet) drop the link (counted and emitted).
  void reportError(const QString& message);
  //! Sets isUp() and emits connected() / disconnected() now, on the calling thread: the live
  //! links from emitUp() (in the tapped call when recording), a replay where the recording has it.
  void signalUp(bool up);
  //! True while the user wants the link up.
  [[nodiscard]] bool wanted() const { return m_wanted; }

 private:
  void doConnect();
  void doDisconnect();
  void doWrite(const QByteArray& data);
  void setState(LinkState state);
  void countError();
  void emitChunk(const LinkChunk& chunk);
  void emitUp(bool up);

  const QString m_name;
  const link::ReconnectBackoff m_backoff;
  std::atomic<LinkState> m_state{LinkState::Disconnected};
  std::atomic<int> m_attempt{0};
  std::atomic<bool> m_up{false};  // see isUp()
  bool m_wanted{false};
  quint64 m_sequence{0};
  QTimer* m_reconnectTimer;
  mutable QMutex m_mutex;  // guards m_stats, m_rtt, m_recorder
  LinkStatistics m_stats;
  RoundTripWindow m_rtt;
  std::shared_ptr<LinkRecorder> m_recorder;
  std::atomic<QObject*> m_tapContext{nullptr};
  std::atomic<SignalTap*> m_tap{nullptr};
};

}  // namespace pickline::comms
