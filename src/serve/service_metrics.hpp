#pragma once
// What GET /metrics tells a monitoring system, in the Prometheus text format: requests by route
// and status, a latency histogram per route, errors, decisions, sessions. Thread-safe: the HTTP
// layer counts the requests it answers itself (401, 413) from its own threads.
#include <array>
#include <chrono>
#include <cstdint>
#include <map>
#include <mutex>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace rarl {

// A value the service reads at the moment of a scrape (a gauge, or a counter kept elsewhere).
struct Reading {
  std::string_view name, type, help;  // type: "gauge" or "counter"
  double value;
};

class ServiceMetrics {
 public:
  // Upper bounds of the latency buckets, in seconds (the last bucket, +Inf, is implied).
  static constexpr std::array<double, 12> kBuckets = {0.00005, 0.0001, 0.00025, 0.0005, 0.001, 0.0025,
                                                      0.005,   0.01,   0.025,   0.1,    1.0,   10.0};

  // One request answered: `route` is its pattern ("/v1/sessions/{id}/next"), not its path, so
  // the number of series stays fixed whatever clients send. It is kept, not copied: a string
  // literal (the service's route names), so that counting allocates nothing per request.
  void observe(std::string_view route, int status, double seconds);
  void add_decisions(uint64_t n);
  std::string text(const std::vector<Reading>& readings) const;

 private:
  struct Latency {
    std::array<uint64_t, kBuckets.size() + 1> counts{};  // not cumulative; the last is +Inf
    double sum = 0;
    uint64_t count = 0;
  };
  mutable std::mutex mutex_;
  std::map<std::pair<std::string_view, int>, uint64_t> requests_;
  std::map<std::string_view, Latency> latency_;
  uint64_t client_errors_ = 0, server_errors_ = 0, decisions_ = 0;
  std::chrono::steady_clock::time_point started_ = std::chrono::steady_clock::now();
};

}  // namespace rarl
