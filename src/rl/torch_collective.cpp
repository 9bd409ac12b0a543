// The ranks of a data-parallel run over PyTorch's c10d: a TCPStore at MASTER_ADDR:MASTER_PORT
// (served by rank 0) for the rendezvous, then ProcessGroupGloo for the reductions (two ranks
// exchange over a Gloo pair of their own: exchange()). In the
// learner plugin with the rest of libtorch (rl/collective.hpp).
#include <gloo/rendezvous/context.h>
#include <gloo/transport/pair.h>
#include <torch/csrc/distributed/c10d/PrefixStore.hpp>
#include <torch/csrc/distributed/c10d/ProcessGroupGloo.hpp>
#include <torch/csrc/distributed/c10d/TCPStore.hpp>
#include <dirent.h>
#include <sched.h>

#include <algorithm>
#include <chrono>
#include <condition_variable>
#include <cstdlib>
#include <cstring>
#include <functional>
#include <mutex>
#include <set>
#include <string>
#include <thread>
#include <vector>

#include "rl/collective.hpp"
#include "util/await_listener.hpp"

namespace rarl {
namespace {

bool is_loopback(const std::string& host) {
  return host == "localhost" || host.rfind("127.", 0) == 0 || host == "::1";
}

std::set<int> thread_ids() {
  std::set<int> ids;
  if (DIR* d = opendir("/proc/self/task")) {
    while (const dirent* e = readdir(d))
      if (e->d_name[0] != '.') ids.insert(std::atoi(e->d_name));
    closedir(d);
  }
  return ids;
}

// Gloo's I/O thread spins while a rank's own thread holds the connection's lock: its epoll is
// level-triggered and its handler only try-locks the pair, returning at once when the lock is
// taken. Woken by the other rank's message while this rank's thread posts a send or receive, it
// preempted that thread on its core and spun there for a whole scheduler slice: measured on two
// ranks of the grid on two cores (uprobes on Gloo's Pair), 99% of its handler calls found the lock
// taken, in stretches of 2-5 ms, a quarter of the time. As SCHED_BATCH (the same share of the
// core, but a wake-up never preempts) it runs when the rank's thread waits for the exchange, as
// it then does at once: the grid's collectives went from 31-34 ms an iteration to 13-14 ms.
// Best effort: where the scheduler refuses, the threads stay as they were.
void never_preempting(const std::set<int>& threads, const std::set<int>& except) {
  const sched_param none{};
  for (int tid : threads)
    if (!except.count(tid)) sched_setscheduler(tid, SCHED_BATCH, &none);
}

class GlooRanks final : public Collective {
 public:
  explicit GlooRanks(const Rendezvous& r) : rank_(r.rank), world_(r.world_size) {
    timeout_ = std::chrono::milliseconds(static_cast<int64_t>(r.timeout_seconds * 1000));
    guarded("joining the other ranks", [&] {
      // c10d's TCPStore client, refused because rank 0's store is not listening yet (rank 0 loads
      // libtorch at the same time), retries only after a second: measured, every run of `rarl
      // train --nproc 2` started a second late.
      if (r.rank != 0) await_listener(r.master_addr, r.master_port, std::chrono::steady_clock::now() + timeout_);
      c10d::TCPStoreOptions o;
      o.port = static_cast<uint16_t>(r.master_port);
      o.isServer = r.rank == 0;
      o.numWorkers = static_cast<size_t>(r.world_size);
      o.waitWorkers = true;
      o.timeout = timeout_;
      store_ = c10::make_intrusive<c10d::TCPStore>(r.master_addr, o);
      const std::set<int> before = thread_ids();
      auto options = c10d::ProcessGroupGloo::Options::create(timeout_);
      // As torch.distributed picks the address others reach this rank at: GLOO_SOCKET_IFNAME's
      // interface, loopback when rank 0 is on this machine's loopback, else the host name's.
      if (const char* interface = std::getenv("GLOO_SOCKET_IFNAME"); interface && *interface)
        options->devices.push_back(c10d::ProcessGroupGloo::createDeviceForInterface(interface));
      else if (is_loopback(r.master_addr))
        options->devices.push_back(c10d::ProcessGroupGloo::createDeviceForHostname("127.0.0.1"));
      else
        options->devices.push_back(c10d::ProcessGroupGloo::createDefaultDevice());
      group_ = c10::make_intrusive<c10d::ProcessGroupGloo>(store_, r.rank, r.world_size, options);
      if (world_ == 2) connect_exchange(options->devices.front());
      // The threads the device and the group started: Gloo's I/O loop, the group's workers.
      never_preempting(thread_ids(), before);
    });
    heartbeat_ = std::thread([this] { beat(); });
  }

  ~GlooRanks() override {
    {
      std::lock_guard lock(beating_);
      stopping_ = true;
    }
    stop_.notify_all();
    heartbeat_.join();
  }

  int rank() const override { return rank_; }
  double seconds() const override { return seconds_; }
  int world_size() const override { return world_; }

  void sum(std::span<float> values, const char* what) override {
    reduce(values, at::kFloat, [](float a, float b) { return a + b; }, what);
  }
  void sum(std::span<double> values, const char* what) override {
    reduce(values, at::kDouble, [](double a, double b) { return a + b; }, what);
  }
  void max(std::span<int64_t> values, const char* what) override {
    reduce(values, at::kLong, [](int64_t a, int64_t b) { return std::max(a, b); }, what);
  }

  void wait_for_all(const char* what) override {
    const std::string arrived = "rarl/arrived/" + std::to_string(generation_++);
    std::vector<int64_t> beats(world_, -1);
    std::vector<std::chrono::steady_clock::time_point> since(world_, std::chrono::steady_clock::now());
    guarded(what, [&] {
      store_->add(arrived, 1);
      while (store_->add(arrived, 0) < world_) {
        const auto now = std::chrono::steady_clock::now();
        for (int r = 0; r < world_; ++r) {
          const int64_t beat = store_->add("rarl/alive/" + std::to_string(r), 0);
          if (beat != beats[r]) beats[r] = beat, since[r] = now;
          else if (now - since[r] > timeout_)
            throw std::runtime_error("rank " + std::to_string(r) + "'s heartbeat stopped");
        }
        std::this_thread::sleep_for(std::chrono::milliseconds(200));
      }
    });
  }

  void broadcast(std::string& bytes, const char* what) override {
    int64_t size = static_cast<int64_t>(bytes.size());
    broadcast_blob(&size, 1, at::kLong, what);
    bytes.resize(static_cast<size_t>(size));
    if (size > 0) broadcast_blob(bytes.data(), size, at::kByte, what);
  }

 private:
  // Runs a collective step; whatever c10d or Gloo throws (a peer's socket closed, the timeout)
  // means another rank is gone.
  void guarded(const char* what, const std::function<void()>& step) {
    const auto start = std::chrono::steady_clock::now();
    try {
      step();
      seconds_ += std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    } catch (const std::exception& e) {
      std::string why = e.what();
      if (const size_t cut = why.find("\nException raised from"); cut != std::string::npos) why.resize(cut);
      throw RanksLost("rank " + std::to_string(rank_) + " of " + std::to_string(world_) + ": " + what +
                      ": another rank died or did not answer within " + std::to_string(timeout_.count() / 1000) +
                      " s (" + why + ")");
    }
  }

  // Every rank's values, combined in rank order, so that every rank computes the same bits from
  // the same inputs. Exchanged (two ranks) or gathered rather than all-reduced: measured on this
  // project's machine (two ranks over loopback), c10d's Gloo all-reduce took 1.15-1.48 ms a call
  // whatever the size (4 or 20,000 floats), a send and a receive 80-116 us, an all-gather about
  // 300 us.
  template <class T, class Combine>
  void reduce(std::span<T> values, at::ScalarType type, Combine combine, const char* what) {
    if (values.empty() || world_ == 1) return;
    const int64_t n = static_cast<int64_t>(values.size());
    std::vector<const T*> all(world_);
    if (world_ == 2) {
      all[rank_] = values.data();
      all[1 - rank_] = exchange(values, what);
    } else {
      agree_on_length(n, what);
      // The ranks' values land in a buffer kept between calls (a gradient's is reduced 16 times
      // an iteration): rank r's at r * n.
      scratch_.resize(static_cast<size_t>(world_ * n) * sizeof(T));
      T* const landed = reinterpret_cast<T*>(scratch_.data());
      const auto options = at::TensorOptions().dtype(type);
      std::vector<at::Tensor> mine{at::from_blob(values.data(), {n}, options)};
      std::vector<std::vector<at::Tensor>> gathered(1);
      for (int r = 0; r < world_; ++r) {
        all[r] = landed + r * n;
        gathered[0].push_back(at::from_blob(landed + r * n, {n}, options));
      }
      guarded(what, [&] { group_->allgather(gathered, mine)->wait(timeout_); });
    }
    // In place: element i of every rank is read before this rank's is written.
    for (int64_t i = 0; i < n; ++i) {
      T v = all[0][i];
      for (int r = 1; r < world_; ++r) v = combine(v, all[r][i]);
      values[i] = v;
    }
  }

  // Two ranks exchange their values over a Gloo pair of their own, in its synchronous mode: the
  // calling thread writes and reads the socket itself, where the process group's send and
  // receive hand each message to Gloo's I/O thread and wake the caller from it. Both ranks
  // compute between exchanges, so that I/O thread had to take a core from a rank to run: an
  // exchange of 63,000 floats took 276 us back to back and 1.63 ms with 1.5 ms of busy work
  // between; the grid's collectives, 7.2 ms an iteration with the group's send and receive, take
  // 1.7 ms so (2 ranks per iteration 1.44x one rank before, 1.78x now, one run, 2026-12-25). The
  // pair keeps the group's timeout: a rank that dies closes the socket, one that hangs times the
  // read out.
  void connect_exchange(std::shared_ptr<gloo::transport::Device> device) {
    c10d::ProcessGroupGloo::GlooStore store(c10::make_intrusive<c10d::PrefixStore>("rarl/exchange", store_));
    pair_context_ = std::make_shared<gloo::rendezvous::Context>(rank_, world_);
    pair_context_->setTimeout(timeout_);
    pair_context_->connectFullMesh(store, device);
    // Spinning pays only where each rank can have a core of its own (measured on the grid, two
    // ranks on two cores: 1.78x one rank per iteration spinning, 1.75x with blocking reads); a
    // rank spinning on the core its peer needs would take the peer's time slice.
    cpu_set_t cpus;
    const bool cores_to_spare = sched_getaffinity(0, sizeof cpus, &cpus) == 0 && CPU_COUNT(&cpus) >= 2;
    pair_context_->getPair(1 - rank_)->setSync(true, /*busyPoll=*/cores_to_spare);
  }

  // This rank's values sent, the other's received (returned, in exchange_in_). Each message ends
  // with its length, so that exchanges of different lengths (a bug) are a located error. Rank 0
  // writes first and rank 1 reads first: a message larger than the sockets' buffers cannot leave
  // both ranks blocked in a write.
  template <class T>
  const T* exchange(std::span<T> values, const char* what) {
    const size_t bytes = values.size_bytes();
    const int64_t length = static_cast<int64_t>(values.size());
    exchange_out_.resize(bytes + sizeof length);
    exchange_in_.resize(bytes + sizeof length);
    std::memcpy(exchange_out_.data(), values.data(), bytes);
    std::memcpy(exchange_out_.data() + bytes, &length, sizeof length);
    const int64_t unset = -1;
    std::memcpy(exchange_in_.data() + bytes, &unset, sizeof unset);
    guarded(what, [&] {
      auto& pair = pair_context_->getPair(1 - rank_);
      // A message's slot is its sender's rank + 1: the receiver's buffer for it.
      auto in = pair->createRecvBuffer(2 - rank_, exchange_in_.data(), exchange_in_.size());
      auto out = pair->createSendBuffer(rank_ + 1, exchange_out_.data(), exchange_out_.size());
      const auto send = [&] {
        out->send();
        out->waitSend();
      };
      if (rank_ == 0) send();
      in->waitRecv();
      if (rank_ == 1) send();
      int64_t theirs = 0;
      std::memcpy(&theirs, exchange_in_.data() + bytes, sizeof theirs);
      if (theirs != length)
        throw std::runtime_error("this rank exchanges " + std::to_string(length) + " values, the other " +
                                 (theirs < 0 ? std::string("fewer") : std::to_string(theirs)));
    });
    return reinterpret_cast<const T*>(exchange_in_.data());
  }

  // Gloo aborts the process when a rank's part of an all-gather is longer than the others expect
  // (an exchange between two ranks carries its length instead), so the first time a
  // collective, named by `what`, has a length, the ranks check in the store that theirs agree:
  // lengths that differ (a bug) time out as a located error on every rank.
  void agree_on_length(int64_t n, const char* what) {
    const std::string prefix = std::string("rarl/length/") + what + "/" + std::to_string(n) + "/";
    if (!agreed_.insert(prefix).second) return;
    guarded(what, [&] {
      store_->set(prefix + std::to_string(rank_), std::vector<uint8_t>{1});
      std::vector<std::string> keys;
      for (int r = 0; r < world_; ++r) keys.push_back(prefix + std::to_string(r));
      try {
        store_->wait(keys, timeout_);
      } catch (const std::exception&) {
        throw std::runtime_error("no other rank has this collective " + std::to_string(n) + " values long");
      }
    });
  }

  void broadcast_blob(void* data, int64_t n, at::ScalarType type, const char* what) {
    std::vector<at::Tensor> t{at::from_blob(data, {n}, at::TensorOptions().dtype(type))};
    guarded(what, [&] { group_->broadcast(t)->wait(timeout_); });
  }

  // Every second, this rank's count in the store: wait_for_all tells a slow rank from a dead one.
  void beat() {
    const std::string key = "rarl/alive/" + std::to_string(rank_);
    std::unique_lock lock(beating_);
    while (!stopping_) {
      try {
        store_->add(key, 1);
      } catch (const std::exception&) {
        return;  // rank 0's store is gone: the next collective says so
      }
      stop_.wait_for(lock, std::chrono::seconds(1));
    }
  }

  int rank_, world_;
  double seconds_ = 0;
  int64_t generation_ = 0;  // of wait_for_all
  std::vector<unsigned char> scratch_;  // where reduce() gathers the ranks' values (more than two)
  std::vector<unsigned char> exchange_out_, exchange_in_;  // exchange()'s messages, their lengths at the end
  std::shared_ptr<gloo::rendezvous::Context> pair_context_;  // two ranks: the pair exchange() uses
  std::set<std::string> agreed_;        // the all-gathers' lengths the ranks agreed on
  c10::intrusive_ptr<c10d::TCPStore> store_;
  std::thread heartbeat_;
  std::mutex beating_;
  std::condition_variable stop_;
  bool stopping_ = false;
  std::chrono::milliseconds timeout_;
  c10::intrusive_ptr<c10d::ProcessGroupGloo> group_;
};

}  // namespace
}  // namespace rarl

// The plugin's entry point for join_ranks (learner_plugin.cpp).
extern "C" __attribute__((visibility("default"))) rarl::Collective* rarl_join_torch_ranks(const rarl::Rendezvous* r) {
  return new rarl::GlooRanks(*r);
}
