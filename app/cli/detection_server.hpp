#pragma once
// The smart-camera side of the detections link (docs/link-protocols.md, "Detections"): a TCP
// server that sends each detection line to every connected client, as an industrial smart camera
// does. The workbench's DetectionsSession (app/link) connects to it as a client. POSIX sockets,
// no Qt (pickline-cli does not link the Qt link layer).
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

namespace pickline::cli {

class DetectionLineServer {
 public:
  DetectionLineServer() = default;
  DetectionLineServer(const DetectionLineServer&) = delete;
  DetectionLineServer& operator=(const DetectionLineServer&) = delete;
  ~DetectionLineServer();

  //! Listens on `host` (a numeric IPv4 address) and `port` (0: any free port). Returns an empty
  //! string or the reason it failed (address in use, not an address, ...).
  [[nodiscard]] std::string listen(const std::string& host, int port);
  //! The port listened on (after listen()).
  [[nodiscard]] int port() const noexcept { return port_; }
  //! Accepts every client waiting; blocks up to `timeout` [s] for the first one when there is none
  //! yet and timeout > 0.
  void accept_clients(double timeout = 0.0);
  //! Sends the text to every client; a client whose connection failed or that stalls for more
  //! than 0.2 s is dropped (the camera never waits for a consumer).
  void send(const std::string& text);
  [[nodiscard]] std::size_t clients() const noexcept { return clients_.size(); }
  //! Connections accepted so far.
  [[nodiscard]] std::size_t connections() const noexcept { return connections_; }
  //! Clients dropped after a failed send.
  [[nodiscard]] std::size_t dropped() const noexcept { return dropped_; }

 private:
  int listen_fd_{-1};
  int port_{0};
  std::vector<int> clients_;
  std::size_t connections_{0};
  std::size_t dropped_{0};
};

}  // namespace pickline::cli
