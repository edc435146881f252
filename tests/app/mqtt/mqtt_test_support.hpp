#pragma once
// Test support of the MQTT tests: a real mosquitto broker on 127.0.0.1 (generated config) and a
// subscriber on libmosquitto of the test's own (nothing shared with app/plant).
#include <mosquitto.h>

#include <memory>
#include <mutex>
#include <optional>

#include "closed_loop_harness.hpp"

namespace pickline::testing {

inline int freePort() {
  const int fd = ::socket(AF_INET, SOCK_STREAM, 0);
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  a.sin_port = 0;
  if (::bind(fd, reinterpret_cast<sockaddr*>(&a), sizeof a) != 0) throw std::runtime_error("bind failed");
  socklen_t len = sizeof a;
  ::getsockname(fd, reinterpret_cast<sockaddr*>(&a), &len);
  ::close(fd);
  return ntohs(a.sin_port);
}

inline bool canConnect(int port) {
  const int fd = ::socket(AF_INET, SOCK_STREAM, 0);
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_port = htons(static_cast<std::uint16_t>(port));
  a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  const bool ok = ::connect(fd, reinterpret_cast<sockaddr*>(&a), sizeof a) == 0;
  ::close(fd);
  return ok;
}

//! A real mosquitto on 127.0.0.1:port, anonymous, no persistence (a restart forgets everything
//! retained, so what a subscriber gets after it was republished by the client).
class Broker {
 public:
  explicit Broker(int port) : m_port(port) {}
  void start() {
    const std::string conf = tempPath("mosquitto") + ".conf";
    std::ofstream(conf) << "listener " << m_port << " 127.0.0.1\nallow_anonymous true\npersistence false\n";
    process = std::make_unique<Child>();
    process->start(PICKLINE_MOSQUITTO, {"-c", conf}, false);
    if (!waitUntil([&] { return canConnect(m_port); }, 10.0))
      throw std::runtime_error("mosquitto did not listen on " + std::to_string(m_port) + ": " + process->err());
  }
  void kill() { process->kill(SIGKILL); }
  [[nodiscard]] int port() const { return m_port; }
  std::unique_ptr<Child> process;

 private:
  int m_port;
};

struct Message {
  std::string topic;
  json payload;
  bool retained{false};
  Clock::time_point received;  // when the subscriber's thread got it
};

//! A subscriber to PREFIX/# (QoS 1) on its own libmosquitto thread.
class Subscriber {
 public:
  Subscriber(int port, std::string prefix) : m_prefix(std::move(prefix)) {
    mosquitto_lib_init();
    m_mosq = mosquitto_new(nullptr, true, this);
    mosquitto_connect_callback_set(m_mosq, [](mosquitto* m, void* self, int rc) {
      auto* s = static_cast<Subscriber*>(self);
      if (rc == 0) mosquitto_subscribe(m, nullptr, (s->m_prefix + "/#").c_str(), 1);
    });
    mosquitto_subscribe_callback_set(m_mosq, [](mosquitto*, void* self, int, int, const int*) {
      auto* s = static_cast<Subscriber*>(self);
      std::lock_guard lock(s->m_mutex);
      s->m_subscribed = true;
    });
    mosquitto_message_callback_set(m_mosq, [](mosquitto*, void* self, const mosquitto_message* m) {
      auto* s = static_cast<Subscriber*>(self);
      Message msg;
      msg.topic = m->topic;
      msg.payload = json::parse(std::string(static_cast<const char*>(m->payload), static_cast<std::size_t>(m->payloadlen)),
                                nullptr, false);
      msg.retained = m->retain;
      msg.received = Clock::now();
      std::lock_guard lock(s->m_mutex);
      s->m_messages.push_back(std::move(msg));
    });
    if (mosquitto_connect(m_mosq, "127.0.0.1", port, 30) != MOSQ_ERR_SUCCESS)
      throw std::runtime_error("subscriber: cannot connect to " + std::to_string(port));
    mosquitto_loop_start(m_mosq);
    if (!waitUntil([&] { std::lock_guard lock(m_mutex); return m_subscribed; }, 10.0))
      throw std::runtime_error("subscriber: no SUBACK");
  }
  ~Subscriber() {
    mosquitto_disconnect(m_mosq);
    mosquitto_loop_stop(m_mosq, true);
    mosquitto_destroy(m_mosq);
  }
  [[nodiscard]] std::vector<Message> messages(const std::string& subtopic = "") const {
    std::lock_guard lock(m_mutex);
    if (subtopic.empty()) return m_messages;
    std::vector<Message> out;
    for (const auto& m : m_messages)
      if (m.topic == m_prefix + "/" + subtopic) out.push_back(m);
    return out;
  }
  //! The newest message on PREFIX/subtopic that satisfies `pred`, waiting up to timeoutS.
  std::optional<Message> waitFor(const std::string& subtopic, const std::function<bool(const Message&)>& pred,
                                 double timeoutS) const {
    std::optional<Message> found;
    waitUntil(
        [&] {
          for (const auto& m : messages(subtopic))
            if (pred(m)) found = m;
          return found.has_value();
        },
        timeoutS);
    return found;
  }

 private:
  std::string m_prefix;
  mosquitto* m_mosq{nullptr};
  mutable std::mutex m_mutex;
  bool m_subscribed{false};
  std::vector<Message> m_messages;
};

}  // namespace pickline::testing
