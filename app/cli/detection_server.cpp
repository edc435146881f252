// The detections link's server side: every detection line to every connected client (POSIX TCP).
#include "detection_server.hpp"

#include <arpa/inet.h>
#include <fcntl.h>
#include <netinet/in.h>
#include <netinet/tcp.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>

namespace pickline::cli {

DetectionLineServer::~DetectionLineServer() {
  for (int c : clients_) ::close(c);
  if (listen_fd_ >= 0) ::close(listen_fd_);
}

std::string DetectionLineServer::listen(const std::string& host, int port) {
  if (port < 0 || port > 65535) return "port " + std::to_string(port) + " is outside [0, 65535]";
  sockaddr_in addr{};
  addr.sin_family = AF_INET;
  addr.sin_port = htons(static_cast<std::uint16_t>(port));
  if (::inet_pton(AF_INET, host.c_str(), &addr.sin_addr) != 1) return "'" + host + "' is not an IPv4 address";
  listen_fd_ = ::socket(AF_INET, SOCK_STREAM | SOCK_CLOEXEC, 0);
  if (listen_fd_ < 0) return std::string("socket: ") + std::strerror(errno);
  const int one = 1;
  ::setsockopt(listen_fd_, SOL_SOCKET, SO_REUSEADDR, &one, sizeof one);
  if (::bind(listen_fd_, reinterpret_cast<sockaddr*>(&addr), sizeof addr) != 0 || ::listen(listen_fd_, 8) != 0) {
    const std::string why = std::strerror(errno);
    ::close(listen_fd_);
    listen_fd_ = -1;
    return "cannot listen on " + host + ":" + std::to_string(port) + ": " + why;
  }
  socklen_t len = sizeof addr;
  ::getsockname(listen_fd_, reinterpret_cast<sockaddr*>(&addr), &len);
  port_ = ntohs(addr.sin_port);
  ::fcntl(listen_fd_, F_SETFL, ::fcntl(listen_fd_, F_GETFL) | O_NONBLOCK);
  return {};
}

void DetectionLineServer::accept_clients(double timeout) {
  if (listen_fd_ < 0) return;
  if (clients_.empty() && timeout > 0.0) {
    pollfd p{listen_fd_, POLLIN, 0};
    (void)::poll(&p, 1, static_cast<int>(timeout * 1000.0));
  }
  while (true) {
    const int c = ::accept4(listen_fd_, nullptr, nullptr, SOCK_CLOEXEC);
    if (c < 0) return;  // EAGAIN: nobody waiting
    const int one = 1;
    ::setsockopt(c, IPPROTO_TCP, TCP_NODELAY, &one, sizeof one);
    timeval tv{0, 200000};
    ::setsockopt(c, SOL_SOCKET, SO_SNDTIMEO, &tv, sizeof tv);
    clients_.push_back(c);
    ++connections_;
  }
}

void DetectionLineServer::send(const std::string& text) {
  accept_clients();
  for (auto it = clients_.begin(); it != clients_.end();) {
    std::size_t sent = 0;
    bool ok = true;
    while (sent < text.size()) {
      const ssize_t n = ::send(*it, text.data() + sent, text.size() - sent, MSG_NOSIGNAL);
      if (n <= 0) {
        if (n < 0 && errno == EINTR) continue;
        ok = false;
        break;
      }
      sent += static_cast<std::size_t>(n);
    }
    if (ok) {
      ++it;
    } else {
      ::close(*it);
      it = clients_.erase(it);
      ++dropped_;
    }
  }
}

}  // namespace pickline::cli
