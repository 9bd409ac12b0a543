// make_learner and join_ranks: libtorch, inside the plugin librarl_torch.so, is loaded the first
// time a learner is made or ranks are joined. The plugin is looked for beside the program or
// module that asks (an installed Python module keeps it there), in the build's lib/ folder
// (RARL_PLUGIN_DIR), then by the system's library search. The paths are spelled out rather than
// left to the run path: a sanitizer's dlopen does not search the run path of its caller.
#include "rl/collective.hpp"
#include "rl/learner.hpp"
#include "util/input_error.hpp"
#include "util/shared_library.hpp"

extern "C" {
using MakeTorchLearner = rarl::Learner*(const rarl::TrainConfig*, const rarl::ObservationShape*, int);
using JoinTorchRanks = rarl::Collective*(const rarl::Rendezvous*);
}

namespace rarl {

static SharedLibrary& plugin() {
  static constexpr const char* kPlugin = "librarl_torch.so";
  static SharedLibrary library({folder_of(reinterpret_cast<const void*>(&plugin)) + "/" + kPlugin,
                                std::string(RARL_PLUGIN_DIR) + "/" + kPlugin, kPlugin});
  return library;
}

std::unique_ptr<Learner> make_learner(const TrainConfig& config, ObservationShape shape, int num_actions) {
  static MakeTorchLearner* const make = plugin().function<MakeTorchLearner>("rarl_make_torch_learner");
  return std::unique_ptr<Learner>(make(&config, &shape, num_actions));
}

std::unique_ptr<Collective> join_ranks(const Rendezvous& r) {
  static JoinTorchRanks* const join = plugin().function<JoinTorchRanks>("rarl_join_torch_ranks");
  try {
    return std::unique_ptr<Collective>(join(&r));
  } catch (const RanksLost& e) {
    // Nothing was trained yet: the settings, or a rank that never started, are to blame.
    throw InputError({"rendezvous at " + r.master_addr + ":" + std::to_string(r.master_port), 0, 0}, e.what(),
                     "every rank started with the same MASTER_ADDR, MASTER_PORT and WORLD_SIZE, rank 0 reachable there");
  }
}

}  // namespace rarl
