#include "kinds/assembly/assembly_environment.hpp"

#include <limits>
#include <stdexcept>
#include <vector>

#include <fmt/format.h>

#include "kinds/assembly/assembly_game.hpp"
#include "kinds/assembly/assembly_humans.hpp"
#include "util/random.hpp"

namespace rarl {

ObservationSpec assembly_observation_spec(const AssemblyTask& task) {
  return {{assembly_observation_size(task.size())}, 0.0f, std::numeric_limits<float>::infinity(), true};
}

std::string assembly_text(const AssemblyGame& game) {
  const AssemblyEpisode& ep = game.state();
  const AssemblyTask& t = game.task();
  std::string out = fmt::format("t = {}{}; mistakes left {}, delay left {}\n", ep.t, game.over() ? " (over)" : "",
                                ep.mistakes_left, ep.delay_left);
  for (OpIndex x = 0; x < t.size(); ++x) {
    std::string who;
    for (Agent a : kAgents)
      if (ep.agent[index_of(a)].op == x) who = fmt::format("  <- {} ({})", name_of(a), name_of(ep.agent[index_of(a)].work));
    out += fmt::format("  {:<16} {}{}\n", t.op(x).id, name_of(game.status(x)), who);
  }
  return out;
}

namespace {

class AssemblyEnvironment final : public Environment {
 public:
  // `human`: the script that plays the human (null: the human is an agent of its own).
  AssemblyEnvironment(const AssemblyTask& task, std::unique_ptr<ScriptedHuman> human) : game_(task), human_(std::move(human)) {
    possible_.push_back(Agent::robot);
    if (!human_) possible_.push_back(Agent::human);
    spec_ = assembly_observation_spec(task);
    reset(1);
  }

  std::span<const Agent> possible_agents() const override { return possible_; }
  std::span<const Agent> agents() const override { return game_.over() ? std::span<const Agent>{} : std::span<const Agent>(possible_); }
  const ObservationSpec& observation_spec() const override { return spec_; }
  int num_actions() const override { return game_.layout().num_actions; }
  bool draws_pictures() const override { return false; }

  void reset(uint64_t seed) override {
    rng_ = SplitMix64(seed);
    game_.reset();
    advance();
    reward_[0] = reward_[1] = 0;
  }

  void step(std::span<const int32_t> actions) override {
    AssemblyAction act[kNumAgents];
    for (Agent a : possible_) {
      if (!game_.decides(a)) continue;  // its action is ignored, as its mask says
      act[index_of(a)] = action_at(actions[index_of(a)], game_.layout().n);
      std::string why = game_.explain(a, act[index_of(a)]);
      if (why.empty() && a == Agent::robot && robot_stalls(game_.layout(), game_.state(), game_.view(), act[0]))
        why = fmt::format("'{}' would stall: the human can only wait, so it changes nothing but the clock (the shield, README "
                          "\"A robot that never stalls\")", token_of(act[0], game_.task()));
      if (!why.empty()) {
        const std::string who = human_ ? "action" : fmt::format("actions['{}']", name_of(a));
        throw std::invalid_argument(fmt::format("{}: {} is masked out: {}", who, actions[index_of(a)], why));
      }
    }
    if (human_ && game_.decides(Agent::human))
      act[1] = human_->act({game_.layout(), game_.state(), game_.view(), game_.mask(Agent::human), act[0]}, rng_);
    const AssemblyStepOutcome& o = game_.step(act[0], act[1]);
    for (int a = 0; a < kNumAgents; ++a) reward_[a] = o.reward[a];
    advance();
  }

  bool decides(Agent a) const override { return game_.decides(a); }
  std::span<const float> observation(Agent a) const override { return game_.observation(a); }
  std::span<const uint8_t> mask(Agent a) const override { return game_.mask(a); }
  double reward(Agent a) const override { return reward_[index_of(a)]; }
  bool terminated(Agent) const override { return game_.state().terminated; }
  bool truncated(Agent) const override { return game_.state().truncated; }
  void info(Agent a, std::vector<InfoEntry>& out) const override {
    if (!human_) out.push_back({"deciding", decides(a)});
    out.push_back({"t", static_cast<int64_t>(game_.state().t)});
  }

  std::span<const float> state() const override { return game_.observation(Agent::robot); }
  std::string text() const override { return assembly_text(game_); }
  Picture picture() const override { throw std::logic_error("an assembly environment draws no pictures"); }

 private:
  // With a scripted human: its steps until the robot decides or the episode ends, their
  // rewards added to the step's.
  void advance() {
    if (!human_) return;
    while (!game_.over() && !game_.decides(Agent::robot)) {
      const AssemblyAction h = human_->act({game_.layout(), game_.state(), game_.view(), game_.mask(Agent::human), {}}, rng_);
      const AssemblyStepOutcome& o = game_.step({}, h);
      for (int a = 0; a < kNumAgents; ++a) reward_[a] += o.reward[a];
    }
  }

  AssemblyGame game_;
  std::unique_ptr<ScriptedHuman> human_;
  std::vector<Agent> possible_;
  ObservationSpec spec_;
  SplitMix64 rng_{1};
  double reward_[kNumAgents] = {0, 0};
};

}  // namespace

std::unique_ptr<Environment> make_assembly_environment(const AssemblyTask& task, const PlaySettings& s) {
  if (s.alone && *s.alone != Agent::robot)
    throw std::invalid_argument("agent: on an assembly the learning agent is the robot (the human is scripted: human=...)");
  if (!s.alone && s.mode != "multi")
    throw std::invalid_argument("mode: an assembly has both agents; for the robot alone use rarl.env(task)");
  std::unique_ptr<ScriptedHuman> human;
  if (s.alone) human = make_scripted_human(s.human.empty() ? "cooperative" : s.human, task);
  return std::make_unique<AssemblyEnvironment>(task, std::move(human));
}

}  // namespace rarl
