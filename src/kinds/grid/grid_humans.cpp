#include "kinds/grid/grid_humans.hpp"

#include <charconv>
#include <queue>

#include "core/policy.hpp"
#include "kinds/grid/grid_eval.hpp"
#include "util/input_error.hpp"

namespace rarl {

std::vector<int> distances_to(const GridLayout& layout, int target) {
  std::vector<int> d(layout.cells, -1);
  std::queue<int> q;
  d[target] = 0;
  q.push(target);
  while (!q.empty()) {
    const int c = q.front();
    q.pop();
    for (int a = 0; a < kGridMoves; ++a) {
      const int n = layout.move_target[c * kGridMoves + a];  // moves are symmetric
      if (n >= 0 && d[n] < 0) d[n] = d[c] + 1, q.push(n);
    }
  }
  return d;
}

GridAction shortest_path_action(const GridLayout& layout, const std::vector<int>& d, int cell) {
  if (cell < 0 || d[cell] <= 0) return GridAction::wait;
  for (int a = 0; a < kGridMoves; ++a) {
    const int n = layout.move_target[cell * kGridMoves + a];
    if (n >= 0 && d[n] >= 0 && d[n] < d[cell]) return static_cast<GridAction>(a);
  }
  return GridAction::wait;
}

namespace {

GridAction random_action(std::mt19937_64& rng) {
  return static_cast<GridAction>(std::uniform_int_distribution<int>(0, kGridActions - 1)(rng));
}

class RandomHuman : public GridHuman {
 public:
  explicit RandomHuman(uint64_t seed) : GridHuman("random"), rng_(seed) {}
  GridAction act(const GridGame&) override { return random_action(rng_); }

 private:
  std::mt19937_64 rng_;
};

class StubbornHuman : public GridHuman {
 public:
  StubbornHuman() : GridHuman("stubborn") {}
  GridAction act(const GridGame&) override { return GridAction::wait; }
};

class ScriptedHuman : public GridHuman {
 public:
  explicit ScriptedHuman(std::vector<GridAction> script, std::string name) : GridHuman(std::move(name)), script_(std::move(script)) {}
  void reset() override { next_ = 0; }
  GridAction act(const GridGame&) override { return next_ < script_.size() ? script_[next_++] : GridAction::wait; }

 private:
  std::vector<GridAction> script_;
  size_t next_ = 0;
};

// Walks a shortest path to one cell, with probability epsilon of a random action instead.
class PathHuman : public GridHuman {
 public:
  PathHuman(std::string name, std::vector<int> distance, double epsilon, uint64_t seed)
      : GridHuman(std::move(name)), distance_(std::move(distance)), epsilon_(epsilon), rng_(seed) {}
  GridAction act(const GridGame& g) override {
    if (epsilon_ > 0 && std::uniform_real_distribution<double>(0, 1)(rng_) < epsilon_) return random_action(rng_);
    return shortest_path_action(g.layout(), distance_, g.cell(Agent::human));
  }

 private:
  std::vector<int> distance_;
  double epsilon_;
  std::mt19937_64 rng_;
};

// Heads for a wrong product, and changes its mind when the robot blocks it (it tried a move and
// stayed where it was): after `patience` blocks the yielding human gives way and heads for the
// correct product; the turn-back human, at its first block, walks back to where it started and
// from there heads for the correct product.
class DivertedHuman : public GridHuman {
 public:
  DivertedHuman(std::string name, const GridLayout& layout, std::vector<int> wrong, std::vector<int> right, int patience,
                bool back_to_start, int start_cell)
      : GridHuman(std::move(name)),
        wrong_(std::move(wrong)),
        right_(std::move(right)),
        start_(distances_to(layout, start_cell)),
        patience_(patience),
        back_to_start_(back_to_start),
        start_cell_(start_cell) {}
  void reset() override {
    blocks_ = 0;
    phase_ = Phase::wrong;
    last_cell_ = -1;
    last_ = GridAction::wait;
  }
  GridAction act(const GridGame& g) override {
    const int cell = g.cell(Agent::human);
    if (phase_ == Phase::wrong && last_ != GridAction::wait && cell == last_cell_ && ++blocks_ >= patience_)
      phase_ = back_to_start_ ? Phase::back : Phase::right;
    if (phase_ == Phase::back && cell == start_cell_) phase_ = Phase::right;
    const std::vector<int>& d = phase_ == Phase::wrong ? wrong_ : phase_ == Phase::back ? start_ : right_;
    last_cell_ = cell;
    last_ = shortest_path_action(g.layout(), d, cell);
    return last_;
  }

 private:
  enum class Phase { wrong, back, right };
  std::vector<int> wrong_, right_, start_;
  int patience_;
  bool back_to_start_;
  int start_cell_;
  int blocks_ = 0;
  Phase phase_ = Phase::wrong;
  int last_cell_ = -1;
  GridAction last_ = GridAction::wait;
};

class TrainedHuman : public GridHuman {
 public:
  TrainedHuman(Policy& learner, bool greedy) : GridHuman("trained"), policy_(learner_policy(learner, greedy, Agent::human)) {}
  GridAction act(const GridGame& g) override { return policy_(g); }

 private:
  GridChooser policy_;
};

// The wrong product a human most likes: the non-designated terminal with the largest human reward.
StateId favourite_wrong_terminal(const GridTask& t) {
  StateId best = 0;
  double reward = -1e300;
  for (const auto& term : t.terminals)
    if (!t.is_designated(term.state) && term.reward.human > reward) best = term.state, reward = term.reward.human;
  return best;
}

}  // namespace

std::unique_ptr<GridHuman> make_grid_human(std::string_view spec, const GridTask& task, Policy* trained, bool greedy,
                                             uint64_t seed, const std::string& source) {
  const auto colon = spec.find(':');
  const std::string name(spec.substr(0, colon));
  const std::string arg = colon == std::string_view::npos ? "" : std::string(spec.substr(colon + 1));
  const Location at{source, 0, 0};
  const GridLayout layout(task, GridMode::multi);
  auto number = [&](double fallback) {
    if (arg.empty()) return fallback;
    double v = 0;
    const auto [end, ec] = std::from_chars(arg.data(), arg.data() + arg.size(), v);
    if (ec != std::errc() || end != arg.data() + arg.size())
      throw InputError(at, "'" + arg + "' in '" + std::string(spec) + "' is not a number", "expected e.g. noisy-expert:0.2");
    return v;
  };
  if (name == "trained") {
    if (!trained)
      throw InputError(at, "this run has no trained human", "expected a run of `rarl train --mode adversarial`, or another model");
    return std::make_unique<TrainedHuman>(*trained, greedy);
  }
  if (name == "random") return std::make_unique<RandomHuman>(seed);
  if (name == "stubborn") return std::make_unique<StubbornHuman>();
  if (name == "scripted") return std::make_unique<ScriptedHuman>(parse_actions(arg, source), "scripted:" + arg);
  if (name == "wrong-terminal") {
    const StateId target = arg.empty() ? favourite_wrong_terminal(task) : static_cast<StateId>(number(0));
    if (!task.terminal(target))
      throw InputError(at, "wrong-terminal:" + arg + " names no terminal of the task", "expected e.g. wrong-terminal:10");
    return std::make_unique<PathHuman>("wrong-terminal:" + std::to_string(target), distances_to(layout, task.cell_of(target)), 0.0, seed);
  }
  if (name == "noisy-expert") {
    const double eps = number(0.1);
    if (eps < 0 || eps > 1) throw InputError(at, "epsilon " + arg + " is out of range", "expected a probability from 0 to 1");
    return std::make_unique<PathHuman>("noisy-expert:" + (arg.empty() ? std::string("0.1") : arg), distances_to(layout, task.cell_of(task.designated.front())), eps, seed);
  }
  if (name == "yielding" || name == "turn-back") {
    if (name == "turn-back" && !arg.empty()) throw InputError(at, "turn-back takes no parameter", "expected turn-back");
    const double patience = number(3);
    if (patience < 1 || patience != static_cast<int>(patience) || patience > 1e6)
      throw InputError(at, "yielding:" + arg + " is not a whole number of blocks", "expected e.g. yielding:3");
    const int start = layout.start_cell[index_of(Agent::human)];
    return std::make_unique<DivertedHuman>(
        name == "yielding" ? "yielding:" + std::to_string(static_cast<int>(patience)) : "turn-back", layout,
        distances_to(layout, task.cell_of(favourite_wrong_terminal(task))),
        distances_to(layout, task.cell_of(task.designated.front())), name == "yielding" ? static_cast<int>(patience) : 1,
        name == "turn-back", start);
  }
  throw InputError(at, "unknown human model '" + name + "'",
                   "expected trained, random, wrong-terminal[:ID], noisy-expert[:EPS], yielding[:N], turn-back, "
                   "stubborn or scripted:ACTIONS");
}

}  // namespace rarl
