// Misbehaving clients against `rarl serve` (README, "Service benchmark"), all at once over
// loopback, while a well-behaved one asks GET /healthz every 5 ms:
//   - `--slow` sockets sending one byte every 200 ms and never finishing a request (reopened
//     when the server gives up on them with 408);
//   - `--chunked` clients streaming a chunked body of 100 MB each (refused with 413);
//   - a flood of `--flood` POST /v1/sessions from two clients (201 until the cap, then 429).
// It prints /healthz's latency (p50, p99, max), what each abuser was answered, and the server's
// largest resident memory (from /proc/PID/status, sampled every 100 ms) when given --pid.
// Usage: bench_serve_abuse URL POLICY [--pid PID] [--slow 256] [--chunked 10] [--flood 100000] [--seconds 10]
#include <arpa/inet.h>
#include <netinet/in.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <string>
#include <thread>
#include <vector>

#include <httplib.h>

namespace {

using Clock = std::chrono::steady_clock;

struct Options {
  std::string url, policy;
  int pid = 0, slow = 256, chunked = 10, flood = 100000;
  double seconds = 10;
};

[[noreturn]] void die(const std::string& what) {
  std::fprintf(stderr, "bench_serve_abuse: %s\n", what.c_str());
  std::exit(2);
}

int port_of(const std::string& url) {
  const size_t colon = url.rfind(':');
  if (colon == std::string::npos) die("expected a URL http://127.0.0.1:PORT, not " + url);
  return std::atoi(url.c_str() + colon + 1);
}

int connect_to(int port) {
  const int fd = ::socket(AF_INET, SOCK_STREAM, 0);
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_port = htons(static_cast<uint16_t>(port));
  a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  if (::connect(fd, reinterpret_cast<sockaddr*>(&a), sizeof a) != 0) {
    ::close(fd);
    return -1;
  }
  return fd;
}

// The status of a reply waiting on `fd` (0 when none yet), without blocking.
int status_waiting(int fd) {
  pollfd p{fd, POLLIN, 0};
  if (::poll(&p, 1, 0) <= 0) return 0;
  char buf[512];
  const ssize_t n = ::recv(fd, buf, sizeof buf, MSG_DONTWAIT);
  if (n <= 0) return -1;  // closed
  return n > 12 && std::strncmp(buf, "HTTP/1.1 ", 9) == 0 ? std::atoi(buf + 9) : -1;
}

long rss_kib(int pid) {
  std::ifstream in("/proc/" + std::to_string(pid) + "/status");
  for (std::string line; std::getline(in, line);)
    if (line.rfind("VmRSS:", 0) == 0) return std::atol(line.c_str() + 6);
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  Options o;
  std::vector<std::string> positional;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    const auto value = [&] {
      if (i + 1 >= argc) die(a + " needs a value");
      return std::string(argv[++i]);
    };
    if (a == "--pid") o.pid = std::stoi(value());
    else if (a == "--slow") o.slow = std::stoi(value());
    else if (a == "--chunked") o.chunked = std::stoi(value());
    else if (a == "--flood") o.flood = std::stoi(value());
    else if (a == "--seconds") o.seconds = std::stod(value());
    else if (a.rfind("--", 0) == 0) die("unknown option " + a);
    else positional.push_back(a);
  }
  if (positional.size() != 2) die("usage: bench_serve_abuse URL POLICY [--pid PID] [--slow 256] [--chunked 10] [--flood 100000] [--seconds 10]");
  o.url = positional[0];
  o.policy = positional[1];
  const int port = port_of(o.url);
  const auto end = Clock::now() + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(o.seconds));
  std::atomic<long> slow_408{0}, chunked_413{0}, created{0}, full_429{0}, other{0}, max_rss{0};
  std::vector<std::thread> abusers;

  abusers.emplace_back([&] {  // the slow sockets, a byte each every 200 ms
    std::vector<int> fds(static_cast<size_t>(o.slow), -1);
    while (Clock::now() < end) {
      for (int& fd : fds) {
        if (fd >= 0) {
          const int s = status_waiting(fd);
          if (s != 0) {
            slow_408 += s == 408;
            ::close(fd);
            fd = -1;
          }
        }
        if (fd < 0) fd = connect_to(port);
        if (fd >= 0) ::send(fd, "G", 1, MSG_NOSIGNAL);
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(200));
    }
    for (int fd : fds)
      if (fd >= 0) ::close(fd);
  });
  for (int c = 0; c < o.chunked; ++c)
    abusers.emplace_back([&] {  // 100 MB chunked bodies
      const std::string chunk = "10000\r\n" + std::string(0x10000, 'x') + "\r\n";
      {
        const int fd = connect_to(port);
        if (fd < 0) return;
        const std::string head = "POST /v1/decide HTTP/1.1\r\nHost: x\r\nTransfer-Encoding: chunked\r\n\r\n";
        ::send(fd, head.data(), head.size(), MSG_NOSIGNAL);
        for (size_t sent = 0; sent < (100u << 20) && Clock::now() < end; sent += chunk.size()) {
          if (::send(fd, chunk.data(), chunk.size(), MSG_NOSIGNAL) < 0) break;
          if (const int s = status_waiting(fd); s != 0) {
            chunked_413 += s == 413;
            break;
          }
        }
        ::close(fd);
      }
    });
  std::atomic<int> flooded{0};
  for (int c = 0; c < 2; ++c)
    abusers.emplace_back([&] {  // the session flood
      httplib::Client client(o.url);
      const std::string body = "{\"policy\": \"" + o.policy + "\"}";
      while (Clock::now() < end && flooded++ < o.flood) {
        const auto r = client.Post("/v1/sessions", body, "application/json");
        if (r && r->status == 201) ++created;
        else if (r && r->status == 429) ++full_429;
        else ++other;
      }
    });
  if (o.pid > 0)
    abusers.emplace_back([&] {
      while (Clock::now() < end) {
        max_rss = std::max(max_rss.load(), rss_kib(o.pid));
        std::this_thread::sleep_for(std::chrono::milliseconds(100));
      }
    });

  // The well-behaved client.
  std::vector<double> latency;
  httplib::Client health(o.url);
  health.set_connection_timeout(10);
  long failed = 0;
  std::this_thread::sleep_for(std::chrono::milliseconds(300));  // the abuse under way first
  while (Clock::now() < end) {
    const auto t0 = Clock::now();
    const auto r = health.Get("/healthz");
    latency.push_back(std::chrono::duration<double>(Clock::now() - t0).count());
    if (!r || r->status != 200) ++failed;
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  for (auto& t : abusers) t.join();
  std::sort(latency.begin(), latency.end());
  const auto at = [&](double q) { return latency.empty() ? 0.0 : latency[std::min(latency.size() - 1, static_cast<size_t>(q * latency.size()))]; };
  std::printf("healthz under abuse: %zu requests, %ld failed; p50 %.0f us, p99 %.0f us, max %.0f us\n", latency.size(), failed,
              at(0.5) * 1e6, at(0.99) * 1e6, latency.empty() ? 0.0 : latency.back() * 1e6);
  std::printf("slow sockets: %d held, %ld answered 408; chunked 100 MB bodies: %ld answered 413\n", o.slow, slow_408.load(),
              chunked_413.load());
  std::printf("session flood: %d sent, %ld created, %ld answered 429, %ld other\n", std::min(flooded.load(), o.flood),
              created.load(), full_429.load(), other.load());
  if (o.pid > 0) std::printf("server resident memory: at most %.1f MiB\n", static_cast<double>(max_rss.load()) / 1024);
  return 0;
}
