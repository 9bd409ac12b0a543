#include "serve/service_metrics.hpp"

#include <algorithm>

#include <fmt/format.h>

namespace rarl {

void ServiceMetrics::observe(std::string_view route, int status, double seconds) {
  std::lock_guard lock(mutex_);
  ++requests_[{route, status}];
  Latency& l = latency_[route];
  const size_t bucket = std::lower_bound(kBuckets.begin(), kBuckets.end(), seconds) - kBuckets.begin();
  ++l.counts[bucket];
  l.sum += seconds;
  ++l.count;
  if (status >= 500) ++server_errors_;
  else if (status >= 400) ++client_errors_;
}

void ServiceMetrics::add_decisions(uint64_t n) {
  std::lock_guard lock(mutex_);
  decisions_ += n;
}

std::string ServiceMetrics::text(const std::vector<Reading>& readings) const {
  std::lock_guard lock(mutex_);
  std::string out;
  const auto line = [&out](std::string_view s) { out.append(s).push_back('\n'); };
  line("# HELP rarl_requests_total Requests answered, by route and status.");
  line("# TYPE rarl_requests_total counter");
  for (const auto& [key, n] : requests_)
    line(fmt::format("rarl_requests_total{{route=\"{}\",status=\"{}\"}} {}", key.first, key.second, n));
  line("# HELP rarl_request_duration_seconds Time from a request's arrival at the service to its reply.");
  line("# TYPE rarl_request_duration_seconds histogram");
  for (const auto& [route, l] : latency_) {
    uint64_t cumulative = 0;
    for (size_t b = 0; b < kBuckets.size(); ++b) {
      cumulative += l.counts[b];
      line(fmt::format("rarl_request_duration_seconds_bucket{{route=\"{}\",le=\"{}\"}} {}", route, kBuckets[b], cumulative));
    }
    line(fmt::format("rarl_request_duration_seconds_bucket{{route=\"{}\",le=\"+Inf\"}} {}", route, l.count));
    line(fmt::format("rarl_request_duration_seconds_sum{{route=\"{}\"}} {}", route, l.sum));
    line(fmt::format("rarl_request_duration_seconds_count{{route=\"{}\"}} {}", route, l.count));
  }
  line("# HELP rarl_errors_total Requests answered with an error: client (4xx) or server (5xx).");
  line("# TYPE rarl_errors_total counter");
  line(fmt::format("rarl_errors_total{{kind=\"client\"}} {}", client_errors_));
  line(fmt::format("rarl_errors_total{{kind=\"server\"}} {}", server_errors_));
  line("# HELP rarl_decisions_total Robot actions decided (next, sessions, and every state of /v1/decide).");
  line("# TYPE rarl_decisions_total counter");
  line(fmt::format("rarl_decisions_total {}", decisions_));
  for (const Reading& r : readings) {
    line(fmt::format("# HELP {} {}", r.name, r.help));
    line(fmt::format("# TYPE {} {}", r.name, r.type));
    line(fmt::format("{} {}", r.name, r.value));
  }
  line("# HELP rarl_uptime_seconds Time since the service started.");
  line("# TYPE rarl_uptime_seconds gauge");
  line(fmt::format("rarl_uptime_seconds {:.3f}",
                   std::chrono::duration<double>(std::chrono::steady_clock::now() - started_).count()));
  return out;
}

}  // namespace rarl
