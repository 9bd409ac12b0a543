// make_learner: libtorch, inside the plugin librarl_torch.so, is loaded the first time a learner
// is made. The plugin is looked for beside the program or module that asks (an installed Python
// module keeps it there), in the build's lib/ folder (RARL_PLUGIN_DIR), then by the system's
// library search. The paths are spelled out rather than left to the run path: a sanitizer's
// dlopen does not search the run path of its caller.
#include "rl/learner.hpp"
#include "util/shared_library.hpp"

extern "C" {
using MakeTorchLearner = rarl::Learner*(const rarl::TrainConfig*, const rarl::ObservationShape*, int);
}

namespace rarl {

std::unique_ptr<Learner> make_learner(const TrainConfig& config, ObservationShape shape, int num_actions) {
  static constexpr const char* kPlugin = "librarl_torch.so";
  static SharedLibrary plugin({folder_of(reinterpret_cast<const void*>(&make_learner)) + "/" + kPlugin,
                               std::string(RARL_PLUGIN_DIR) + "/" + kPlugin, kPlugin});
  static MakeTorchLearner* const make = plugin.function<MakeTorchLearner>("rarl_make_torch_learner");
  return std::unique_ptr<Learner>(make(&config, &shape, num_actions));
}

}  // namespace rarl
