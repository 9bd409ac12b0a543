#pragma once
// Trains several runs `workers` at a time: each run is single-threaded and deterministic, so
// runs in parallel give the same folders as one after another. The first failure is rethrown
// once every worker has stopped; `train(i)` is called once for each of 0..jobs-1 that is this
// rank's (i mod ranks = rank: the study spread over the ranks of a data-parallel run) and may
// report progress through `say` (serialised).
#include <algorithm>
#include <atomic>
#include <exception>
#include <functional>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

namespace rarl {

inline void train_in_parallel(size_t jobs, int workers, const std::function<std::string(size_t)>& train,
                              const std::function<void(const std::string&)>& say, int rank = 0, int ranks = 1) {
  std::atomic<size_t> next{static_cast<size_t>(rank)};
  std::mutex mutex;
  std::exception_ptr failure;
  auto worker = [&] {
    for (size_t i; (i = next.fetch_add(static_cast<size_t>(ranks))) < jobs;) {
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
}

}  // namespace rarl
