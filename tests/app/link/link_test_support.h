#pragma once
// Helpers of the link-layer tests: waiting on the event loop, and a TCP peer on 127.0.0.1 that
// lives in the test's thread (the links run on the LinkManager's worker thread).
#include <QCoreApplication>
#include <QElapsedTimer>
#include <QList>
#include <QPointer>
#include <QTcpServer>
#include <QTcpSocket>
#include <QThread>
#include <functional>
#include <random>

namespace pickline::testing {

//! Processes events until `condition` holds or `timeoutMs` passed; returns the condition.
inline bool waitFor(const std::function<bool()>& condition, int timeoutMs = 5000) {
  QElapsedTimer t;
  t.start();
  while (!condition()) {
    if (t.elapsed() > timeoutMs) return false;
    QCoreApplication::processEvents(QEventLoop::AllEvents, 5);
    QThread::usleep(200);
  }
  return true;
}

//! Processes events for `ms` milliseconds.
inline void pump(int ms) {
  QElapsedTimer t;
  t.start();
  while (t.elapsed() < ms) {
    QCoreApplication::processEvents(QEventLoop::AllEvents, 5);
    QThread::usleep(200);
  }
}

//! A TCP server on 127.0.0.1 (ephemeral port) that records what its clients send.
class LoopbackPeer : public QObject {
 public:
  explicit LoopbackPeer(quint16 port = 0) {
    m_server.listen(QHostAddress::LocalHost, port);
    QObject::connect(&m_server, &QTcpServer::newConnection, this, [this] {
      while (QTcpSocket* s = m_server.nextPendingConnection()) {
        ++m_accepted;
        m_clients.append(s);
        // Pieces leave as they are written (sendSplit): with Nagle's algorithm a 1-byte piece
        // waits for the ACK of the previous one, up to the peer's delayed-ACK time (40 ms) each.
        s->setSocketOption(QAbstractSocket::LowDelayOption, 1);
        QObject::connect(s, &QTcpSocket::readyRead, this, [this, s] {
          // Qt does not emit readyRead again for bytes that arrive while this handler runs (an
          // onData that answers with sendSplit turns the event loop, and the peer's next request
          // may come in then): read until nothing is left, or that request would wait forever.
          while (s->bytesAvailable() > 0) {
            const QByteArray data = s->readAll();
            m_received += data;
            if (onData) onData(s, data);
          }
        });
        QObject::connect(s, &QTcpSocket::disconnected, this, [this, s] {
          m_clients.removeAll(s);
          s->deleteLater();
        });
        if (onConnect) onConnect(s);
      }
    });
  }
  ~LoopbackPeer() override {
    // The sockets are the server's children: silence them before members go away.
    for (QTcpSocket* s : m_server.findChildren<QTcpSocket*>()) QObject::disconnect(s, nullptr, this, nullptr);
    QObject::disconnect(&m_server, nullptr, this, nullptr);
    m_server.close();
  }
  LoopbackPeer(const LoopbackPeer&) = delete;
  LoopbackPeer& operator=(const LoopbackPeer&) = delete;

  [[nodiscard]] quint16 port() const { return m_server.serverPort(); }
  [[nodiscard]] bool listening() const { return m_server.isListening(); }
  [[nodiscard]] int accepted() const { return m_accepted; }
  [[nodiscard]] int clients() const { return static_cast<int>(m_clients.size()); }
  [[nodiscard]] const QByteArray& received() const { return m_received; }
  void clearReceived() { m_received.clear(); }
  //! Sends to every client.
  void send(const QByteArray& data) {
    for (QTcpSocket* s : m_clients) {
      s->write(data);
      s->flush();
    }
  }
  //! Sends `data` in random pieces of 1..maxPiece bytes, each flushed on its own.
  void sendSplit(const QByteArray& data, std::mt19937& rng, int maxPiece) {
    for (qsizetype pos = 0; pos < data.size();) {
      const qsizetype n = 1 + static_cast<qsizetype>(rng() % static_cast<unsigned>(maxPiece));
      send(data.mid(pos, n));
      pos += n;
      QCoreApplication::processEvents();
    }
  }
  void closeClients() {
    const auto all = m_clients;
    for (QTcpSocket* s : all) s->close();
  }
  void stopListening() { m_server.close(); }
  bool listenAgain(quint16 port) { return m_server.listen(QHostAddress::LocalHost, port); }

  std::function<void(QTcpSocket*, const QByteArray&)> onData;
  std::function<void(QTcpSocket*)> onConnect;

 private:
  QTcpServer m_server;
  QList<QTcpSocket*> m_clients;
  QByteArray m_received;
  int m_accepted{0};
};

//! A port on 127.0.0.1 with nobody listening (bound once, then released).
inline quint16 unusedPort() {
  QTcpServer s;
  s.listen(QHostAddress::LocalHost, 0);
  const quint16 p = s.serverPort();
  s.close();
  return p;
}

}  // namespace pickline::testing
