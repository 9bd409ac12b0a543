#pragma once
// One iteration's experience of one agent over N games and T steps, as flat [step][game]
// arrays, and the GAE(lambda) advantages computed from it. No torch here: the learner views
// these arrays as tensors without copying.
#include <cstdint>
#include <span>
#include <vector>

namespace rarl {

struct RolloutBuffer {
  RolloutBuffer(int steps, int games, int obs_size, int num_actions);

  int steps, games, obs_size, num_actions;
  std::vector<float> observations;  // [step][game][obs]
  std::vector<uint8_t> masks;       // [step][game][action]: 1 = legal when the action was chosen
  std::vector<int64_t> actions;     // [step][game]
  std::vector<float> log_probs, values, rewards;
  std::vector<uint8_t> terminated, truncated;  // for this agent: its episode ended here
  std::vector<uint8_t> valid;    // the agent's episode was live at this step (a done agent waits: no sample)
  std::vector<uint8_t> decided;  // it chose its action here (else the action was ignored: no policy sample)
  std::vector<int32_t> expert;   // the teacher's action here, -1: none (train.teach)
  std::vector<float> final_values;  // V(final observation) where truncated, else unused
  std::vector<float> last_values;   // [game]: V(observation after the last step)
  std::vector<float> advantages, returns;

  size_t at(int step, int game) const { return static_cast<size_t>(step) * games + game; }
};

// GAE(lambda) over the buffer (Schulman et al. 2016), into advantages and returns. The value
// after step t is 0 when the episode terminated there, V(final observation) when it was
// truncated (a time limit is not the end of the task), else V of the next step's observation;
// the advantage chain does not cross an episode boundary. Steps that are not valid get 0 and
// cut the chain (they only follow an agent's own ending).
void compute_gae(RolloutBuffer& b, double gamma, double lambda);

}  // namespace rarl
