#pragma once
// Harness of the closed-loop end-to-end tests: the real pickline-robot-sim (PICKLINE_ROBOT_SIM)
// and the real pickline-cli (PICKLINE_CLI) as child processes on loopback, the simulator's JSON
// start line for its ephemeral ports, JSON-lines files (the simulator's --log, the client's
// --events) read back as they grow. Plain POSIX: nothing here shares code with what is tested.
#include <arpa/inet.h>
#include <fcntl.h>
#include <netinet/in.h>
#include <poll.h>
#include <signal.h>
#include <sys/socket.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <functional>
#include <nlohmann/json.hpp>
#include <random>
#include <sstream>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

namespace pickline::testing {

using json = nlohmann::json;
using Clock = std::chrono::steady_clock;

inline double since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

inline std::filesystem::path tempDir() {
  static const std::filesystem::path dir = [] {
    std::random_device rd;
    auto d = std::filesystem::temp_directory_path() / ("pickline-closed-loop-test-" + std::to_string(rd()));
    std::filesystem::create_directories(d);
    return d;
  }();
  return dir;
}

inline std::string tempPath(const std::string& stem) {
  static int counter = 0;
  return (tempDir() / (stem + "-" + std::to_string(++counter))).string();
}

inline std::string readText(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

//! Every complete JSON line of a file (a half-written last line is skipped).
inline std::vector<json> readJsonLines(const std::string& path) {
  std::vector<json> out;
  std::istringstream in(readText(path));
  std::string line;
  while (std::getline(in, line)) {
    if (line.empty()) continue;
    auto j = json::parse(line, nullptr, false);
    if (!j.is_discarded()) out.push_back(std::move(j));
  }
  return out;
}

//! A child process with stdout/stderr in files (stdout optionally a pipe for the first line).
class Child {
 public:
  Child() = default;
  Child(const Child&) = delete;
  Child& operator=(const Child&) = delete;
  ~Child() { kill(SIGKILL); }

  void start(const std::string& exe, const std::vector<std::string>& args, bool pipeStdout) {
    outPath = tempPath("out");
    errPath = tempPath("err");
    int fds[2] = {-1, -1};
    if (pipeStdout && ::pipe(fds) != 0) throw std::runtime_error("pipe failed");
    m_pid = ::fork();
    if (m_pid == 0) {
      const int o = pipeStdout ? fds[1] : ::open(outPath.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0600);
      const int e = ::open(errPath.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0600);
      ::dup2(o, 1);
      ::dup2(e, 2);
      if (pipeStdout) ::close(fds[0]);
      std::vector<char*> argv;
      argv.push_back(const_cast<char*>(exe.c_str()));
      for (const auto& a : args) argv.push_back(const_cast<char*>(a.c_str()));
      argv.push_back(nullptr);
      ::execv(exe.c_str(), argv.data());
      ::_exit(127);
    }
    if (pipeStdout) {
      ::close(fds[1]);
      m_out = fds[0];
    }
  }

  //! The first line on the stdout pipe (throws after timeoutS).
  std::string firstLine(double timeoutS = 10.0) {
    std::string line;
    const auto t0 = Clock::now();
    char c = 0;
    while (since(t0) < timeoutS) {
      pollfd p{m_out, POLLIN, 0};
      if (::poll(&p, 1, 50) <= 0) continue;
      const ssize_t n = ::read(m_out, &c, 1);
      if (n <= 0) break;
      if (c == '\n') return line;
      line += c;
    }
    throw std::runtime_error("no start line within the timeout; stderr: " + readText(errPath));
  }

  void kill(int sig) {
    if (m_pid > 0) {
      ::kill(m_pid, sig);
      if (sig == SIGKILL) wait(5.0);
    }
  }

  //! Waits for the exit; returns the exit status (-1: killed or still running after timeoutS).
  int wait(double timeoutS) {
    if (m_pid <= 0) return m_status;
    const auto t0 = Clock::now();
    int status = 0;
    while (true) {
      const pid_t w = ::waitpid(m_pid, &status, WNOHANG);
      if (w == m_pid) break;
      if (since(t0) > timeoutS) return -1;
      std::this_thread::sleep_for(std::chrono::milliseconds(5));
    }
    m_pid = -1;
    if (m_out >= 0) ::close(m_out);
    m_out = -1;
    m_status = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
    return m_status;
  }

  [[nodiscard]] bool running() const { return m_pid > 0; }
  [[nodiscard]] std::string out() const { return readText(outPath); }
  [[nodiscard]] std::string err() const { return readText(errPath); }

  std::string outPath;
  std::string errPath;

 private:
  pid_t m_pid{-1};
  int m_out{-1};
  int m_status{-1};
};

//! The simulator's ports from its start line.
struct SimPorts {
  int dashboard{0}, motion{0}, feedback{0}, epson{0}, encoder{0}, detections{0};
};

//! pickline-robot-sim with a log, started on ephemeral ports (or the given ones).
class Simulator {
 public:
  std::string logPath = tempPath("sim") + ".jsonl";
  SimPorts ports;
  json start;
  Child process;

  void run(const std::vector<std::string>& args, const SimPorts* fixed = nullptr) {
    std::vector<std::string> a = {"--log", logPath};
    auto port = [&](const char* flag, int value) {
      a.push_back(flag);
      a.push_back(std::to_string(value));
    };
    port("--dashboard-port", fixed ? fixed->dashboard : 0);
    port("--motion-port", fixed ? fixed->motion : 0);
    port("--feedback-port", fixed ? fixed->feedback : 0);
    port("--epson-port", fixed ? fixed->epson : 0);
    port("--encoder-port", fixed ? fixed->encoder : 0);
    port("--detections-port", fixed ? fixed->detections : 0);
    a.insert(a.end(), args.begin(), args.end());
    process.start(PICKLINE_ROBOT_SIM, a, true);
    start = json::parse(process.firstLine());
    ports.dashboard = start.at("dashboard_port");
    ports.motion = start.at("motion_port");
    ports.feedback = start.at("feedback_port");
    ports.epson = start.at("epson_port");
    ports.encoder = start.at("encoder_port");
    ports.detections = start.at("detections_port");
  }
  [[nodiscard]] std::vector<json> log() const { return readJsonLines(logPath); }
};

//! The `run` arguments that point the client at the simulator.
inline std::vector<std::string> clientArgs(const SimPorts& p) {
  return {"run",
          "--robot",
          "127.0.0.1",
          "--dashboard-port",
          std::to_string(p.dashboard),
          "--motion-port",
          std::to_string(p.motion),
          "--feedback-port",
          std::to_string(p.feedback),
          "--encoder",
          "127.0.0.1:" + std::to_string(p.encoder),
          "--detections",
          "127.0.0.1:" + std::to_string(p.detections)};
}

//! One request on a new TCP connection to 127.0.0.1:port; the reply up to its ';' (or what came
//! within timeoutS).
inline std::string request(int port, const std::string& text, double timeoutS = 5.0) {
  const int fd = ::socket(AF_INET, SOCK_STREAM, 0);
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_port = htons(static_cast<std::uint16_t>(port));
  a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  std::string reply;
  if (::connect(fd, reinterpret_cast<sockaddr*>(&a), sizeof a) == 0 &&
      ::send(fd, text.data(), text.size(), 0) == static_cast<ssize_t>(text.size())) {
    const auto t0 = Clock::now();
    char buf[256];
    while (since(t0) < timeoutS && reply.find(';') == std::string::npos) {
      pollfd p{fd, POLLIN, 0};
      if (::poll(&p, 1, 50) <= 0) continue;
      const ssize_t n = ::recv(fd, buf, sizeof buf, 0);
      if (n <= 0) break;
      reply.append(buf, static_cast<std::size_t>(n));
    }
  }
  ::close(fd);
  return reply;
}

//! Polls `done` every 10 ms until it holds or timeoutS passes; returns whether it held.
inline bool waitUntil(const std::function<bool()>& done, double timeoutS) {
  const auto t0 = Clock::now();
  while (since(t0) < timeoutS) {
    if (done()) return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  return done();
}

}  // namespace pickline::testing
