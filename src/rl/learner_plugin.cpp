// make_learner: libtorch, inside the plugin librarl_torch.so, is loaded the first time a learner
// is made. The plugin is found through the run path of the program (or module) that asks: the
// build folder's lib/ while built, $ORIGIN once the Python module is installed.
#include "rl/learner.hpp"
#include "util/shared_library.hpp"

extern "C" {
using MakeTorchLearner = rarl::Learner*(const rarl::TrainConfig*, const rarl::ObservationShape*, int);
}

namespace rarl {

std::unique_ptr<Learner> make_learner(const TrainConfig& config, ObservationShape shape, int num_actions) {
  static SharedLibrary plugin("librarl_torch.so");
  static MakeTorchLearner* const make = plugin.function<MakeTorchLearner>("rarl_make_torch_learner");
  return std::unique_ptr<Learner>(make(&config, &shape, num_actions));
}

}  // namespace rarl
