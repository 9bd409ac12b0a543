// Load generator for `rarl serve` (README, "Service benchmark"), over loopback HTTP/1.1 with
// keep-alive connections:
//   1. latency of GET /v1/sessions/ID/next at a fixed rate (open loop: every request has its
//      scheduled send time, and its latency counts from then, so a stall delays the requests
//      behind it as it would a cell controller's, rather than hiding them), p50 / p99 / max;
//      beside it the generator's own lateness (a thread woken after its send time by the
//      scheduler, not held by the server) and the latency without it: from the send time,
//      unless the previous reply came after the scheduled time (then the wait was the server's);
//   2. decisions per second through POST /v1/decide, batches of states sent back to back.
// Usage: bench_serve URL POLICY [--rate 2000] [--seconds 10] [--connections 4] [--batch 1024]
//        [--path /healthz]   (another GET for the latency phase, to compare with next)
// The policy must be an assembly run's; its states are gathered from a played episode.
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <thread>
#include <vector>

#include <sys/prctl.h>

#include <httplib.h>
#include <nlohmann/json.hpp>

namespace {

using nlohmann::json;
using Clock = std::chrono::steady_clock;

struct Options {
  std::string url, policy;
  std::string path;  // the GET of the latency phase; default the session's next
  double rate = 2000, seconds = 10;
  int connections = 4, batch = 1024, decide_clients = 2;
};

constexpr const char* kUsage =
    "usage: bench_serve URL POLICY [--rate 2000] [--seconds 10] [--connections 4] [--batch 1024] [--path /healthz]";

[[noreturn]] void die(const std::string& what) {
  std::fprintf(stderr, "bench_serve: %s\n", what.c_str());
  std::exit(2);
}

json call(httplib::Client& c, const std::string& method, const std::string& path, const json& body = nullptr) {
  const auto r = method == "GET" ? c.Get(path) : c.Post(path, body.dump(), "application/json");
  if (!r) die(method + " " + path + ": no answer");
  if (r->status >= 300) die(method + " " + path + ": " + std::to_string(r->status) + " " + r->body);
  return json::parse(r->body);
}

// A session where the robot decides now: the first decision of an episode in which the human
// starts the first operation open to it.
std::string session_at_a_robot_decision(httplib::Client& c, const std::string& policy) {
  json s = call(c, "POST", "/v1/sessions", {{"policy", policy}});
  const std::string id = s["session"];
  for (int i = 0; i < 50 && s["next"]["action"].is_null(); ++i) {
    std::string human = "wait";
    for (const json& op : s["state"]["operations"])
      if (op["status"] == "todo") {
        human = "start:" + op["id"].get<std::string>();
        break;
      }
    s = call(c, "POST", "/v1/sessions/" + id + "/actions", {{"agent", "human"}, {"action", human}});
  }
  if (s["next"]["action"].is_null()) die("no robot decision reached in session " + id);
  return id;
}

// The states of an episode in which the robot plays `next` and the human waits when it may
// and otherwise starts the first operation it can: `count` of them, repeated as needed.
json states_of_an_episode(httplib::Client& c, const std::string& policy, int count) {
  std::vector<json> seen;
  const std::string id = call(c, "POST", "/v1/sessions", {{"policy", policy}})["session"];
  json s = call(c, "GET", "/v1/sessions/" + id);
  for (int step = 0; step < 200 && !s["state"]["terminated"] && !s["state"]["truncated"]; ++step) {
    seen.push_back(s["state"]);
    const json next = call(c, "GET", "/v1/sessions/" + id + "/next");
    const json& agents = s["state"]["agents"];
    if (agents["robot"]["decides"])
      s = call(c, "POST", "/v1/sessions/" + id + "/actions", {{"agent", "robot"}, {"action", next["action"]}});
    if (s["state"]["agents"]["human"]["decides"]) {
      std::vector<std::string> choices;
      for (const json& op : s["state"]["operations"])
        choices.push_back((op["status"] == "defective" ? "rework:" : "start:") + op["id"].get<std::string>());
      choices.push_back("wait");
      bool acted = false;
      for (const std::string& a : choices) {
        const auto r = c.Post("/v1/sessions/" + id + "/actions", json{{"agent", "human"}, {"action", a}}.dump(), "application/json");
        if ((acted = r && r->status == 200)) break;
      }
      if (!acted) die("the human cannot act");
    }
    s = call(c, "GET", "/v1/sessions/" + id);
  }
  json states = json::array();
  for (int i = 0; i < count; ++i) states.push_back(seen[i % seen.size()]);
  return states;
}

double percentile(std::vector<double>& v, double p) {
  if (v.empty()) return 0;
  const size_t k = std::min(v.size() - 1, static_cast<size_t>(p * static_cast<double>(v.size())));
  std::nth_element(v.begin(), v.begin() + static_cast<ptrdiff_t>(k), v.end());
  return v[k];
}

void next_latency(const Options& o, const std::string& id) {
  const std::string path = o.path.empty() ? "/v1/sessions/" + id + "/next" : o.path;
  const auto period = std::chrono::duration<double>(o.connections / o.rate);
  const Clock::time_point start = Clock::now() + std::chrono::milliseconds(100);
  const Clock::time_point end = start + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(o.seconds));
  using Series = std::vector<std::vector<double>>;
  Series latencies(o.connections), woke_late(o.connections), without_late_wake(o.connections);
  std::vector<int> failures(o.connections, 0);
  std::vector<std::thread> threads;
  for (int t = 0; t < o.connections; ++t)
    threads.emplace_back([&, t] {
      // The kernel's default timer slack (50 us) would add itself to every request's latency.
      ::prctl(PR_SET_TIMERSLACK, 1UL);
      httplib::Client c(o.url);
      c.set_keep_alive(true);
      c.set_tcp_nodelay(true);
      (void)c.Get("/healthz");  // the connection opened before the clock starts
      // Connections take turns, evenly spaced: together they send at `rate`.
      const auto offset = std::chrono::duration<double>(period.count() * t / o.connections);
      const auto us = [](Clock::duration d) { return std::chrono::duration<double, std::micro>(d).count(); };
      Clock::time_point replied = start;
      for (int64_t k = 0;; ++k) {
        const Clock::time_point due =
            start + std::chrono::duration_cast<Clock::duration>(offset + period * static_cast<double>(k));
        if (due >= end) break;
        const bool held_by_server = replied > due;
        std::this_thread::sleep_until(due);
        const Clock::time_point sent = Clock::now();
        const auto r = c.Get(path);
        replied = Clock::now();
        if (!r || r->status != 200) ++failures[t];
        latencies[t].push_back(us(replied - due));
        woke_late[t].push_back(held_by_server ? 0.0 : us(sent - due));
        without_late_wake[t].push_back(us(replied - (held_by_server ? due : sent)));
      }
    });
  for (auto& t : threads) t.join();
  const auto merged = [&](const Series& s) {
    std::vector<double> all;
    for (const auto& one : s) all.insert(all.end(), one.begin(), one.end());
    return all;
  };
  std::vector<double> all = merged(latencies), late = merged(woke_late), served = merged(without_late_wake);
  int failed = 0;
  for (int f : failures) failed += f;
  const double sent = static_cast<double>(all.size());
  std::printf("GET %s at %.0f requests/s over %d connections, %.0f s: %zu requests, %d failed\n",
              o.path.empty() ? "/v1/sessions/ID/next" : o.path.c_str(), o.rate, o.connections, o.seconds, all.size(), failed);
  const auto line = [&](const char* what, std::vector<double>& v) {
    std::printf("  %s p50 %.0f us, p90 %.0f us, p99 %.0f us, p99.9 %.0f us, max %.0f us\n", what, percentile(v, 0.5),
                percentile(v, 0.9), percentile(v, 0.99), percentile(v, 0.999), *std::max_element(v.begin(), v.end()));
  };
  line("latency", all);
  line("  the generator's own lateness (woken after the send time)", late);
  line("  latency less that lateness", served);
  std::printf("  (achieved %.0f requests/s)\n", sent / o.seconds);
}

void decide_throughput(const Options& o) {
  httplib::Client setup(o.url);
  const std::string body = json{{"policy", o.policy}, {"states", states_of_an_episode(setup, o.policy, o.batch)}}.dump();
  const Clock::time_point start = Clock::now();
  const auto end = start + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(o.seconds));
  std::vector<int64_t> decided(o.decide_clients, 0), requests(o.decide_clients, 0);
  std::vector<std::thread> threads;
  for (int t = 0; t < o.decide_clients; ++t)
    threads.emplace_back([&, t] {
      httplib::Client c(o.url);
      c.set_keep_alive(true);
      c.set_tcp_nodelay(true);
      while (Clock::now() < end) {
        const auto r = c.Post("/v1/decide", body, "application/json");
        if (!r || r->status != 200) die("POST /v1/decide failed");
        ++requests[t];
        decided[t] += o.batch;
      }
    });
  for (auto& t : threads) t.join();
  const double elapsed = std::chrono::duration<double>(Clock::now() - start).count();
  int64_t d = 0, n = 0;
  for (int t = 0; t < o.decide_clients; ++t) d += decided[t], n += requests[t];
  std::printf("POST /v1/decide, %d states a request (%zu bytes), %d clients back to back, %.1f s: %lld requests\n", o.batch,
              body.size(), o.decide_clients, elapsed, static_cast<long long>(n));
  std::printf("  %.0f decisions/s (%.1f ms a request)\n", static_cast<double>(d) / elapsed,
              1000.0 * elapsed * o.decide_clients / static_cast<double>(n));
}

}  // namespace

int main(int argc, char** argv) {
  Options o;
  std::vector<std::string> positional;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    const auto value = [&]() -> double {
      if (i + 1 >= argc) die(a + " needs a value");
      return std::atof(argv[++i]);
    };
    if (a == "--rate") o.rate = value();
    else if (a == "--seconds") o.seconds = value();
    else if (a == "--connections") o.connections = static_cast<int>(value());
    else if (a == "--batch") o.batch = static_cast<int>(value());
    else if (a == "--path") {
      if (i + 1 >= argc) die(a + " needs a value");
      o.path = argv[++i];
    }
    else if (a == "--help" || a == "-h") {
      std::puts(kUsage);
      return 0;
    } else {
      positional.push_back(a);
    }
  }
  if (positional.size() != 2 || o.rate <= 0 || o.seconds <= 0 || o.connections < 1 || o.batch < 1)
    die(kUsage);
  o.url = positional[0];
  o.policy = positional[1];
  httplib::Client c(o.url);
  const std::string id = session_at_a_robot_decision(c, o.policy);
  next_latency(o, id);
  decide_throughput(o);
  return 0;
}
