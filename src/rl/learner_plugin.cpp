// make_learner: libtorch, inside librarl_torch.so, is loaded the first time a learner is made.
#include <dlfcn.h>

#include <mutex>
#include <stdexcept>
#include <string>

#include "rl/learner.hpp"

extern "C" {
using MakeTorchLearner = rarl::Learner* (*)(const rarl::TrainConfig*, const rarl::ObservationShape*, int);
}

namespace rarl {
namespace {

// The plugin is found by the library search of the program (or module) that asks: its RUNPATH
// names the build folder, and an installed module looks beside itself ($ORIGIN).
MakeTorchLearner load_plugin() {
  void* plugin = dlopen("librarl_torch.so", RTLD_NOW | RTLD_LOCAL);
  if (!plugin) throw std::runtime_error(std::string("cannot load the learner (librarl_torch.so): ") + dlerror());
  auto make = reinterpret_cast<MakeTorchLearner>(dlsym(plugin, "rarl_make_torch_learner"));
  if (!make) throw std::runtime_error("librarl_torch.so has no rarl_make_torch_learner: a mismatched build");
  return make;
}

}  // namespace

std::unique_ptr<Learner> make_learner(const TrainConfig& config, ObservationShape shape, int num_actions) {
  static std::once_flag once;
  static MakeTorchLearner make = nullptr;
  std::call_once(once, [] { make = load_plugin(); });
  return std::unique_ptr<Learner>(make(&config, &shape, num_actions));
}

}  // namespace rarl
