// MQTT publisher on libmosquitto (docs/mqtt.md, "Connection"). The network thread owns the
// mosquitto client object: it is the only thread that calls libmosquitto (so the library runs in
// its plain, unthreaded mode), it creates a fresh client object for every connection attempt (a
// lost connection leaves nothing behind in libmosquitto's queue that could overtake a newer
// retained text after the reconnect) and it publishes what the callers handed over, at most
// 50 ms after they did.
#include "MqttPublisher.h"

#include <mosquitto.h>
#include <pthread.h>
#include <signal.h>

#include <algorithm>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <mutex>

namespace pickline::plant {

namespace {

std::once_flag g_libInit;

std::string errorText(int rc) {
  if (rc == MOSQ_ERR_ERRNO) return std::strerror(errno);
  return mosquitto_strerror(rc);
}

std::string seconds(double s) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%g", s);
  return buf;
}

constexpr int kLoopTimeoutMs = 50;  // longest wait of one mosquitto_loop() call

}  // namespace

MqttPublisher::MqttPublisher(MqttConfig config) : m_config(std::move(config)) {
  std::call_once(g_libInit, [] { mosquitto_lib_init(); });
}

MqttPublisher::~MqttPublisher() {
  if (m_thread.joinable()) {
    {
      std::lock_guard lock(m_mutex);
      m_stopping = true;
    }
    m_wake.notify_all();
    m_thread.join();
  }
  if (m_mosq) mosquitto_destroy(m_mosq);
}

bool MqttPublisher::start(const std::string& willPayload, std::string* error) {
  if (m_thread.joinable()) return true;
  // The settings libmosquitto would refuse on every attempt: found here, once.
  mosquitto* probe = mosquitto_new(m_config.clientId.empty() ? nullptr : m_config.clientId.c_str(), true, nullptr);
  if (!probe) {
    if (error) *error = "mqtt: cannot create a client: " + std::string(std::strerror(errno));
    return false;
  }
  const std::string stateTopic = topic("state");
  const int rc = mosquitto_will_set(probe, stateTopic.c_str(), static_cast<int>(willPayload.size()),
                                    willPayload.data(), 1, true);
  mosquitto_destroy(probe);
  if (rc != MOSQ_ERR_SUCCESS) {
    if (error) *error = "mqtt: the last will on '" + stateTopic + "' is refused: " + errorText(rc);
    return false;
  }
  {
    std::lock_guard lock(m_mutex);
    m_will = willPayload;
  }
  m_thread = std::thread([this] { run(); });
  return true;
}

void MqttPublisher::setRetained(const std::string& subtopic, const std::string& payload) {
  {
    std::lock_guard lock(m_mutex);
    Retained& r = m_retained[subtopic];
    r.paced = false;
    if (!r.dirty && r.payload == payload && !r.payload.empty()) return;
    r.payload = payload;
    r.dirty = true;
  }
  m_wake.notify_all();
}

void MqttPublisher::setPaced(const std::string& subtopic, const std::string& payload) {
  std::lock_guard lock(m_mutex);
  Retained& r = m_retained[subtopic];
  r.paced = true;
  if (r.payload == payload && !r.payload.empty()) return;
  r.payload = payload;
  r.dirty = true;  // the network thread sends it once r.due has passed
}

void MqttPublisher::publishEvent(const std::string& subtopic, const std::string& payload) {
  {
    std::lock_guard lock(m_mutex);
    if (m_config.maxQueuedEvents == 0) return;
    while (m_events.size() >= m_config.maxQueuedEvents) {
      m_events.pop_front();
      ++m_stats.droppedEvents;
    }
    m_events.push_back({subtopic, payload});
  }
  m_wake.notify_all();
}

bool MqttPublisher::stop(const std::string& subtopic, const std::string& payload, double timeoutS) {
  if (!m_thread.joinable()) return false;
  {
    std::lock_guard lock(m_mutex);
    Retained& r = m_retained[subtopic];
    r.payload = payload;
    r.dirty = true;
    r.paced = false;
    m_stopRequested = true;
    m_stopDeadline = Clock::now() + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(timeoutS));
  }
  m_wake.notify_all();
  m_thread.join();
  std::lock_guard lock(m_mutex);
  return m_allAcknowledged;
}

MqttStatistics MqttPublisher::statistics() const {
  std::lock_guard lock(m_mutex);
  MqttStatistics s = m_stats;
  s.connected = m_connected;
  return s;
}

// ---- network thread ----------------------------------------------------------------------------

void MqttPublisher::onConnect(mosquitto*, void* self, int rc) {
  auto* p = static_cast<MqttPublisher*>(self);
  std::lock_guard lock(p->m_mutex);
  if (rc != 0) {
    p->m_stats.lastError = std::string("broker refused the connection: ") + mosquitto_connack_string(rc);
    return;  // mosquitto_loop() reports the refusal as an error: the thread reconnects later
  }
  p->m_connected = true;
  ++p->m_stats.connects;
  p->m_outageReported = false;
  if (p->m_config.onStatus)
    p->m_config.onStatus("connected to " + p->m_config.host + ":" + std::to_string(p->m_config.port) +
                         (p->m_stats.connects > 1 ? " again" : ""));
  p->m_stats.lastError.clear();
  // A new session: everything retained is sent again, every event not acknowledged is resent.
  for (auto& [name, r] : p->m_retained) {
    r.dirty = !r.payload.empty();
    r.mid = -1;
    r.due = Clock::time_point{};
  }
  for (Event& e : p->m_events) e.mid = -1;
  p->m_unacked.clear();
}

void MqttPublisher::onDisconnect(mosquitto*, void* self, int rc) {
  auto* p = static_cast<MqttPublisher*>(self);
  std::lock_guard lock(p->m_mutex);
  p->m_connected = false;
  if (rc != 0) p->m_stats.lastError = "connection lost: " + errorText(rc);
}

void MqttPublisher::onPublish(mosquitto*, void* self, int mid) {
  auto* p = static_cast<MqttPublisher*>(self);
  std::lock_guard lock(p->m_mutex);
  p->m_unacked.erase(mid);
  for (auto it = p->m_events.begin(); it != p->m_events.end(); ++it)
    if (it->mid == mid) {
      p->m_events.erase(it);
      break;
    }
  for (auto& [name, r] : p->m_retained)
    if (r.mid == mid) r.mid = -1;
}

void MqttPublisher::sendLocked(const std::string& subtopic, const std::string& payload, bool retain, int* mid) {
  const std::string t = topic(subtopic);
  int id = 0;
  const int rc = mosquitto_publish(m_mosq, &id, t.c_str(), static_cast<int>(payload.size()), payload.data(), 1, retain);
  if (rc != MOSQ_ERR_SUCCESS) {
    m_stats.lastError = "publish on '" + t + "' failed: " + errorText(rc);
    *mid = -1;
    return;
  }
  ++m_stats.published;
  *mid = id;
  m_unacked[id] = true;
}

void MqttPublisher::flushLocked() {
  const auto now = Clock::now();
  const auto pace = std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(m_config.countersMinIntervalS));
  // Retained first (after a reconnect the state comes before anything else), "state" first of all.
  auto sendRetained = [&](const std::string& name, Retained& r) {
    if (!r.dirty || r.payload.empty()) return;
    if (r.paced && now < r.due) return;
    // One send per topic in flight: a slow broker gets the newest text once it acknowledged the
    // previous one, never a backlog of stale ones.
    if (r.mid >= 0) return;
    sendLocked(name, r.payload, true, &r.mid);
    if (r.mid < 0) return;
    r.dirty = false;
    if (r.paced) r.due = now + pace;
  };
  // On stop() the final state goes last: a consumer that sees "offline" has seen everything.
  auto state = m_retained.find("state");
  if (state != m_retained.end() && !m_stopRequested) sendRetained(state->first, state->second);
  for (auto& [name, r] : m_retained)
    if (name != "state") sendRetained(name, r);
  if (state != m_retained.end() && m_stopRequested) {
    const bool othersDone = std::none_of(m_retained.begin(), m_retained.end(), [&](const auto& kv) {
      return kv.first != "state" && !kv.second.payload.empty() && (kv.second.dirty || kv.second.mid >= 0);
    });
    if (othersDone) sendRetained(state->first, state->second);
  }
  for (Event& e : m_events) {
    if (e.mid >= 0) continue;
    sendLocked(e.subtopic, e.payload, false, &e.mid);
    if (e.mid < 0) break;  // keep the order: the rest waits for the next round
  }
}

bool MqttPublisher::connectOnce() {
  if (m_mosq) mosquitto_destroy(m_mosq);
  m_mosq = mosquitto_new(m_config.clientId.empty() ? nullptr : m_config.clientId.c_str(), true, this);
  if (!m_mosq) {
    std::lock_guard lock(m_mutex);
    m_stats.lastError = "cannot create a client: " + std::string(std::strerror(errno));
    return false;
  }
  mosquitto_int_option(m_mosq, MOSQ_OPT_PROTOCOL_VERSION, MQTT_PROTOCOL_V311);
  mosquitto_connect_callback_set(m_mosq, &MqttPublisher::onConnect);
  mosquitto_disconnect_callback_set(m_mosq, &MqttPublisher::onDisconnect);
  mosquitto_publish_callback_set(m_mosq, &MqttPublisher::onPublish);
  const std::string stateTopic = topic("state");
  mosquitto_will_set(m_mosq, stateTopic.c_str(), static_cast<int>(m_will.size()),
                     m_will.data(), 1, true);
  // Non-blocking TCP connect (the name lookup itself blocks this thread, never the caller's).
  const int rc = mosquitto_connect_async(m_mosq, m_config.host.c_str(), m_config.port, m_config.keepAliveS);
  if (rc != MOSQ_ERR_SUCCESS) {
    std::lock_guard lock(m_mutex);
    m_stats.lastError = "cannot connect to " + m_config.host + ":" + std::to_string(m_config.port) + ": " + errorText(rc);
    return false;
  }
  return true;
}

void MqttPublisher::run() {
  // A write to a socket the broker closed must be an error of that write, not a SIGPIPE.
  sigset_t set;
  sigemptyset(&set);
  sigaddset(&set, SIGPIPE);
  pthread_sigmask(SIG_BLOCK, &set, nullptr);

  double delay = m_config.reconnectMinS;
  bool socket = false;
  Clock::time_point attemptStart;
  // The connection attempt (TCP + CONNACK) must succeed within this [s].
  const double connectTimeoutS = std::max(2.0, static_cast<double>(m_config.keepAliveS));
  auto backoff = [&](std::unique_lock<std::recursive_mutex>& lock) {
    m_connected = false;
    ++m_stats.connectFailures;
    if (!m_outageReported && m_config.onStatus && !m_stopRequested)
      m_config.onStatus("cannot reach " + m_config.host + ":" + std::to_string(m_config.port) + " (" +
                        m_stats.lastError + "); retrying after " + seconds(m_config.reconnectMinS) + " s, doubling up to " +
                        seconds(m_config.reconnectMaxS) + " s");
    m_outageReported = true;
    m_wake.wait_for(lock, std::chrono::duration<double>(delay), [&] { return m_stopping || m_stopRequested; });
    delay = std::min(delay * 2.0, m_config.reconnectMaxS);
  };
  while (true) {
    {
      std::unique_lock lock(m_mutex);
      if (m_stopping) break;
      if (m_stopRequested) {
        const bool acked = m_unacked.empty() && m_events.empty() &&
                           std::none_of(m_retained.begin(), m_retained.end(),
                                        [](const auto& kv) { return kv.second.dirty && !kv.second.payload.empty(); });
        if (!m_connected || acked || Clock::now() >= m_stopDeadline) {
          m_allAcknowledged = m_connected && acked;
          if (m_connected) {
            lock.unlock();
            mosquitto_disconnect(m_mosq);  // clean: the broker discards the will
            for (int i = 0; i < 4 && mosquitto_want_write(m_mosq); ++i) mosquitto_loop(m_mosq, 10, 1);
            lock.lock();
            m_connected = false;
          }
          break;
        }
      }
    }
    if (!socket) {
      socket = connectOnce();
      attemptStart = Clock::now();
      if (!socket) {
        std::unique_lock lock(m_mutex);
        backoff(lock);
        continue;
      }
    }
    const int rc = mosquitto_loop(m_mosq, kLoopTimeoutMs, 1);
    std::unique_lock lock(m_mutex);
    const bool tooSlow = !m_connected && std::chrono::duration<double>(Clock::now() - attemptStart).count() > connectTimeoutS;
    if (rc != MOSQ_ERR_SUCCESS || tooSlow) {
      if (rc != MOSQ_ERR_SUCCESS && m_stats.lastError.empty())
        m_stats.lastError = "connection lost: " + errorText(rc);
      if (tooSlow) m_stats.lastError = "no CONNACK from the broker within " + std::to_string(connectTimeoutS) + " s";
      socket = false;
      backoff(lock);
      continue;
    }
    if (m_connected) {
      delay = m_config.reconnectMinS;
      flushLocked();
    }
  }
  std::lock_guard lock(m_mutex);
  if (m_mosq) {
    mosquitto_destroy(m_mosq);
    m_mosq = nullptr;
  }
}

}  // namespace pickline::plant
