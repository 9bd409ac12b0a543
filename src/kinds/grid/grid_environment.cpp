#include "kinds/grid/grid_environment.hpp"

#include <vector>

#include <fmt/format.h>

#include "kinds/grid/grid_game.hpp"
#include "kinds/grid/grid_pictures.hpp"

namespace rarl {

ObservationSpec grid_observation_spec(const GridTask& task) { return {{kNumChannels, task.rows, task.cols}, 0.0f, 1.0f, false}; }

namespace {

GridMode mode_of(const PlaySettings& s) {
  if (s.alone) return *s.alone == Agent::robot ? GridMode::single : GridMode::single_human;
  return grid_mode_of(s.mode);
}

class GridEnvironment final : public Environment {
 public:
  GridEnvironment(const GridTask& task, GridMode mode) : game_(task, mode), possible_(game_.layout().agents()), spec_(grid_observation_spec(task)) {
    restart();
  }

  std::span<const Agent> possible_agents() const override { return possible_; }
  std::span<const Agent> agents() const override { return live_; }
  const ObservationSpec& observation_spec() const override { return spec_; }
  int num_actions() const override { return kGridActions; }
  bool draws_pictures() const override { return true; }

  void reset(uint64_t) override { restart(); }  // the rules are deterministic

  void step(std::span<const int32_t> actions) override {
    const auto action = [&](Agent a) { return game_.acts(a) ? static_cast<GridAction>(actions[index_of(a)]) : GridAction::wait; };
    last_ = game_.step(action(Agent::robot), action(Agent::human));
    stepped_ = true;
    frame_.step = game_.state().time_step;
    for (Agent a : live_) {
      const GridRecord& r = last_.agent[index_of(a)];
      if (r.to >= 0 && r.to != path_of(a).back()) path_of(a).push_back(r.to);
      if (game_.state().agent[index_of(a)].done) (a == Agent::robot ? frame_.robot_on_grid : frame_.human_on_grid) = false;
    }
    update_live();
  }

  bool decides(Agent a) const override { return game_.acts(a); }
  std::span<const float> observation(Agent a) const override { return game_.observation(a); }
  std::span<const uint8_t> mask(Agent) const override { return {}; }
  double reward(Agent a) const override { return last_.agent[index_of(a)].reward; }
  bool terminated(Agent a) const override { return last_.terminated || game_.state().agent[index_of(a)].done; }
  bool truncated(Agent) const override { return last_.truncated; }
  // After a step: the events of the agent's move and its shaped reward; nothing after a reset.
  void info(Agent a, std::vector<InfoEntry>& out) const override {
    if (!stepped_) return;
    const GridRecord& r = last_.agent[index_of(a)];
    out.push_back({"events", event_names(r)});
    out.push_back({"shaped_reward", r.shaped_reward});
  }

  // The global state: the first agent's image, which shows both agents' paths (or the one agent's).
  std::span<const float> state() const override { return game_.observation(possible_.front()); }

  std::string text() const override {
    const GridLayout& L = game_.layout();
    std::string out;
    for (int r = 0; r < L.rows; ++r) {
      for (int c = 0; c < L.cols; ++c) {
        const int cell = r * L.cols + c;
        if (game_.cell(Agent::robot) == cell) out += "   R";
        else if (game_.cell(Agent::human) == cell) out += "   H";
        else if (L.task.state_at(cell) == 0) out += "   #";
        else out += fmt::format("{:>4}", L.task.state_at(cell));
      }
      out += "\n";
    }
    return out + fmt::format("step {}{}\n", game_.state().time_step, game_.over() ? " (over)" : "");
  }

  Picture picture() const override {
    const GridLayout& L = game_.layout();
    return {L.cols * kCellPixels, L.rows * kCellPixels, frame_rgb(L.task, frame_)};
  }

 private:
  std::vector<int>& path_of(Agent a) { return a == Agent::robot ? frame_.robot_path : frame_.human_path; }
  void update_live() {
    live_.clear();
    for (Agent a : possible_)
      if (game_.acts(a)) live_.push_back(a);
  }
  void restart() {
    game_.reset();
    stepped_ = false;
    frame_ = GridFrame{};
    for (Agent a : possible_) path_of(a).push_back(game_.cell(a));
    frame_.robot_on_grid = game_.layout().is_present(Agent::robot);
    frame_.human_on_grid = game_.layout().is_present(Agent::human);
    update_live();
  }

  GridGame game_;
  std::vector<Agent> possible_, live_;
  ObservationSpec spec_;
  GridStepOutcome last_;
  bool stepped_ = false;
  GridFrame frame_;  // each agent's path so far, for pictures
};

}  // namespace

std::unique_ptr<Environment> make_grid_environment(const GridTask& task, const PlaySettings& settings) {
  return std::make_unique<GridEnvironment>(task, mode_of(settings));
}

}  // namespace rarl
