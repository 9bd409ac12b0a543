#pragma once
// Trains several runs `workers` at a time: each run is single-threaded and deterministic, so
// runs in parallel give the same folders as one after another. The first failure is rethrown
// once every worker has stopped; `train(i)` is called once for each of 0..jobs-1 and may report
// progress through `say` (serialised). With `ranks` (a study spread over the ranks of a
// data-parallel run) this rank trains the runs i mod N = its rank, then waits until every rank
// has trained its share. Returns whether this process goes on to report: alone, or rank 0.
#include <algorithm>
#include <atomic>
#include <exception>
#include <functional>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "core/collective.hpp"

namespace rarl {

inline bool train_in_parallel(size_t jobs, int workers, const std::function<std::string(size_t)>& train,
                              const std::function<void(const std::string&)>& say, Collective* ranks = nullptr) {
  const size_t first = ranks ? static_cast<size_t>(ranks->rank()) : 0, stride = ranks ? static_cast<size_t>(ranks->world_size()) : 1;
  std::atomic<size_t> next{first};
  std::mutex mutex;
  std::exception_ptr failure;
  auto worker = [&] {
    for (size_t i; (i = next.fetch_add(stride)) < jobs;) {
      try {
        const std::string done = train(i);
        std::lock_guard lock(mutex);
        if (say) say(done);
      } catch (...) {
        std::lock_guard lock(mutex);
        if (!failure) failure = std::current_exception();
      }
    }
  };
  std::vector<std::thread> pool;
  for (int w = 0; w < std::max(1, workers); ++w) pool.emplace_back(worker);
  for (auto& t : pool) t.join();
  if (failure) std::rethrow_exception(failure);
  if (!ranks) return true;
  ranks->wait_for_all("waiting for the other ranks' runs");
  return ranks->rank() == 0;
}

}  // namespace rarl
