// The worker thread and the lifetime of the links: created here, moved to the worker, deleted
// on the worker (BlockingQueuedConnection) before the thread stops.
#include "LinkManager.h"

namespace pickline::comms {

LinkManager::LinkManager(QObject* parent)
    : QObject(parent), m_thread(new QThread(this)), m_context(new QObject) {
  qRegisterMetaType<pickline::comms::LinkChunk>();
  qRegisterMetaType<pickline::comms::LinkState>();
  m_thread->setObjectName(QStringLiteral("pickline-links"));
  m_context->moveToThread(m_thread);
  m_thread->start();
}

LinkManager::~LinkManager() {
  QList<LinkInterface*> links;
  for (LinkInterface* l : m_links) {
    if (l->thread() == m_thread)
      links.append(l);
    else
      delete l;  // a replay link on its creator's thread
  }
  m_links.clear();
  QMetaObject::invokeMethod(
      m_context, [links] { qDeleteAll(links); }, Qt::BlockingQueuedConnection);
  m_context->deleteLater();  // processed when the thread finishes
  m_thread->quit();
  m_thread->wait();
}

void LinkManager::adopt(LinkInterface* link, bool toWorker) {
  if (m_recorder) link->setRecorder(m_recorder);
  if (toWorker) link->moveToThread(m_thread);
  m_links.append(link);
  emit linkAdded(link);
}

TcpLink* LinkManager::createTcpLink(const TcpLinkConfig& config) {
  auto* l = new TcpLink(config);
  adopt(l);
  return l;
}

ModbusEncoderLink* LinkManager::createModbusLink(const ModbusLinkConfig& config) {
  auto* l = new ModbusEncoderLink(config);
  adopt(l);
  return l;
}

LinkInterface* LinkManager::createLink(const TcpLinkConfig& config) {
  if (!m_factory) return createTcpLink(config);
  LinkInterface* l = m_factory(config.name);
  adopt(l, false);
  return l;
}

LinkInterface* LinkManager::createLink(const ModbusLinkConfig& config) {
  if (!m_factory) return createModbusLink(config);
  LinkInterface* l = m_factory(config.name);
  adopt(l, false);
  return l;
}

void LinkManager::setLinkFactory(std::function<LinkInterface*(const QString& name)> factory) {
  m_factory = std::move(factory);
}

LinkInterface* LinkManager::link(const QString& name) const {
  for (LinkInterface* l : m_links)
    if (l->name() == name) return l;
  return nullptr;
}

void LinkManager::setRecorder(std::shared_ptr<LinkRecorder> recorder) {
  m_recorder = recorder;
  for (LinkInterface* l : m_links) l->setRecorder(recorder);
}

void LinkManager::disconnectAll() {
  for (LinkInterface* l : m_links) l->disconnectLink();
}

void LinkManager::destroyLink(LinkInterface* link) {
  if (!m_links.removeOne(link)) return;
  if (QThread::currentThread() == link->thread())
    delete link;
  else
    QMetaObject::invokeMethod(
        m_context, [link] { delete link; }, Qt::BlockingQueuedConnection);
}

}  // namespace pickline::comms
