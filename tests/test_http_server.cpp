// The service's HTTP server on loopback, as misbehaving clients meet it: a chunked body past the
// limit is 413 before the rest is read; slow clients get 408 and never hold the answer to
// anyone else; past the connection limit a client is told 503; HTTP it does not take gets its
// status (400, 405 with Allow, 431, 501, 505); pipelined requests are answered in order; tokens.
// The service has no runs here: the routes that need none are enough.
#include <gtest/gtest.h>
#include <arpa/inet.h>
#include <netinet/in.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <chrono>
#include <string>
#include <thread>
#include <vector>

#include <httplib.h>
#include <nlohmann/json.hpp>

#include "serve/http_server.hpp"
#include "serving.hpp"

namespace rarl {
namespace {

using Clock = std::chrono::steady_clock;

// A server over a service with no runs.
struct Serving {
  explicit Serving(HttpOptions o) : http(service, std::move(o)), server(http.server), port(http.port) {}
  DecisionService service{{}};
  testing::Serving http;
  HttpServer& server;
  int port;
};

// A raw connection, for what a well-behaved client library will not send.
class Socket {
 public:
  explicit Socket(int port) : fd_(::socket(AF_INET, SOCK_STREAM, 0)) {
    sockaddr_in a{};
    a.sin_family = AF_INET;
    a.sin_port = htons(static_cast<uint16_t>(port));
    a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    connected_ = ::connect(fd_, reinterpret_cast<sockaddr*>(&a), sizeof a) == 0;
  }
  ~Socket() { ::close(fd_); }
  Socket(const Socket&) = delete;
  bool connected() const { return connected_; }
  bool send(const std::string& s) { return ::send(fd_, s.data(), s.size(), MSG_NOSIGNAL) == static_cast<ssize_t>(s.size()); }
  // What arrives within `wait`, until the server closes or `until` is seen.
  std::string receive(std::chrono::milliseconds wait, const std::string& until = "") {
    std::string got;
    const auto end = Clock::now() + wait;
    while (Clock::now() < end) {
      pollfd p{fd_, POLLIN, 0};
      const int left = static_cast<int>(std::chrono::duration_cast<std::chrono::milliseconds>(end - Clock::now()).count());
      if (::poll(&p, 1, std::max(left, 1)) <= 0) break;
      char buf[4096];
      const ssize_t n = ::recv(fd_, buf, sizeof buf, 0);
      if (n <= 0) {
        closed_ = true;
        break;
      }
      got.append(buf, static_cast<size_t>(n));
      if (!until.empty() && got.find(until) != std::string::npos) break;
    }
    return got;
  }
  bool closed() const { return closed_; }

 private:
  int fd_;
  bool connected_ = false, closed_ = false;
};

int status_of(const std::string& reply) { return reply.size() > 12 ? std::stoi(reply.substr(9, 3)) : 0; }

// A chunked body past the limit is refused as soon as its size shows it, the connection closed,
// and the server goes on; a chunked body within the limit is read (here: a policy it has not).
TEST(HttpServer, AChunkedBodyPastTheLimitIs413BeforeTheRestIsRead) {
  HttpOptions o;
  o.max_body = 1000;
  Serving serving(o);
  {
    Socket s(serving.port);
    ASSERT_TRUE(s.connected());
    ASSERT_TRUE(s.send("POST /v1/sessions HTTP/1.1\r\nHost: x\r\nTransfer-Encoding: chunked\r\n\r\n"));
    const std::string chunk = "200\r\n" + std::string(0x200, ' ') + "\r\n";  // 512 bytes each
    ASSERT_TRUE(s.send(chunk));
    ASSERT_TRUE(s.send(chunk));  // 1024 bytes: past the limit; the rest of a "107 MB" never goes
    const std::string reply = s.receive(std::chrono::seconds(5), "\r\n\r\n{");
    EXPECT_EQ(status_of(reply), 413) << reply;
    EXPECT_NE(reply.find("Connection: close"), std::string::npos) << reply;
  }
  {
    Socket s(serving.port);
    ASSERT_TRUE(s.send("POST /v1/sessions HTTP/1.1\r\nTransfer-Encoding: chunked\r\n\r\n"
                       "6\r\n{\"poli\r\n10\r\ncy\": \"nothing\"} \r\n0\r\n\r\n"));
    const std::string reply = s.receive(std::chrono::seconds(5), "}");
    EXPECT_EQ(status_of(reply), 404) << reply;
    EXPECT_NE(reply.find("no policy 'nothing'"), std::string::npos) << reply;
  }
  // A chunk size too large to be a number at all.
  Socket s(serving.port);
  ASSERT_TRUE(s.send("POST /v1/decide HTTP/1.1\r\nTransfer-Encoding: chunked\r\n\r\nffffffffffffffffffff\r\n"));
  EXPECT_EQ(status_of(s.receive(std::chrono::seconds(5), "}")), 413);
  EXPECT_EQ(serving.server.stats().too_large, 2u);
  httplib::Client client("127.0.0.1", serving.port);
  EXPECT_EQ(client.Get("/healthz")->status, 200);
}

// Slow clients (a byte at a time, never finishing) each hold a connection, not a worker: every
// /healthz meanwhile is answered, and each slow one gets 408 once its request_timeout is past.
TEST(HttpServer, SlowClientsGet408AndNeverHoldUpOthers) {
  HttpOptions o;
  o.request_timeout = 1.0;
  o.workers = 2;
  Serving serving(o);
  constexpr int kSlow = 64;  // as many as the old server's threads, which they took off the air
  std::vector<std::unique_ptr<Socket>> slow;
  for (int i = 0; i < kSlow; ++i) {
    slow.push_back(std::make_unique<Socket>(serving.port));
    ASSERT_TRUE(slow.back()->send("G"));
  }
  httplib::Client client("127.0.0.1", serving.port);
  const auto begin = Clock::now();
  int answered = 0;
  const std::string request = "ET /healthz HTTP/1.1\r\n";
  for (size_t i = 0; i < request.size() && Clock::now() - begin < std::chrono::milliseconds(700); ++i) {
    for (auto& s : slow) s->send(request.substr(i, 1));
    const auto r = client.Get("/healthz");
    ASSERT_TRUE(r);
    EXPECT_EQ(r->status, 200);
    ++answered;
    std::this_thread::sleep_for(std::chrono::milliseconds(30));
  }
  EXPECT_GT(answered, 5);
  int timed_out = 0;
  for (auto& s : slow) {
    const std::string reply = s->receive(std::chrono::seconds(5), "}");
    timed_out += status_of(reply) == 408;
  }
  EXPECT_EQ(timed_out, kSlow);
  EXPECT_GE(serving.server.stats().timed_out, static_cast<size_t>(kSlow));
}

// Past max_connections a new client is told 503 and closed; once one leaves, a new one is served.
TEST(HttpServer, PastTheConnectionLimitAClientIsTold503) {
  HttpOptions o;
  o.max_connections = 4;
  Serving serving(o);
  std::vector<std::unique_ptr<Socket>> held;
  for (int i = 0; i < 4; ++i) {
    held.push_back(std::make_unique<Socket>(serving.port));
    ASSERT_TRUE(held.back()->send("GET /healthz HTTP/1.1\r\n\r\n"));
    ASSERT_EQ(status_of(held.back()->receive(std::chrono::seconds(5), "}")), 200);  // accepted, and kept alive
  }
  {
    Socket extra(serving.port);
    const std::string reply = extra.receive(std::chrono::seconds(5), "}");
    EXPECT_EQ(status_of(reply), 503) << reply;
  }
  EXPECT_EQ(serving.server.stats().refused, 1u);
  held.pop_back();
  std::unique_ptr<Socket> served;
  for (int i = 0; i < 100 && !served; ++i) {  // the server sees the close within its next turn
    auto next = std::make_unique<Socket>(serving.port);
    next->send("GET /healthz HTTP/1.1\r\n\r\n");
    if (status_of(next->receive(std::chrono::seconds(2), "}")) == 200) served = std::move(next);
    else std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  ASSERT_TRUE(served);
  // The limit and the refusals are in /metrics.
  served->send("GET /metrics HTTP/1.1\r\n\r\n");
  const std::string m = served->receive(std::chrono::seconds(5), "rarl_uptime_seconds");
  EXPECT_NE(m.find("rarl_http_connections_limit 4\n"), std::string::npos) << m;
  const size_t at = m.find("\nrarl_http_connections_refused_total ");  // the value's line, not the HELP's
  ASSERT_NE(at, std::string::npos) << m;
  EXPECT_GE(std::stoi(m.substr(at + 37)), 1) << m;
}

// What it does not take gets its status and a JSON error; the connection survives what it can.
TEST(HttpServer, HttpItDoesNotTakeGetsItsStatus) {
  HttpOptions o;
  o.max_header = 512;
  Serving serving(o);
  const auto ask = [&](const std::string& request) {
    Socket s(serving.port);
    s.send(request);
    return s.receive(std::chrono::seconds(5), "}");
  };
  for (const char* method : {"PATCH", "OPTIONS", "PUT"}) {
    const std::string reply = ask(std::string(method) + " /v1/sessions/abc HTTP/1.1\r\n\r\n");
    EXPECT_EQ(status_of(reply), 405) << method << ": " << reply;
    EXPECT_NE(reply.find("Allow: GET, DELETE\r\n"), std::string::npos) << reply;
  }
  EXPECT_EQ(status_of(ask("DELETE /healthz HTTP/1.1\r\n\r\n")), 405);
  EXPECT_EQ(status_of(ask("PATCH /nothing HTTP/1.1\r\n\r\n")), 404);
  EXPECT_EQ(status_of(ask("GET /healthz HTTP/1.1\r\nX: " + std::string(1000, 'x') + "\r\n\r\n")), 431);
  EXPECT_EQ(status_of(ask("GET /healthz\r\n\r\n")), 400);
  EXPECT_EQ(status_of(ask("get /healthz HTTP/1.1\r\n\r\n")), 400);
  EXPECT_EQ(status_of(ask("GET /healthz HTTP/2.0\r\n\r\n")), 505);
  EXPECT_EQ(status_of(ask("POST /v1/decide HTTP/1.1\r\nTransfer-Encoding: gzip\r\n\r\n")), 501);
  EXPECT_EQ(status_of(ask("POST /v1/decide HTTP/1.1\r\nContent-Length: 3\r\nTransfer-Encoding: chunked\r\n\r\n")), 400);
  EXPECT_EQ(status_of(ask("POST /v1/decide HTTP/1.1\r\nContent-Length: 3x\r\n\r\n")), 400);
  EXPECT_EQ(status_of(ask("POST /v1/decide HTTP/1.1\r\nContent-Length: 99999999\r\n\r\n")), 413);
  // Three requests sent at once are answered in order, on the one connection.
  Socket s(serving.port);
  s.send("GET /healthz HTTP/1.1\r\n\r\nGET /nothing HTTP/1.1\r\n\r\nPOST /v1/sessions HTTP/1.1\r\nContent-Length: 2\r\n\r\n{}");
  std::string replies;
  for (int i = 0; i < 50 && replies.find("expected") == std::string::npos; ++i) replies += s.receive(std::chrono::milliseconds(100));
  const size_t a = replies.find("HTTP/1.1 200"), b = replies.find("HTTP/1.1 404"), c = replies.find("HTTP/1.1 400");
  ASSERT_NE(c, std::string::npos) << replies;
  EXPECT_LT(a, b);
  EXPECT_LT(b, c);
  EXPECT_FALSE(s.closed());
}

// With named tokens: without one, or with a wrong one, 401; with either, served. A secret is
// compared whole whatever its length (same_secret), and IPv6 hosts are printed in brackets.
TEST(HttpServer, TokensAndTheirComparison) {
  HttpOptions o;
  o.tokens = {{"cell1", "s3cret-one"}, {"cell2", "s3cret-two"}};
  Serving serving(o);
  httplib::Client client("127.0.0.1", serving.port);
  EXPECT_EQ(client.Get("/healthz")->status, 401);
  EXPECT_EQ(client.Get("/healthz", {{"Authorization", "Bearer s3cret"}})->status, 401);
  EXPECT_EQ(client.Get("/healthz", {{"Authorization", "Bearer s3cret-one-more"}})->status, 401);
  EXPECT_EQ(client.Get("/healthz", {{"Authorization", "Bearer s3cret-one"}})->status, 200);
  EXPECT_EQ(client.Get("/healthz", {{"Authorization", "Bearer s3cret-two"}})->status, 200);
  EXPECT_TRUE(same_secret("abc", "abc"));
  EXPECT_FALSE(same_secret("abd", "abc"));
  EXPECT_FALSE(same_secret("ab", "abc"));
  EXPECT_FALSE(same_secret("abcd", "abc"));
  EXPECT_FALSE(same_secret("", "abc"));
  EXPECT_EQ(url_of("::", 8080), "http://[::]:8080");
  EXPECT_EQ(url_of("127.0.0.1", 80), "http://127.0.0.1:80");
}

}  // namespace
}  // namespace rarl
