#pragma once
// One game for programs that drive it a step at a time: the Python environments (PettingZoo's
// parallel API, Gymnasium's API) are written once over this, whatever the kind. Each step every
// live agent gives an action; what it observes, earns and whether its part ended are read after.
#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <variant>
#include <vector>

#include "core/agents.hpp"

namespace rarl {

// One observation: its shape ([channels, rows, cols] or [n]), the bounds of every entry, and
// whether it comes with an action mask (then programs see {"observation", "action_mask"}).
struct ObservationSpec {
  std::vector<int> shape;
  float low = 0, high = 1;
  bool masked = false;
};

// Which game to make (the kinds say which settings they take, and refuse the others):
//   mode   the grid: "multi" (both agents), "single" (the robot alone) or "single-human"
//   human  an assembly: a scripted human that plays inside the game, leaving the robot alone
//   alone  a Gymnasium environment of this one agent (the others absent or scripted)
//   exploring_starts  a batch of the grid: the share of episodes begun on a random open cell,
//          as the trainer's aid (train.exploring_starts); 0: every episode from the start
struct PlaySettings {
  std::string mode = "multi";
  std::string human;
  std::optional<Agent> alone;
  double exploring_starts = 0;
};

// A value of an agent's `info` dictionary.
using InfoValue = std::variant<bool, int64_t, double, std::vector<std::string>>;
struct InfoEntry {
  const char* key;
  InfoValue value;
};

// An RGB picture, [height][width][3].
struct Picture {
  int width = 0, height = 0;
  std::vector<uint8_t> rgb;
};

class Environment {
 public:
  virtual ~Environment() = default;

  virtual std::span<const Agent> possible_agents() const = 0;
  // The live agents: each gives an action in the next step. Empty once the episode is over.
  virtual std::span<const Agent> agents() const = 0;
  virtual const ObservationSpec& observation_spec() const = 0;
  virtual int num_actions() const = 0;
  virtual bool draws_pictures() const = 0;  // picture() works

  // `seed` feeds whatever plays by chance inside the game (a scripted human).
  virtual void reset(uint64_t seed) = 0;
  // actions[index_of(a)] for each live agent a; an action the rules refuse of an agent that
  // decides is an std::invalid_argument saying why, and changes nothing.
  virtual void step(std::span<const int32_t> actions) = 0;

  // A live agent that does not decide this step (busy, or the other's turn) has its action
  // ignored, whatever it is; its mask then allows wait alone.
  virtual bool decides(Agent a) const = 0;
  virtual std::span<const float> observation(Agent a) const = 0;
  virtual std::span<const uint8_t> mask(Agent a) const = 0;  // masked observations only
  // Of the last step, for the agents that were live in it:
  virtual double reward(Agent a) const = 0;
  virtual bool terminated(Agent a) const = 0;
  virtual bool truncated(Agent a) const = 0;
  virtual void info(Agent a, std::vector<InfoEntry>& out) const = 0;

  virtual std::span<const float> state() const = 0;  // the global state
  virtual std::string text() const = 0;               // the game as text
  virtual Picture picture() const = 0;                // throws std::logic_error unless draws_pictures()
};

}  // namespace rarl
