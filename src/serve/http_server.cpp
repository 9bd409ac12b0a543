#include "serve/http_server.hpp"

#include <fcntl.h>
#include <netdb.h>
#include <netinet/in.h>
#include <netinet/tcp.h>
#include <sys/epoll.h>
#include <sys/resource.h>
#include <sys/eventfd.h>
#include <sys/socket.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cerrno>
#include <chrono>
#include <condition_variable>
#include <cstring>
#include <deque>
#include <mutex>
#include <stdexcept>
#include <string_view>
#include <thread>
#include <unordered_map>

#include <fmt/format.h>

#include "core/json.hpp"
#include "serve/http_request.hpp"

namespace rarl {
namespace {

using Clock = std::chrono::steady_clock;

Clock::duration seconds(double s) { return std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(s)); }

const char* reason_of(int status) {
  switch (status) {
    case 100: return "Continue";
    case 200: return "OK";
    case 201: return "Created";
    case 400: return "Bad Request";
    case 401: return "Unauthorized";
    case 404: return "Not Found";
    case 405: return "Method Not Allowed";
    case 408: return "Request Timeout";
    case 409: return "Conflict";
    case 413: return "Content Too Large";
    case 429: return "Too Many Requests";
    case 431: return "Request Header Fields Too Large";
    case 500: return "Internal Server Error";
    case 501: return "Not Implemented";
    case 503: return "Service Unavailable";
    case 505: return "HTTP Version Not Supported";
    default: return "Unknown";
  }
}

std::string response(const ServiceReply& r, bool close) {
  std::string out = fmt::format("HTTP/1.1 {} {}\r\nContent-Type: {}\r\nContent-Length: {}\r\n", r.status, reason_of(r.status),
                                r.content_type, r.body.size());
  if (!r.allow.empty()) out += "Allow: " + r.allow + "\r\n";
  if (close) out += "Connection: close\r\n";
  out += "\r\n";
  out += r.body;
  return out;
}

ServiceReply error_reply(int status, const std::string& message) {
  return {status, Json{{"error", message}}.dump(), "application/json", {}};
}

struct Connection {
  enum class State { reading, working, writing, draining, closed };
  int fd = -1;
  uint64_t id = 0;
  State state = State::reading;
  std::string in, out;
  size_t out_done = 0;
  HttpRequestReader reader;
  bool close_after = false, continue_sent = false;
  size_t drained = 0;
  Clock::time_point deadline;
};

struct Work {
  int fd;
  uint64_t id;
  HttpRequest request;
  std::string caller;
};

struct Done {
  int fd;
  uint64_t id;
  std::string bytes;
  size_t sent;  // what the worker already sent of it
  bool close;
};

}  // namespace

bool same_secret(const std::string& given, const std::string& secret) {
  unsigned char differ = given.size() != secret.size();
  for (size_t i = 0; i < secret.size(); ++i)
    differ |= static_cast<unsigned char>((i < given.size() ? given[i] : 0) ^ secret[i]);
  return differ == 0;
}

std::string url_of(const std::string& host, int port) {
  return host.find(':') == std::string::npos ? fmt::format("http://{}:{}", host, port) : fmt::format("http://[{}]:{}", host, port);
}

struct HttpServer::Impl {
  Impl(DecisionService& s, HttpOptions o) : service(s), options(std::move(o)) {}
  ~Impl() {
    for (int fd : {listen_fd, epoll_fd, wake_fd})
      if (fd >= 0) ::close(fd);
  }

  DecisionService& service;
  HttpOptions options;
  int listen_fd = -1, epoll_fd = -1, wake_fd = -1;
  std::atomic<bool> stopping{false};
  std::unordered_map<int, Connection> connections;  // by socket; the loop's own
  std::vector<std::pair<int, uint64_t>> closed;      // closed this turn, forgotten at its end
  uint64_t next_id = 1;

  std::mutex work_mutex;
  std::condition_variable work_ready;
  std::deque<Work> work;
  bool workers_stop = false;
  std::mutex done_mutex;
  std::vector<Done> done;

  std::atomic<size_t> open{0}, refused{0}, timed_out{0}, too_large{0};

  void wake() {
    const uint64_t one = 1;
    [[maybe_unused]] const ssize_t n = ::write(wake_fd, &one, sizeof one);
  }

  void watch(int fd, uint32_t events, int op = EPOLL_CTL_MOD) {
    epoll_event e{};
    e.events = events;
    e.data.fd = fd;
    ::epoll_ctl(epoll_fd, op, fd, &e);
  }

  // Closed now, forgotten at the end of the loop's turn: whoever is still inside a call on it
  // sees State::closed.
  void close_connection(Connection& c) {
    if (c.state == Connection::State::closed) return;
    ::epoll_ctl(epoll_fd, EPOLL_CTL_DEL, c.fd, nullptr);
    ::close(c.fd);
    c.state = Connection::State::closed;
    closed.emplace_back(c.fd, c.id);
    --open;
  }

  void forget_closed() {
    for (const auto& [fd, id] : closed)
      if (auto it = connections.find(fd); it != connections.end() && it->second.id == id) connections.erase(it);
    closed.clear();
  }

  void accept_all() {
    for (;;) {
      const int fd = ::accept4(listen_fd, nullptr, nullptr, SOCK_NONBLOCK | SOCK_CLOEXEC);
      if (fd < 0) return;  // EAGAIN (bind() made room for max_connections descriptors)
      if (open.load() >= options.max_connections) {
        ++refused;  // (counted first: the client may look as soon as it reads the reply)
        static const std::string full = response(error_reply(503, "the service holds its limit of connections; try again"), true);
        [[maybe_unused]] const ssize_t n = ::send(fd, full.data(), full.size(), MSG_NOSIGNAL | MSG_DONTWAIT);
        ::close(fd);
        continue;
      }
      const int one = 1;
      ::setsockopt(fd, IPPROTO_TCP, TCP_NODELAY, &one, sizeof one);
      Connection& c = connections[fd];
      c = Connection{};  // the socket's number may be a closed connection's of this turn
      c.fd = fd;
      c.id = next_id++;
      c.deadline = Clock::now() + seconds(options.idle_timeout);
      ++open;
      watch(fd, EPOLLIN | EPOLLRDHUP, EPOLL_CTL_ADD);
    }
  }

  // Sends what it can of c.out; when all of it is sent, the connection reads its next request
  // (advance() serves what it has already sent).
  void write_out(Connection& c) {
    while (c.out_done < c.out.size()) {
      const ssize_t n = ::send(c.fd, c.out.data() + c.out_done, c.out.size() - c.out_done, MSG_NOSIGNAL);
      if (n < 0) {
        if (errno == EINTR) continue;
        if (errno == EAGAIN || errno == EWOULDBLOCK) {
          watch(c.fd, EPOLLOUT);
          return;
        }
        return close_connection(c);
      }
      c.out_done += static_cast<size_t>(n);
    }
    c.out.clear();
    c.out_done = 0;
    if (c.close_after) {
      // Half-closed, then what the client still sends is read and dropped for a moment, so
      // that it reads the reply instead of a reset.
      ::shutdown(c.fd, SHUT_WR);
      c.state = Connection::State::draining;
      c.deadline = Clock::now() + std::chrono::seconds(1);
      return watch(c.fd, EPOLLIN | EPOLLRDHUP);
    }
    c.state = Connection::State::reading;
    c.reader.reset();
    c.continue_sent = false;
    c.deadline = Clock::now() + seconds(options.idle_timeout);
    watch(c.fd, EPOLLIN | EPOLLRDHUP);
  }

  // Sends `bytes` (of which a worker may have sent `sent` already) and the connection goes on.
  void send_reply(Connection& c, std::string bytes, size_t sent, bool close) {
    c.close_after = close;
    c.out = std::move(bytes);
    c.out_done = sent;
    c.state = Connection::State::writing;
    c.deadline = Clock::now() + seconds(options.write_timeout);
    write_out(c);
  }

  void reply(Connection& c, const ServiceReply& r, bool close) { send_reply(c, response(r, close), 0, close); }

  // Serves the requests c.in holds, one after another (a loop, not recursion: a client may send
  // thousands at once), until one waits for more bytes, a worker, or the client's reading.
  void advance(Connection& c) {
    while (c.state == Connection::State::reading && !c.in.empty()) {
      if (!c.reader.started()) {
        c.reader.mark_started();
        c.deadline = Clock::now() + seconds(options.request_timeout);
      }
      switch (c.reader.read(c.in, {options.max_header, options.max_body})) {
        case HttpRequestReader::Result::more:
          if (c.reader.expects_continue() && !c.continue_sent) {
            c.continue_sent = true;  // best effort: a client that does not get it sends the body anyway
            static constexpr std::string_view go = "HTTP/1.1 100 Continue\r\n\r\n";
            [[maybe_unused]] const ssize_t n = ::send(c.fd, go.data(), go.size(), MSG_NOSIGNAL | MSG_DONTWAIT);
          }
          return;
        case HttpRequestReader::Result::refused:
          if (c.reader.status() == 413 || c.reader.status() == 431) ++too_large;
          service.count_refused(c.reader.status(), 0.0);
          return reply(c, error_reply(c.reader.status(), c.reader.why()), true);
        case HttpRequestReader::Result::done:
          dispatch(c);
          break;
      }
    }
  }

  // The token a request carries: its name, or nullptr when it carries none of them.
  const Token* token_of(const HttpRequest& r) const {
    const std::string_view bearer = "Bearer ";
    const std::string given = r.authorization.rfind(bearer, 0) == 0 ? r.authorization.substr(bearer.size()) : std::string();
    const Token* found = nullptr;
    for (const Token& t : options.tokens)  // every one compared, whichever matches
      if (same_secret(given, t.secret)) found = &t;
    return found;
  }

  void dispatch(Connection& c) {
    HttpRequest& r = c.reader.request();
    std::string caller;
    if (!options.tokens.empty()) {
      const Token* t = token_of(r);
      if (!t) {
        service.count_refused(401, 0.0);
        return reply(c, error_reply(401, "a token is required: Authorization: Bearer TOKEN"), !r.keep_alive);
      }
      caller = t->name;
    }
    // What needs no lock another request holds waits for no worker: /healthz, a ready `next`.
    if (auto ready = service.answer_at_once(r.method, r.path, caller)) return reply(c, *ready, !r.keep_alive);
    c.state = Connection::State::working;
    // Out of the loop's sight while a worker has its request: the worker sends the reply itself
    // (a hop fewer for the client to wait for), and the loop never closes a socket it uses.
    ::epoll_ctl(epoll_fd, EPOLL_CTL_DEL, c.fd, nullptr);
    {
      std::lock_guard lock(work_mutex);
      work.push_back({c.fd, c.id, std::move(r), std::move(caller)});
    }
    work_ready.notify_one();
  }

  void on_readable(Connection& c) {
    char buffer[64 << 10];
    for (int reads = 0; reads < 16; ++reads) {
      const ssize_t n = ::recv(c.fd, buffer, sizeof buffer, 0);
      if (n == 0) return close_connection(c);
      if (n < 0) {
        if (errno == EINTR) continue;
        if (errno == EAGAIN || errno == EWOULDBLOCK) return;
        return close_connection(c);
      }
      if (c.state == Connection::State::draining) {
        if ((c.drained += static_cast<size_t>(n)) > (256u << 10)) return close_connection(c);
        continue;
      }
      c.in.append(buffer, static_cast<size_t>(n));
      advance(c);
      if (c.state != Connection::State::reading) return;
    }
  }

  void on_event(int fd, uint32_t events) {
    auto it = connections.find(fd);
    if (it == connections.end()) return;
    Connection& c = it->second;
    if (c.state == Connection::State::closed) return;
    if (c.state == Connection::State::working) return;  // (not watched then)
    if (events & EPOLLERR) return close_connection(c);
    if (c.state == Connection::State::writing && (events & EPOLLOUT)) {
      write_out(c);
      return advance(c);  // requests sent before the reply was read
    }
    if (events & (EPOLLIN | EPOLLRDHUP | EPOLLHUP)) on_readable(c);
  }

  void take_done() {
    std::vector<Done> ready;
    {
      std::lock_guard lock(done_mutex);
      ready.swap(done);
    }
    for (Done& d : ready) {
      auto it = connections.find(d.fd);
      if (it == connections.end() || it->second.id != d.id || it->second.state != Connection::State::working) continue;
      Connection& c = it->second;  // (closed meanwhile, it is not found or not working)
      watch(c.fd, 0, EPOLL_CTL_ADD);
      send_reply(c, std::move(d.bytes), d.sent, d.close);
      advance(c);
    }
  }

  void sweep() {
    const auto now = Clock::now();
    std::vector<int> late;
    for (const auto& [fd, c] : connections)
      if (c.state != Connection::State::working && c.state != Connection::State::closed && now > c.deadline) late.push_back(fd);
    for (int fd : late) {
      Connection& c = connections.at(fd);
      ++timed_out;
      if (c.state == Connection::State::reading && c.reader.started()) {
        service.count_refused(408, 0.0);
        reply(c, error_reply(408, "the request did not arrive in time"), true);
      } else {
        close_connection(c);
      }
    }
  }

  void work_loop() {
    for (;;) {
      Work w;
      {
        std::unique_lock lock(work_mutex);
        work_ready.wait(lock, [&] { return workers_stop || !work.empty(); });
        if (work.empty()) return;
        w = std::move(work.front());
        work.pop_front();
      }
      const HttpRequest& r = w.request;
      std::string bytes = response(service.handle(r.method, r.path, r.body, w.caller), !r.keep_alive);
      // What the socket takes now goes at once; the loop sends the rest, and reads what follows.
      size_t sent = 0;
      while (sent < bytes.size()) {
        const ssize_t n = ::send(w.fd, bytes.data() + sent, bytes.size() - sent, MSG_NOSIGNAL | MSG_DONTWAIT);
        if (n > 0) sent += static_cast<size_t>(n);
        else if (n < 0 && errno == EINTR) continue;
        else break;
      }
      {
        std::lock_guard lock(done_mutex);
        done.push_back({w.fd, w.id, std::move(bytes), sent, !r.keep_alive});
      }
      wake();
    }
  }

  void serve() {
    std::vector<std::thread> workers;
    for (int i = 0; i < std::max(1, options.workers); ++i) workers.emplace_back([this] { work_loop(); });
    epoll_event events[256];
    auto last_sweep = Clock::now();
    while (!stopping) {
      const int n = ::epoll_wait(epoll_fd, events, 256, 50);
      for (int i = 0; i < n; ++i) {
        const int fd = events[i].data.fd;
        if (fd == listen_fd) {
          accept_all();
        } else if (fd == wake_fd) {
          uint64_t count;
          [[maybe_unused]] const ssize_t r = ::read(wake_fd, &count, sizeof count);
          take_done();
        } else {
          on_event(fd, events[i].events);
        }
      }
      if (Clock::now() - last_sweep > std::chrono::milliseconds(50)) {
        sweep();
        last_sweep = Clock::now();
      }
      forget_closed();
    }
    {
      std::lock_guard lock(work_mutex);
      workers_stop = true;
    }
    work_ready.notify_all();
    for (auto& t : workers) t.join();
    for (auto& [fd, c] : connections) close_connection(c);
    forget_closed();
  }
};

HttpServer::HttpServer(DecisionService& service, HttpOptions options)
    : impl_(std::make_unique<Impl>(service, std::move(options))) {
  service.set_more_readings([this](std::vector<Reading>& r) {
    const HttpStats s = stats();
    r.push_back({"rarl_http_connections", "gauge", "Connections open.", static_cast<double>(s.open)});
    r.push_back({"rarl_http_connections_limit", "gauge", "Connections held at most (--max-connections).",
                 static_cast<double>(impl_->options.max_connections)});
    r.push_back({"rarl_http_connections_refused_total", "counter", "Connections told 503 at the limit.", static_cast<double>(s.refused)});
    r.push_back({"rarl_http_timed_out_total", "counter", "Connections closed for a deadline (408 when a request was under way).",
                 static_cast<double>(s.timed_out)});
    r.push_back({"rarl_http_too_large_total", "counter", "Requests refused for their size (413, 431).", static_cast<double>(s.too_large)});
  });
}

HttpServer::~HttpServer() { impl_->service.set_more_readings(nullptr); }

int HttpServer::bind() {
  Impl& m = *impl_;
  const std::string where = url_of(m.options.host, m.options.port);
  addrinfo hints{}, *found = nullptr;
  hints.ai_family = AF_UNSPEC;
  hints.ai_socktype = SOCK_STREAM;
  hints.ai_flags = AI_PASSIVE | AI_NUMERICSERV;
  if (const int e = ::getaddrinfo(m.options.host.c_str(), std::to_string(m.options.port).c_str(), &hints, &found); e != 0)
    throw std::runtime_error("cannot listen on " + where + ": " + gai_strerror(e));
  std::string error = "no address";
  for (addrinfo* a = found; a && m.listen_fd < 0; a = a->ai_next) {
    const int fd = ::socket(a->ai_family, a->ai_socktype | SOCK_NONBLOCK | SOCK_CLOEXEC, a->ai_protocol);
    if (fd < 0) continue;
    const int one = 1;
    ::setsockopt(fd, SOL_SOCKET, SO_REUSEADDR, &one, sizeof one);
    if (::bind(fd, a->ai_addr, a->ai_addrlen) == 0 && ::listen(fd, 1024) == 0) {
      m.listen_fd = fd;
    } else {
      error = std::strerror(errno);
      ::close(fd);
    }
  }
  ::freeaddrinfo(found);
  if (m.listen_fd < 0) throw std::runtime_error("cannot listen on " + where + ": " + error);
  sockaddr_storage bound{};
  socklen_t size = sizeof bound;
  ::getsockname(m.listen_fd, reinterpret_cast<sockaddr*>(&bound), &size);
  const int port = ntohs(bound.ss_family == AF_INET6 ? reinterpret_cast<sockaddr_in6*>(&bound)->sin6_port
                                                     : reinterpret_cast<sockaddr_in*>(&bound)->sin_port);
  // Room for every connection the limit allows, and some for the rest (journal, runs): out of
  // descriptors, accept would fail while the socket stays readable, and the loop would spin.
  rlimit files{};
  if (::getrlimit(RLIMIT_NOFILE, &files) == 0) {
    const rlim_t want = static_cast<rlim_t>(m.options.max_connections) + 64;
    if (files.rlim_cur < want) {
      files.rlim_cur = std::min(want, files.rlim_max);
      ::setrlimit(RLIMIT_NOFILE, &files);
    }
    if (files.rlim_cur < want) m.options.max_connections = files.rlim_cur > 128 ? files.rlim_cur - 64 : 64;
  }
  m.epoll_fd = ::epoll_create1(EPOLL_CLOEXEC);
  m.wake_fd = ::eventfd(0, EFD_NONBLOCK | EFD_CLOEXEC);
  if (m.epoll_fd < 0 || m.wake_fd < 0) throw std::runtime_error(std::string("cannot start the server: ") + std::strerror(errno));
  m.watch(m.listen_fd, EPOLLIN, EPOLL_CTL_ADD);
  m.watch(m.wake_fd, EPOLLIN, EPOLL_CTL_ADD);
  return port;
}

void HttpServer::serve() { impl_->serve(); }

void HttpServer::stop() {
  impl_->stopping = true;
  if (impl_->wake_fd >= 0) impl_->wake();
}

HttpStats HttpServer::stats() const {
  return {impl_->open.load(), impl_->refused.load(), impl_->timed_out.load(), impl_->too_large.load()};
}

}  // namespace rarl
