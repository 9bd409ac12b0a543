#pragma once
// The decision service over HTTP/1.1, with every client bounded: one thread reads and writes
// every connection without blocking (epoll), and hands only whole requests to a few workers, so
// a slow or stuck client holds a connection, never a worker. Per connection: a request's header
// and body must arrive within `request_timeout` (else 408), its header within `max_header`
// bytes (431) and its body within `max_body` bytes whether sent with a length or in chunks
// (413; nothing past the limit is read); a kept-alive connection with no request closes after
// `idle_timeout`, a reply the client does not read after `write_timeout`. Past
// `max_connections` a new connection is told 503 and closed. What needs no lock another request
// holds (DecisionService::answer_at_once: /healthz, a ready `next`) is answered on the reading
// thread itself; a worker sends its reply itself. With tokens, a request without
// `Authorization: Bearer TOKEN` of one of them is 401 (compared in constant time); the token's
// name is the caller the service sees.
// (Debian's cpp-httplib 0.11 reads chunked bodies without a limit and gives each connection a
// thread for its whole life, which is why the server is our own; tests use its client.)
#include <cstddef>
#include <memory>
#include <string>
#include <vector>

#include "serve/decision_service.hpp"

namespace rarl {

struct Token {
  std::string name, secret;
};

struct HttpOptions {
  std::string host = "127.0.0.1";
  int port = 8080;            // 0: any free port (bind() says which)
  std::vector<Token> tokens;  // empty: no authentication
  size_t max_body = 1 << 20;
  size_t max_header = 16 << 10;
  size_t max_connections = 1024;
  double request_timeout = 10;  // seconds, from a request's first byte to its last
  double idle_timeout = 60;     // seconds a kept-alive connection may wait between requests
  double write_timeout = 10;    // seconds a reply may take to be read
  int workers = 8;              // threads serving requests (a long /v1/decide holds one)
};

// What the server has seen, for tests and /metrics.
struct HttpStats {
  size_t open = 0;            // connections now
  size_t refused = 0;         // turned away at max_connections
  size_t timed_out = 0;       // closed for a deadline
  size_t too_large = 0;       // 413 and 431
};

class HttpServer {
 public:
  HttpServer(DecisionService& service, HttpOptions options);
  ~HttpServer();
  // Binds (std::runtime_error when it cannot) and returns the port.
  int bind();
  // Serves until stop(); call bind() first.
  void serve();
  void stop();  // from any thread, a signal handler's watcher included
  HttpStats stats() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

// Equal secrets, compared in time that depends on their lengths only.
bool same_secret(const std::string& given, const std::string& secret);

// "http://HOST:PORT", an IPv6 address in brackets.
std::string url_of(const std::string& host, int port);

}  // namespace rarl
