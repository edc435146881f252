#pragma once
// Test harness for pickline-robot-sim: starts the real executable (PICKLINE_ROBOT_SIM) as a child
// process, reads its JSON start line, talks to it over plain POSIX loopback sockets with the core
// codecs (no Qt, no pickline_link: the simulator is tested from outside), reads its log.
#include <arpa/inet.h>
#include <fcntl.h>
#include <netinet/in.h>
#include <netinet/tcp.h>
#include <poll.h>
#include <signal.h>
#include <sys/socket.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <optional>
#include <nlohmann/json.hpp>
#include <random>
#include <sstream>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include "pickline/link/dobot_feedback.hpp"
#include "pickline/link/dobot_text.hpp"

namespace pickline::testing {

using Clock = std::chrono::steady_clock;
using json = nlohmann::json;

inline double secondsSince(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

inline std::filesystem::path tempDir() {
  static const std::filesystem::path dir = [] {
    std::random_device rd;
    auto d = std::filesystem::temp_directory_path() / ("pickline-robot-sim-test-" + std::to_string(rd()));
    std::filesystem::create_directories(d);
    return d;
  }();
  return dir;
}

inline std::string uniquePath(const std::string& stem) {
  static int counter = 0;
  return (tempDir() / (stem + "-" + std::to_string(::getpid()) + "-" + std::to_string(++counter))).string();
}

inline std::string readText(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

//! Result of a simulator run that ends by itself (bad flags, --duration).
struct SimRun {
  int status{-1};
  std::string out;
  std::string err;
};

//! Runs the simulator to its end (killed after timeoutS).
inline SimRun runSim(const std::vector<std::string>& args, double timeoutS = 20.0) {
  const std::string out = uniquePath("run") + ".out", err = uniquePath("run") + ".err";
  const pid_t pid = ::fork();
  if (pid == 0) {
    const int o = ::open(out.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0600);
    const int e = ::open(err.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0600);
    ::dup2(o, 1);
    ::dup2(e, 2);
    std::vector<char*> argv;
    argv.push_back(const_cast<char*>(PICKLINE_ROBOT_SIM));
    for (const auto& a : args) argv.push_back(const_cast<char*>(a.c_str()));
    argv.push_back(nullptr);
    ::execv(PICKLINE_ROBOT_SIM, argv.data());
    ::_exit(127);
  }
  SimRun r;
  const auto t0 = Clock::now();
  int status = 0;
  while (true) {
    const pid_t w = ::waitpid(pid, &status, WNOHANG);
    if (w == pid) break;
    if (secondsSince(t0) > timeoutS) {
      ::kill(pid, SIGKILL);
      ::waitpid(pid, &status, 0);
      break;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  r.status = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  r.out = readText(out);
  r.err = readText(err);
  return r;
}

//! The simulator as a running child process.
class SimProcess {
 public:
  SimProcess() = default;
  SimProcess(const SimProcess&) = delete;
  SimProcess& operator=(const SimProcess&) = delete;
  ~SimProcess() {
    stop();
    if (!std::getenv("PICKLINE_KEEP_LOGS")) std::filesystem::remove(logPath);
  }

  //! Starts with ephemeral ports, a log file and `args`; throws when no start line comes.
  void start(std::vector<std::string> args, bool ephemeralPorts = true) {
    logPath = uniquePath("sim") + ".jsonl";
    errPath = uniquePath("sim") + ".err";
    std::vector<std::string> all;
    if (ephemeralPorts)
      for (const char* f : {"--dashboard-port", "--motion-port", "--feedback-port", "--epson-port", "--encoder-port",
                            "--detections-port"}) {
        all.push_back(f);
        all.push_back("0");
      }
    all.push_back("--log");
    all.push_back(logPath);
    for (auto& a : args) all.push_back(a);
    int fds[2];
    if (::pipe(fds) != 0) throw std::runtime_error("pipe");
    m_pid = ::fork();
    if (m_pid == 0) {
      ::dup2(fds[1], 1);
      const int e = ::open(errPath.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0600);
      ::dup2(e, 2);
      ::close(fds[0]);
      std::vector<char*> argv;
      argv.push_back(const_cast<char*>(PICKLINE_ROBOT_SIM));
      for (const auto& a : all) argv.push_back(const_cast<char*>(a.c_str()));
      argv.push_back(nullptr);
      ::execv(PICKLINE_ROBOT_SIM, argv.data());
      ::_exit(127);
    }
    ::close(fds[1]);
    m_out = fds[0];
    std::string line;
    const auto t0 = Clock::now();
    while (line.find('\n') == std::string::npos) {
      pollfd p{m_out, POLLIN, 0};
      if (::poll(&p, 1, 100) > 0) {
        char buf[4096];
        const ssize_t n = ::read(m_out, buf, sizeof buf);
        if (n <= 0) break;
        line.append(buf, static_cast<std::size_t>(n));
      }
      if (secondsSince(t0) > 10.0) break;
    }
    if (line.find('\n') == std::string::npos)
      throw std::runtime_error("no start line from pickline-robot-sim; stderr: " + readText(errPath));
    startLine = line.substr(0, line.find('\n'));
    info = json::parse(startLine);
  }

  [[nodiscard]] int port(const char* name) const { return info.at(name).get<int>(); }

  //! SIGTERM and wait (SIGKILL after 5 s); returns the exit status.
  int stop() {
    if (m_pid <= 0) return m_status;
    ::kill(m_pid, SIGTERM);
    int status = 0;
    const auto t0 = Clock::now();
    while (::waitpid(m_pid, &status, WNOHANG) != m_pid) {
      if (secondsSince(t0) > 5.0) {
        ::kill(m_pid, SIGKILL);
        ::waitpid(m_pid, &status, 0);
        break;
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(5));
    }
    m_pid = -1;
    if (m_out >= 0) ::close(m_out);
    m_out = -1;
    m_status = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
    return m_status;
  }
  //! SIGKILL (a crash), no summary.
  void kill() {
    if (m_pid <= 0) return;
    ::kill(m_pid, SIGKILL);
    int status = 0;
    ::waitpid(m_pid, &status, 0);
    m_pid = -1;
  }

  //! Every log line so far.
  [[nodiscard]] std::vector<json> log() const {
    std::vector<json> out;
    std::istringstream in(readText(logPath));
    std::string line;
    while (std::getline(in, line))
      if (!line.empty()) out.push_back(json::parse(line));
    return out;
  }
  //! Log lines of one event.
  [[nodiscard]] std::vector<json> events(const std::string& event) const {
    std::vector<json> out;
    for (auto& j : log())
      if (j.value("event", "") == event) out.push_back(j);
    return out;
  }
  //! Waits until some log line satisfies `pred`.
  bool waitLog(const std::function<bool(const json&)>& pred, double timeoutS = 10.0) const {
    const auto t0 = Clock::now();
    while (secondsSince(t0) < timeoutS) {
      for (const auto& j : log())
        if (pred(j)) return true;
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
    return false;
  }

  std::string logPath, errPath, startLine;
  json info;

 private:
  pid_t m_pid{-1};
  int m_out{-1};
  int m_status{-1};
};

//! A blocking loopback TCP client.
class TcpClient {
 public:
  TcpClient() = default;
  explicit TcpClient(int port) { connectTo(port); }
  TcpClient(const TcpClient&) = delete;
  TcpClient& operator=(const TcpClient&) = delete;
  ~TcpClient() { close(); }

  bool connectTo(int port) {
    close();
    m_fd = ::socket(AF_INET, SOCK_STREAM, 0);
    sockaddr_in a{};
    a.sin_family = AF_INET;
    a.sin_port = htons(static_cast<std::uint16_t>(port));
    a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    if (::connect(m_fd, reinterpret_cast<sockaddr*>(&a), sizeof a) != 0) {
      close();
      return false;
    }
    int one = 1;
    ::setsockopt(m_fd, IPPROTO_TCP, TCP_NODELAY, &one, sizeof one);
    return true;
  }
  void close() {
    if (m_fd >= 0) ::close(m_fd);
    m_fd = -1;
  }
  [[nodiscard]] bool open() const { return m_fd >= 0; }
  void send(const std::string& text) {
    std::size_t done = 0;
    while (done < text.size()) {
      const ssize_t n = ::send(m_fd, text.data() + done, text.size() - done, MSG_NOSIGNAL);
      if (n <= 0) throw std::runtime_error("send failed");
      done += static_cast<std::size_t>(n);
    }
  }
  //! Bytes available within timeoutMs: "" on timeout; sets `closed` when the peer closed.
  std::string receive(int timeoutMs) {
    pollfd p{m_fd, POLLIN, 0};
    if (m_fd < 0 || ::poll(&p, 1, timeoutMs) <= 0) return {};
    char buf[65536];
    const ssize_t n = ::recv(m_fd, buf, sizeof buf, 0);
    if (n <= 0) {
      closed = true;
      return {};
    }
    return std::string(buf, static_cast<std::size_t>(n));
  }
  //! Waits up to timeoutMs for the peer to close the connection.
  bool waitClosed(int timeoutMs) {
    const auto t0 = Clock::now();
    while (!closed && secondsSince(t0) * 1000.0 < timeoutMs) receive(20);
    return closed;
  }
  //! Sends a Dobot request and returns its reply (fails the test on timeout).
  link::DobotReply request(const std::string& text, int timeoutMs = 5000) {
    send(text);
    return nextReply(timeoutMs);
  }
  link::DobotReply nextReply(int timeoutMs = 5000) {
    const auto t0 = Clock::now();
    while (m_replies.messages.empty()) {
      if (secondsSince(t0) * 1000.0 > timeoutMs) throw std::runtime_error("no reply within " + std::to_string(timeoutMs) + " ms");
      const std::string bytes = receive(20);
      if (closed) throw std::runtime_error("connection closed while waiting for a reply");
      rawReplies += bytes;
      m_decoder.feed(bytes, m_replies);
    }
    link::DobotReply r = m_replies.messages.front();
    m_replies.messages.erase(m_replies.messages.begin());
    return r;
  }
  [[nodiscard]] int fd() const { return m_fd; }

  bool closed{false};
  std::string rawReplies;

 private:
  int m_fd{-1};
  link::DobotReplyDecoder m_decoder;
  link::DecodeBatch<link::DobotReply> m_replies;
};

//! A feedback packet with its wall arrival time and the raw bytes.
struct TimedPacket {
  double wall{0.0};
  link::FeedbackPacket packet;
  std::string raw;
};

//! Reads the feedback stream and decodes it with the core codec.
class FeedbackReader {
 public:
  explicit FeedbackReader(int port) : m_client(port), m_t0(Clock::now()) {}
  //! Reads for `seconds`; every chunk's size is recorded.
  void readFor(double seconds) {
    const auto t0 = Clock::now();
    while (secondsSince(t0) < seconds) pump(10);
  }
  //! Reads until `pred(last packet)` holds or timeout.
  bool readUntil(const std::function<bool(const link::FeedbackPacket&)>& pred, double timeoutS) {
    const auto t0 = Clock::now();
    std::size_t checked = 0;
    while (secondsSince(t0) < timeoutS) {
      pump(10);
      for (; checked < packets.size(); ++checked)
        if (pred(packets[checked].packet)) return true;
    }
    return false;
  }
  void pump(int timeoutMs) {
    const std::string bytes = m_client.receive(timeoutMs);
    if (bytes.empty()) return;
    chunks.push_back(bytes.size());
    const double wall = secondsSince(m_t0);
    m_buffer += bytes;
    link::DecodeBatch<link::FeedbackPacket> batch;
    m_decoder.feed(bytes, batch);
    for (auto& f : batch.faults) faults.push_back(f);
    for (auto& p : batch.messages) {
      TimedPacket tp;
      tp.wall = wall;
      tp.packet = p;
      tp.raw = m_buffer.substr(m_consumed, link::kFeedbackPacketSize);
      m_consumed += link::kFeedbackPacketSize;
      packets.push_back(std::move(tp));
    }
  }
  std::vector<TimedPacket> packets;
  std::vector<std::size_t> chunks;
  std::vector<link::StreamFault> faults;
  TcpClient& client() { return m_client; }

 private:
  TcpClient m_client;
  Clock::time_point m_t0;
  link::FeedbackStreamDecoder m_decoder;
  std::string m_buffer;
  std::size_t m_consumed{0};
};

//! Reads a little-endian value at a byte offset of a raw packet (independent of the codec).
template <class T>
T rawAt(const std::string& raw, std::size_t offset) {
  T v{};
  std::memcpy(&v, raw.data() + offset, sizeof v);
  return v;
}

// ---- an independent rest-to-rest 7-segment S-curve (closed forms written out here) ----

//! Segment durations of the time-optimal rest-to-rest profile for distance L and limits F, a, J
//! (requires F >= a^2 / J, true for every cell used in these tests).
inline std::array<double, 7> restToRestSegments(double L, double F, double a, double J) {
  const double tj = a / J;
  const double r3 = F * (F / a + a / J);         // distance with cruise starting
  const double r2 = 2.0 * a * a * a / (J * J);   // distance of the profile that just reaches a
  if (L >= r3) {
    const double t2 = F / a - tj;
    return {tj, t2, tj, (L - r3) / F, tj, t2, tj};
  }
  if (L >= r2) {  // v_p solves L = v_p (v_p / a + a / J)
    const double vp = 0.5 * (-a * a / J + std::sqrt(a * a * a * a / (J * J) + 4.0 * a * L));
    const double t2 = vp / a - tj;
    return {tj, t2, tj, 0.0, tj, t2, tj};
  }
  const double t1 = std::cbrt(L / (2.0 * J));
  return {t1, 0.0, t1, 0.0, t1, 0.0, t1};
}

inline double restToRestTime(double L, double F, double a, double J) {
  double T = 0.0;
  for (double d : restToRestSegments(L, F, a, J)) T += d;
  return T;
}

//! Position, velocity at time t of that profile (constant-jerk segments integrated exactly).
inline std::array<double, 2> restToRestState(double t, double L, double F, double a, double J) {
  const auto d = restToRestSegments(L, F, a, J);
  const double jerks[7] = {J, 0.0, -J, 0.0, -J, 0.0, J};
  double s = 0.0, v = 0.0, acc = 0.0;
  for (int i = 0; i < 7; ++i) {
    const double h = std::min(std::max(t, 0.0), d[i]);
    s += v * h + acc * h * h / 2.0 + jerks[i] * h * h * h / 6.0;
    v += acc * h + jerks[i] * h * h / 2.0;
    acc += jerks[i] * h;
    t -= d[i];
    if (t <= 0.0) break;
  }
  if (t > 0.0) return {L, 0.0};
  return {s, v};
}

//! Time at which that profile reaches position s (bisection on the closed-form position).
inline double restToRestTimeAt(double s, double L, double F, double a, double J) {
  double lo = 0.0, hi = restToRestTime(L, F, a, J);
  for (int i = 0; i < 200; ++i) {
    const double mid = 0.5 * (lo + hi);
    (restToRestState(mid, L, F, a, J)[0] < s ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

}  // namespace pickline::testing

namespace pickline::testing {

//! A running simulator with a dashboard and a motion connection.
struct SimSession {
  explicit SimSession(std::vector<std::string> args) {
    sim.start(std::move(args));
    dashboard.connectTo(sim.port("dashboard_port"));
    motion.connectTo(sim.port("motion_port"));
  }
  //! Dashboard request; returns the reply.
  link::DobotReply dash(const std::string& text) { return dashboard.request(text); }
  link::DobotReply move(const std::string& text) { return motion.request(text); }
  //! Sync() on the motion port, waiting up to timeoutMs.
  link::DobotReply sync(int timeoutMs = 20000) { return motion.request("Sync()", timeoutMs); }
  SimProcess sim;
  TcpClient dashboard;
  TcpClient motion;
};

//! The values of a reply as numbers ("1,2.5,-3" -> {1, 2.5, -3}).
inline std::vector<double> replyNumbers(const link::DobotReply& r) {
  std::vector<double> out;
  std::string cur;
  for (std::size_t i = 0; i <= r.values.size(); ++i) {
    if (i == r.values.size() || r.values[i] == ',') {
      if (!cur.empty()) out.push_back(std::stod(cur));
      cur.clear();
    } else {
      cur += r.values[i];
    }
  }
  return out;
}

constexpr double kPi = 3.14159265358979323846;

//! The default cell's SCARA, written out here (resources/default_cell.json): base (0, 0, 200),
//! yaw pi/2, links 325 and 275 mm. Forward kinematics in the BASE frame (what the wire carries):
//! q1, q2, q4 [deg], q3 [mm] -> x, y, z [mm], r [deg].
inline std::array<double, 4> baseForward(double q1deg, double q2deg, double q3, double q4deg) {
  const double q1 = q1deg * kPi / 180.0, q2 = q2deg * kPi / 180.0;
  return {325.0 * std::cos(q1) + 275.0 * std::cos(q1 + q2), 325.0 * std::sin(q1) + 275.0 * std::sin(q1 + q2), q3,
          q1deg + q2deg + q4deg};
}

//! Cell frame -> base frame of the default cell (yaw = 90 deg, base at the origin, z 200).
inline std::array<double, 4> cellToBase(double x, double y, double z, double rdeg) {
  return {y, -x, z - 200.0, rdeg - 90.0};
}

}  // namespace pickline::testing

namespace pickline::testing {

//! A cell file: the shipped default cell edited by `edit` (the file format is strict and complete).
inline std::string writeCell(const std::function<void(json&)>& edit) {
  json cell = json::parse(readText(std::string(PICKLINE_SOURCE_DIR) + "/resources/default_cell.json"));
  edit(cell);
  const std::string path = uniquePath("cell") + ".json";
  std::ofstream(path) << cell.dump(2);
  return path;
}

//! The move_start / move_end pair of queue number `seq` in the log.
struct LoggedMove {
  double start{0.0}, end{0.0}, duration{0.0}, speedScaling{1.0};
  bool aborted{false};
};
inline std::optional<LoggedMove> loggedMove(const SimProcess& sim, std::uint64_t seq) {
  LoggedMove m;
  bool s = false, e = false;
  for (const auto& j : sim.log()) {
    const std::string ev = j.value("event", "");
    if (ev == "move_start" && j.at("seq").get<std::uint64_t>() == seq) {
      m.start = j.at("t").get<double>();
      m.duration = j.at("duration").get<double>();
      m.speedScaling = j.at("speed_scaling").get<double>();
      s = true;
    }
    if (ev == "move_end" && j.at("seq").get<std::uint64_t>() == seq) {
      m.end = j.at("t").get<double>();
      m.aborted = j.at("aborted").get<bool>();
      e = true;
    }
  }
  if (!s || !e) return std::nullopt;
  return m;
}

//! Queue numbers of the moves logged as queued, in order.
inline std::vector<std::uint64_t> queuedMoves(const SimProcess& sim) {
  std::vector<std::uint64_t> out;
  for (const auto& j : sim.events("queued"))
    if (j.at("command") != "DO") out.push_back(j.at("seq").get<std::uint64_t>());
  return out;
}

}  // namespace pickline::testing
