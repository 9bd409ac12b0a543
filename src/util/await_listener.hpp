// Waiting for a server to listen (rank 0's store, for the other ranks of a distributed run).
// Header-only: the learner plugin (librarl_torch.so) links no rarl library.
#pragma once

#include <netdb.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <string>
#include <thread>

namespace rarl {

// True once a connection to host:port is accepted (tried every 10 ms, each try at most 100 ms),
// false at the deadline.
inline bool await_listener(const std::string& host, int port, std::chrono::steady_clock::time_point deadline) {
  addrinfo hints{};
  hints.ai_family = AF_UNSPEC;
  hints.ai_socktype = SOCK_STREAM;
  const std::string service = std::to_string(port);
  while (std::chrono::steady_clock::now() < deadline) {
    addrinfo* found = nullptr;
    if (getaddrinfo(host.c_str(), service.c_str(), &hints, &found) == 0) {
      bool listening = false;
      for (addrinfo* a = found; a && !listening; a = a->ai_next) {
        const int fd = socket(a->ai_family, a->ai_socktype | SOCK_NONBLOCK, a->ai_protocol);
        if (fd < 0) continue;
        if (connect(fd, a->ai_addr, a->ai_addrlen) == 0) {
          listening = true;
        } else if (errno == EINPROGRESS) {
          pollfd p{fd, POLLOUT, 0};
          int error = 0;
          socklen_t length = sizeof error;
          listening = poll(&p, 1, 100) == 1 && getsockopt(fd, SOL_SOCKET, SO_ERROR, &error, &length) == 0 && error == 0;
        }
        close(fd);
      }
      freeaddrinfo(found);
      if (listening) return true;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  return false;
}

}  // namespace rarl
