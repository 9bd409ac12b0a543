#include "serve/served_policy.hpp"

#include "rl/trainer.hpp"
#include "serve/state_json.hpp"

namespace rarl {

namespace fs = std::filesystem;

ServedPolicy::ServedPolicy(const fs::path& dir, int64_t max_states) {
  kind_ = run_files::task_kind(dir);
  name_ = (dir.filename().empty() ? dir.parent_path().filename() : dir.filename()).string();
  if (kind_ == TaskKind::grid) {
    grid_ = std::make_unique<TrainedRun>(load_run(dir));
    replay_ = std::make_unique<Game>(grid_->task, Mode::multi);
    return;
  }
  assembly_ = std::make_unique<AssemblyRun>(load_assembly_run(dir));
  layout_ = std::make_shared<const AssemblyLayout>(assembly_->task);
  status_.resize(layout_->n);
  missing_.resize(layout_->n);
  if (max_states <= 0) {
    no_bound_ = "bounds are off (--max-states 0)";
    return;
  }
  policy_ = learned_policy(*assembly_->robot);
  SolveRequest request;
  request.objective = Objective::worst_case;
  request.budget = assembly_->task.human;
  request.policy = &policy_;
  request.max_states = max_states;
  worst_ = std::make_unique<ExactSolver>(assembly_->task, request);
  from_start_ = worst_->solve();
  if (!from_start_.exact) no_bound_ = from_start_.why_not;
}

ServedPolicy::~ServedPolicy() = default;

Json ServedPolicy::describe() const {
  const bool human = grid_ ? grid_->human != nullptr : assembly_->human != nullptr;
  Json j = {{"name", name_},
            {"kind", name_of(kind_)},
            {"task", grid_ ? grid_->task.name : assembly_->task.name},
            {"agents", human ? Json::array({"robot", "human"}) : Json::array({"robot"})}};
  if (assembly_) {
    Json worst = {{"makespan", nullptr}};
    if (!no_bound_.empty()) worst["why"] = no_bound_;
    else if (from_start_.value == kUnbounded) worst["why"] = "a human within the budgets can keep this robot from ever finishing";
    else worst["makespan"] = from_start_.value;
    if (worst_) worst["states"] = from_start_.states;
    j["worst_case"] = worst;
  }
  return j;
}

std::string ServedPolicy::action_name(int32_t action) const {
  if (grid_) return std::string(1, letter_of(static_cast<Action>(action)));
  return token_of(action_at(action, layout_->n), assembly_->task);
}

Json ServedPolicy::bound(const AssemblyGame& game) {
  if (!no_bound_.empty()) return {{"time_to_go", nullptr}, {"why", no_bound_}};
  int v = 0;
  try {
    v = worst_->value_of(game);
  } catch (const std::runtime_error& e) {
    return {{"time_to_go", nullptr}, {"why", e.what()}};
  }
  if (v == kUnbounded)
    return {{"time_to_go", nullptr}, {"why", "a human within the budgets left can keep this robot from ever finishing"}};
  return {{"time_to_go", v}, {"finish_by", game.state().t + v}};
}

Json ServedPolicy::decide(const Json& states) {
  if (!states.is_array()) throw Refused{400, "states: expected an array of states"};
  const size_t n = states.size();
  const int obs_size = grid_ ? replay_->layout().obs_size : layout_->obs_size;
  const int num_actions = grid_ ? kNumActions : layout_->num_actions;
  if (observations_.size() < n * obs_size) observations_.resize(n * obs_size);
  if (assembly_ && masks_.size() < n * num_actions) masks_.resize(n * num_actions);
  if (actions_.size() < n) actions_.resize(n), values_.resize(n);

  // Each state observed into the next free slot of the batch; the others say why not.
  why_.assign(n, nullptr);
  const JsonPath all{nullptr, "states"};
  int batch = 0;
  for (size_t i = 0; i < n; ++i) {
    const JsonPath where = all[i];
    float* obs = observations_.data() + static_cast<size_t>(batch) * obs_size;
    if (grid_) {
      replay_grid_state(states[i], *replay_, where);
      if (!replay_->acts(Agent::robot)) {
        why_[i] = replay_->over() ? "the episode is over" : "the robot is done";
        continue;
      }
      const auto seen = replay_->observation(Agent::robot);
      std::copy(seen.begin(), seen.end(), obs);
    } else {
      AssemblyEpisode ep;
      const AssemblyBuffers b{status_.data(), missing_.data(), {obs, nullptr},
                              {masks_.data() + static_cast<size_t>(batch) * num_actions, nullptr}};
      read_assembly_state(states[i], *layout_, ep, b, where);
      if (ep.over()) {
        why_[i] = "the episode is over";
        continue;
      }
      if (!ep.decides(Agent::robot)) {
        why_[i] = "the robot does not decide now (busy, or the human's turn)";
        continue;
      }
    }
    ++batch;
  }

  Learner& robot = grid_ ? *grid_->robot : *assembly_->robot;
  if (batch > 0)
    robot.act({observations_.data(), static_cast<size_t>(batch) * obs_size},
              assembly_ ? std::span<const uint8_t>(masks_.data(), static_cast<size_t>(batch) * num_actions) : std::span<const uint8_t>{},
              batch, /*greedy=*/true, {actions_.data(), static_cast<size_t>(batch)}, {}, {values_.data(), static_cast<size_t>(batch)});
  Json out = Json::array();
  int k = 0;
  for (size_t i = 0; i < n; ++i) {
    if (why_[i]) {
      out.push_back({{"action", nullptr}, {"why", why_[i]}});
      continue;
    }
    out.push_back({{"action", action_name(actions_[k])}, {"value", values_[k]}});
    ++k;
  }
  return out;
}

}  // namespace rarl
