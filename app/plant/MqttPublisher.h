#pragma once
// pickline_plant (pickline::plant): the plant-side MQTT transport of a cell (issue 10 section 5,
// docs/mqtt.md). Plain C++20 on libmosquitto: no Qt. One network thread of its own runs the
// client (connect, keep-alive, reconnect with exponential backoff, paced counters); the caller's
// thread only hands over the newest texts. Nothing the caller does ever blocks on the broker,
// and a broker that is away never stops the caller: the newest retained messages are kept and
// published again on every (re)connect, nothing else is queued except a bounded list of alarm
// events.
#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <deque>
#include <functional>
#include <map>
#include <mutex>
#include <optional>
#include <string>
#include <thread>

struct mosquitto;

namespace pickline::plant {

//! Settings of one publisher (the `run --mqtt*` flags; docs/mqtt.md).
struct MqttConfig {
  std::string host{"127.0.0.1"};        //!< broker host name or address
  int port{1883};                       //!< broker TCP port [1, 65535]
  std::string prefix{"pickline/cell"};  //!< topic prefix: every topic is PREFIX/... (no '+', '#')
  std::string clientId;                 //!< MQTT client id (must be unique on the broker)
  int keepAliveS{10};                   //!< MQTT keep-alive [s]: the broker sends the will after 1.5x this of silence
  double reconnectMinS{0.25};           //!< first reconnect delay [s]; doubles per failed attempt
  double reconnectMaxS{4.0};            //!< largest reconnect delay [s]
  double countersMinIntervalS{0.25};    //!< counters are published at most this often [s]
  std::size_t maxQueuedEvents{256};     //!< event messages kept until acknowledged (oldest dropped when full)
  //! Called on the network thread for each change of reachability: "connected to ...", "cannot
  //! reach ... (reason); retrying" (once per outage, not per attempt), "connection lost ...".
  std::function<void(const std::string&)> onStatus;
};

//! What the publisher did (for the run's stderr lines and the tests).
struct MqttStatistics {
  std::uint64_t connects{0};        //!< CONNACKs accepted (1 + reconnects)
  std::uint64_t connectFailures{0};  //!< attempts that failed (TCP or CONNACK)
  std::uint64_t published{0};        //!< PUBLISH packets handed to the connection
  std::uint64_t droppedEvents{0};    //!< event messages dropped from the full queue
  bool connected{false};             //!< a CONNACK was accepted and the connection holds
  std::string lastError;             //!< the last connection problem ("" while none)
};

//! One MQTT connection that keeps a few retained topics current. Thread-safe: every public
//! function may be called from any thread.
class MqttPublisher {
 public:
  explicit MqttPublisher(MqttConfig config);
  ~MqttPublisher();
  MqttPublisher(const MqttPublisher&) = delete;
  MqttPublisher& operator=(const MqttPublisher&) = delete;

  //! Starts the network thread (which connects, and reconnects whenever the connection is lost).
  //! `willPayload`: the retained PREFIX/state text the broker publishes when this client dies.
  //! False with `error` only for what no retry can fix (libmosquitto refuses the settings).
  bool start(const std::string& willPayload, std::string* error);

  //! Retained topic PREFIX/`subtopic` (QoS 1): published within 50 ms when connected and
  //! changed (unpaced from now on), and again after every reconnect.
  void setRetained(const std::string& subtopic, const std::string& payload);
  //! As setRetained, but paced: at most once per countersMinIntervalS (the newest text wins).
  void setPaced(const std::string& subtopic, const std::string& payload);
  //! A non-retained event on PREFIX/`subtopic` (QoS 1), in order; kept (bounded) while away.
  void publishEvent(const std::string& subtopic, const std::string& payload);

  //! Sets the retained PREFIX/`subtopic` to `payload` (e.g. the final state), waits up to
  //! `timeoutS` until every retained topic and queued event is acknowledged by the broker, then
  //! disconnects cleanly (no will) and stops the thread. `subtopic` goes last, once every other
  //! retained topic is acknowledged. Returns whether all was acknowledged.
  bool stop(const std::string& subtopic, const std::string& payload, double timeoutS);

  [[nodiscard]] MqttStatistics statistics() const;
  [[nodiscard]] const MqttConfig& config() const { return m_config; }
  //! PREFIX/`subtopic`.
  [[nodiscard]] std::string topic(const std::string& subtopic) const { return m_config.prefix + "/" + subtopic; }

 private:
  using Clock = std::chrono::steady_clock;
  struct Retained {
    std::string payload;
    bool dirty{true};       // not yet sent on this connection
    bool paced{false};
    Clock::time_point due;  // paced: not before
    int mid{-1};            // message id of the last send, until PUBACK
  };
  struct Event {
    std::string subtopic;
    std::string payload;
    int mid{-1};  // message id while sent and not yet acknowledged
  };

  void run();
  bool connectOnce();
  void flushLocked();
  void sendLocked(const std::string& subtopic, const std::string& payload, bool retain, int* mid);
  static void onConnect(mosquitto* m, void* self, int rc);
  static void onDisconnect(mosquitto* m, void* self, int rc);
  static void onPublish(mosquitto* m, void* self, int mid);

  const MqttConfig m_config;
  mosquitto* m_mosq{nullptr};
  std::thread m_thread;
  std::string m_will;  // retained on PREFIX/state by the broker when the connection dies
  // Recursive: libmosquitto's callbacks (which lock it) run inside mosquitto_* calls of the
  // network thread, some of which it makes with the lock held.
  mutable std::recursive_mutex m_mutex;
  std::condition_variable_any m_wake;
  bool m_stopping{false};       // destructor: leave at once
  bool m_stopRequested{false};  // stop(): flush, disconnect, leave
  Clock::time_point m_stopDeadline;
  bool m_allAcknowledged{false};
  bool m_outageReported{false};  // onStatus told of the current outage
  bool m_connected{false};  // CONNACK accepted, not yet lost
  bool m_socket{false};     // a TCP connection exists (CONNACK may be pending)
  std::map<std::string, Retained> m_retained;
  std::deque<Event> m_events;
  std::map<int, bool> m_unacked;  // mids of QoS-1 sends not yet acknowledged
  MqttStatistics m_stats;
};

}  // namespace pickline::plant
