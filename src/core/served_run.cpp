#include "core/served_run.hpp"

namespace rarl {

void DecisionBatch::start(size_t states, size_t obs_size, size_t num_actions) {
  obs_size_ = obs_size, num_actions_ = num_actions, rows_ = 0;
  if (observations_.size() < states * obs_size) observations_.resize(states * obs_size);
  if (masks_.size() < states * num_actions) masks_.resize(states * num_actions);
  if (actions_.size() < states) actions_.resize(states), values_.resize(states);
  why_.clear();
}

Json DecisionBatch::decide(const ServedRun& run, Policy& robot) {
  if (rows_ > 0)
    robot.act({observations_.data(), rows_ * obs_size_}, {masks_.data(), rows_ * num_actions_}, static_cast<int>(rows_),
              /*greedy=*/true, {actions_.data(), rows_}, {}, {values_.data(), rows_});
  Json out = Json::array();
  size_t k = 0;
  for (const char* why : why_) {
    if (why) out.push_back({{"action", nullptr}, {"why", why}});
    else out.push_back({{"action", run.action_name(actions_[k])}, {"value", values_[k]}}), ++k;
  }
  return out;
}

Json decision_json(const ServedRun& run, Policy& robot, std::span<const float> observation, std::span<const uint8_t> mask) {
  const Policy::Decision d = robot.decide(observation, mask);
  Json probs = Json::object();
  for (size_t a = 0; a < d.probabilities.size(); ++a)
    if (mask.empty() || mask[a]) probs[run.action_name(static_cast<int32_t>(a))] = d.probabilities[a];
  return {{"action", run.action_name(d.action)}, {"probabilities", probs}, {"value", d.value}};
}

}  // namespace rarl
