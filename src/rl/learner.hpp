#pragma once
// A PPO actor-critic learner for one agent (paper section 3.3): a Policy that also learns. The
// network and its maths are libtorch's, compiled in torch_learner.cpp alone into a plugin
// (librarl_torch.so) that make_learner loads on first use, so that the commands that never
// learn or decide start without libtorch (it takes most of a second to load).
#include <memory>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "core/observation_shape.hpp"
#include "core/policy.hpp"
#include "core/train_config.hpp"
#include "rl/collective.hpp"
#include "rl/rollout_buffer.hpp"

namespace rarl {

struct UpdateStats {
  double policy_loss = 0, value_loss = 0, entropy = 0, approx_kl = 0, clip_fraction = 0;
  double explained_variance = 0;
  double imitation = 0;         // the teacher's cross-entropy, where the buffer has its labels
  double expert_agreement = -1;  // share of labelled steps whose sampled action was the teacher's; -1: none
  bool finite = true;  // false when a loss was NaN or infinite: the update was not applied
};

// Masks as in Policy: log-probabilities and entropy are those of the masked distribution.
class Learner : public Policy {
 public:
  // The critic's value of n observations.
  virtual void value(std::span<const float> observations, int n, std::span<float> values) = 0;
  // Adds n observations to the running statistics that normalise the network's input.
  virtual void observe(std::span<const float> observations, int n) = 0;
  // The policy's action probabilities for one observation (masked when a mask is given).
  virtual std::vector<float> probabilities(std::span<const float> observation, std::span<const uint8_t> mask = {}) = 0;

  // K epochs of shuffled minibatches over the buffer (advantages already computed): the value
  // loss over its valid steps, the policy loss over the steps at which the agent decided, and
  // with `teach` > 0 that weight times the cross-entropy to buffer.expert where it is set.
  virtual UpdateStats update(const RolloutBuffer& buffer, double learning_rate, double teach = 0) = 0;

  // From now on one of the ranks of a data-parallel run (rl/collective.hpp): takes rank 0's whole
  // state (parameters, optimiser, input statistics) and samples from a stream of its own (the
  // seed, the rank and `stream`); then observe() pools the input statistics of every rank at the
  // next update(), which takes the same number of minibatch steps on every rank with gradients
  // averaged over them, and checks after each update that every rank holds the same parameters
  // bit for bit (std::logic_error if not).
  virtual void join(Collective& ranks, uint64_t stream) = 0;

  // Parameters, optimiser state and the sampling generator, as bytes; load() throws
  // std::runtime_error on data that does not fit this learner.
  virtual std::string save() const = 0;
  virtual void load(std::string_view bytes) = 0;
};

// A new learner for `config`'s network on observations of `shape`. Throws std::runtime_error
// when the plugin cannot be loaded (it is built next to the programs: a broken build).
std::unique_ptr<Learner> make_learner(const TrainConfig& config, ObservationShape shape, int num_actions);

}  // namespace rarl
