#pragma once
//! \file Replay as a link like the others (QGroundControl's log replay): a ReplayLink delivers
//! recorded chunks with their recorded time stamps and takes the recorded link states, so the
//! sessions and everything above them cannot tell it from a live link. What a consumer writes to
//! it goes nowhere (a recording cannot answer) but is kept for comparison with the recording.
//! ReplayPlayer plays a recording (docs/recording.md) through ReplayLinks: play, pause, seek and
//! speed 0.1x-50x, paced against the wall clock and re-anchored on play, seek and speed changes.

#include <QElapsedTimer>
#include <QHash>
#include <QObject>
#include <QTimer>
#include <functional>
#include <memory>

#include "LinkInterface.h"
#include "LinkManager.h"
#include "pickline/record/recording.hpp"

namespace pickline::comms {

class ReplayLink : public LinkInterface {
  Q_OBJECT
 public:
  explicit ReplayLink(QString name, QObject* parent = nullptr);

  //! Delivers recorded bytes as if the transport had read them (bytesReceived).
  void replayChunk(const QByteArray& data, qint64 receivedNs, qint64 requestNs);
  //! The recorded link's state (isConnected(), stateChanged).
  void replayState(LinkState state);
  //! The recorded connected() / disconnected() signal.
  void replaySignal(bool connected);
  //! Bytes consumers wrote to the link, in order (a replay sends nothing anywhere).
  [[nodiscard]] const QList<QByteArray>& written() const { return m_written; }

 signals:
  //! A consumer wrote `data` (what the live link would have sent).
  void bytesWritten(const QByteArray& data);

 protected:
  void startAttempt() override {}
  void closeTransport() override {}
  bool transportWrite(const QByteArray& data, QString* why) override;

 private:
  QList<QByteArray> m_written;
};

//! State of a ReplayPlayer.
enum class ReplayState { Paused, Playing, Finished };

//! Plays a recording through ReplayLinks made by a LinkManager (setLinkFactory), or standalone.
//! Dispatches the traffic records (Received, State, Signal) at their recorded pace times speed.
class ReplayPlayer : public QObject {
  Q_OBJECT
 public:
  //! Slowest and fastest speed.
  static constexpr double kMinSpeed = 0.1;
  static constexpr double kMaxSpeed = 50.0;

  explicit ReplayPlayer(QObject* parent = nullptr);
  ~ReplayPlayer() override;

  //! Loads a recording (read_recording); false with `error` for a file that is not one. An
  //! orphaned recording (no End record) plays up to its last whole record.
  bool open(const QString& path, QString* error = nullptr);
  //! Uses an already read recording.
  void setRecording(record::Recording recording);
  [[nodiscard]] const record::Recording& recording() const { return m_recording; }

  //! The link that plays the recorded link `name` (created on first use; owned by the player
  //! unless a LinkManager's factory took it: see linkFactory()).
  ReplayLink* link(const QString& name);
  //! A factory for LinkManager::setLinkFactory: sessions built on the manager get the player's links.
  [[nodiscard]] std::function<LinkInterface*(const QString&)> linkFactory();

  //! First and last time stamp of the traffic [ns, recorded clock].
  [[nodiscard]] qint64 startNs() const { return m_startNs; }
  [[nodiscard]] qint64 endNs() const { return m_endNs; }
  //! Recorded time of the last dispatched record [ns].
  [[nodiscard]] qint64 positionNs() const { return m_positionNs; }
  [[nodiscard]] double speed() const { return m_speed; }
  [[nodiscard]] ReplayState state() const { return m_state; }
  //! Records dispatched since open or the last seek.
  [[nodiscard]] quint64 dispatched() const { return m_dispatched; }

  //! The wall clock the pacing uses [ns] (default: rawMonotonicNs; tests pass their own).
  void setWallClock(std::function<qint64()> clock) { m_wall = std::move(clock); }

 public slots:
  void play();
  void pause();
  //! Speed factor in [kMinSpeed, kMaxSpeed]; false (and no change) outside.
  bool setSpeed(double speed);
  //! Jumps to recorded time `ns`: every link drops its connection (decoders resync), the link
  //! states at `ns` are restored, and the traffic continues from the first record at or after it.
  void seek(qint64 ns);
  //! Dispatches every record due at the current wall time (the timer calls it; tests may too).
  void pump();

 signals:
  void stateChanged(pickline::comms::ReplayState state);
  void positionChanged(qint64 ns);
  void finished();

 private:
  void anchor();
  void dispatch(const record::Record& r);
  [[nodiscard]] qint64 recordTime(const record::Record& r) const { return r.time_ns; }
  [[nodiscard]] bool isTraffic(const record::Record& r) const;

  record::Recording m_recording;
  std::vector<QString> m_names;
  QHash<QString, ReplayLink*> m_links;
  std::vector<std::unique_ptr<ReplayLink>> m_owned;
  std::size_t m_next{0};
  qint64 m_startNs{0};
  qint64 m_endNs{0};
  qint64 m_positionNs{0};
  qint64 m_anchorWall{0};
  qint64 m_anchorRec{0};
  double m_speed{1.0};
  quint64 m_dispatched{0};
  ReplayState m_state{ReplayState::Paused};
  QTimer m_timer;
  std::function<qint64()> m_wall;
};

}  // namespace pickline::comms

Q_DECLARE_METATYPE(pickline::comms::ReplayState)
