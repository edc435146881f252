#pragma once
//! \file Creates the links and runs them on one worker thread (QGroundControl's LinkManager).
//! The links' signals reach the sessions through queued connections; the sessions call the
//! links' thread-safe methods. Destroying the manager closes every link and stops the thread.

#include <QList>
#include <QObject>
#include <QThread>
#include <functional>
#include <memory>

#include "LinkInterface.h"
#include "ModbusEncoderLink.h"
#include "TcpLink.h"

namespace pickline::comms {

class LinkManager : public QObject {
  Q_OBJECT
 public:
  explicit LinkManager(QObject* parent = nullptr);
  ~LinkManager() override;

  //! A new TCP link on the worker thread (owned by the manager; not connected yet).
  TcpLink* createTcpLink(const TcpLinkConfig& config);
  //! A new Modbus TCP encoder link on the worker thread.
  ModbusEncoderLink* createModbusLink(const ModbusLinkConfig& config);
  //! A link for a session: a TcpLink, or what the link factory makes (replay).
  LinkInterface* createLink(const TcpLinkConfig& config);
  //! A link for the encoder session: a ModbusEncoderLink, or what the link factory makes.
  LinkInterface* createLink(const ModbusLinkConfig& config);
  //! Makes the links of createLink() from their names instead of real transports (a replay:
  //! ReplayLink). Links it makes stay on the thread that creates them. nullptr: real transports.
  void setLinkFactory(std::function<LinkInterface*(const QString& name)> factory);
  //! Every link, in creation order.
  [[nodiscard]] QList<LinkInterface*> links() const { return m_links; }
  //! The link with that name, or nullptr.
  [[nodiscard]] LinkInterface* link(const QString& name) const;
  //! The thread the links run on.
  [[nodiscard]] QThread* workerThread() const { return m_thread; }
  //! Records every link's traffic (present and future links); nullptr stops recording.
  void setRecorder(std::shared_ptr<LinkRecorder> recorder);
  //! Disconnects every link.
  void disconnectAll();
  //! Closes and deletes one link (on its thread).
  void destroyLink(LinkInterface* link);

 signals:
  void linkAdded(pickline::comms::LinkInterface* link);

 private:
  void adopt(LinkInterface* link, bool toWorker = true);
  std::function<LinkInterface*(const QString& name)> m_factory;
  QThread* m_thread;
  QObject* m_context;  // lives on the worker thread: deletes links there
  QList<LinkInterface*> m_links;
  std::shared_ptr<LinkRecorder> m_recorder;
};

}  // namespace pickline::comms
