#include "core/served_run.hpp"

namespace rarl {

Json decision_json(const ServedRun& run, Policy& robot, std::span<const float> observation, std::span<const uint8_t> mask) {
  const Policy::Decision d = robot.decide(observation, mask);
  Json probs = Json::object();
  for (size_t a = 0; a < d.probabilities.size(); ++a)
    if (mask.empty() || mask[a]) probs[run.action_name(static_cast<int32_t>(a))] = d.probabilities[a];
  return {{"action", run.action_name(d.action)}, {"probabilities", probs}, {"value", d.value}};
}

}  // namespace rarl
