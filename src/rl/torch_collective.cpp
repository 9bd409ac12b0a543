// The ranks of a data-parallel run over PyTorch's c10d: a TCPStore at MASTER_ADDR:MASTER_PORT
// (served by rank 0) for the rendezvous, then ProcessGroupGloo for the reductions. In the
// learner plugin with the rest of libtorch (rl/collective.hpp).
#include <torch/csrc/distributed/c10d/ProcessGroupGloo.hpp>
#include <torch/csrc/distributed/c10d/TCPStore.hpp>

#include <chrono>
#include <cstdlib>
#include <functional>
#include <string>
#include <vector>

#include "rl/collective.hpp"

namespace rarl {
namespace {

bool is_loopback(const std::string& host) {
  return host == "localhost" || host.rfind("127.", 0) == 0 || host == "::1";
}

class GlooRanks final : public Collective {
 public:
  explicit GlooRanks(const Rendezvous& r) : rank_(r.rank), world_(r.world_size) {
    timeout_ = std::chrono::milliseconds(static_cast<int64_t>(r.timeout_seconds * 1000));
    guarded("joining the other ranks", [&] {
      c10d::TCPStoreOptions o;
      o.port = static_cast<uint16_t>(r.master_port);
      o.isServer = r.rank == 0;
      o.numWorkers = static_cast<size_t>(r.world_size);
      o.waitWorkers = true;
      o.timeout = timeout_;
      auto store = c10::make_intrusive<c10d::TCPStore>(r.master_addr, o);
      auto options = c10d::ProcessGroupGloo::Options::create(timeout_);
      // As torch.distributed picks the address others reach this rank at: GLOO_SOCKET_IFNAME's
      // interface, loopback when rank 0 is on this machine's loopback, else the host name's.
      if (const char* interface = std::getenv("GLOO_SOCKET_IFNAME"); interface && *interface)
        options->devices.push_back(c10d::ProcessGroupGloo::createDeviceForInterface(interface));
      else if (is_loopback(r.master_addr))
        options->devices.push_back(c10d::ProcessGroupGloo::createDeviceForHostname("127.0.0.1"));
      else
        options->devices.push_back(c10d::ProcessGroupGloo::createDefaultDevice());
      group_ = c10::make_intrusive<c10d::ProcessGroupGloo>(store, r.rank, r.world_size, options);
    });
  }

  int rank() const override { return rank_; }
  double seconds() const override { return seconds_; }
  int world_size() const override { return world_; }

  void sum(std::span<float> values, const char* what) override { reduce(values.data(), values.size(), at::kFloat, c10d::ReduceOp::SUM, what); }
  void sum(std::span<double> values, const char* what) override { reduce(values.data(), values.size(), at::kDouble, c10d::ReduceOp::SUM, what); }
  void max(std::span<int64_t> values, const char* what) override { reduce(values.data(), values.size(), at::kLong, c10d::ReduceOp::MAX, what); }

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

  void reduce(void* data, size_t n, at::ScalarType type, c10d::ReduceOp op, const char* what) {
    if (n == 0) return;
    std::vector<at::Tensor> t{at::from_blob(data, {static_cast<int64_t>(n)}, at::TensorOptions().dtype(type))};
    c10d::AllreduceOptions options;
    options.reduceOp = op;
    guarded(what, [&] { group_->allreduce(t, options)->wait(timeout_); });
  }

  void broadcast_blob(void* data, int64_t n, at::ScalarType type, const char* what) {
    std::vector<at::Tensor> t{at::from_blob(data, {n}, at::TensorOptions().dtype(type))};
    guarded(what, [&] { group_->broadcast(t)->wait(timeout_); });
  }

  int rank_, world_;
  double seconds_ = 0;
  std::chrono::milliseconds timeout_;
  c10::intrusive_ptr<c10d::ProcessGroupGloo> group_;
};

}  // namespace
}  // namespace rarl

// The plugin's entry point for join_ranks (learner_plugin.cpp).
extern "C" __attribute__((visibility("default"))) rarl::Collective* rarl_join_torch_ranks(const rarl::Rendezvous* r) {
  return new rarl::GlooRanks(*r);
}
