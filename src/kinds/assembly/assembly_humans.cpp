#include "kinds/assembly/assembly_humans.hpp"

#include <charconv>
#include <climits>
#include <stdexcept>

namespace rarl {

AssemblyAction priority_action(const AssemblyDecision& d, std::span<const int> rank) {
  const int n = d.layout.n;
  const bool robot_takes = d.robot_now.op >= 0;
  AssemblyAction best;
  int best_rank = INT_MAX;
  for (OpIndex x = 0; x < n; ++x) {
    if (rank[x] >= best_rank || (robot_takes && d.robot_now.op == x)) continue;
    // Open: a start that is not a mistake, or a rework.
    if (d.mask[action_index({Verb::start, x}, n)] && d.view.missing[x] == 0) best = {Verb::start, x}, best_rank = rank[x];
    else if (d.mask[action_index({Verb::rework, x}, n)]) best = {Verb::rework, x}, best_rank = rank[x];
  }
  // A robot with nothing to do while the human works awaits it: the waits it would make one by one.
  if (best.verb == Verb::wait && d.mask[action_index({Verb::await, -1}, n)]) return {Verb::await, -1};
  if (best.verb != Verb::wait || d.mask[0]) return best;
  if (robot_takes) {
    const AssemblyAction same{d.robot_now.verb == Verb::rework ? Verb::rework : Verb::start, d.robot_now.op};
    if (d.mask[action_index(same, n)]) return same;
  }
  for (int i = 0; i < d.layout.num_actions; ++i)
    if (d.mask[i]) return action_at(i, n);
  return best;
}

namespace {

// A uniformly drawn legal action among those `keep` accepts; wait when there is none.
template <class Keep>
AssemblyAction draw(const AssemblyDecision& d, SplitMix64& rng, Keep keep) {
  int count = 0;
  for (int i = 0; i < d.layout.num_actions; ++i) count += d.mask[i] && keep(i);
  if (count == 0) return {};
  int pick = static_cast<int>(rng.below(static_cast<uint64_t>(count)));
  for (int i = 0; i < d.layout.num_actions; ++i)
    if (d.mask[i] && keep(i) && pick-- == 0) return action_at(i, d.layout.n);
  return {};
}

class Cooperative : public ScriptedHuman {
 public:
  Cooperative(std::string name, const AssemblyTask& task) : ScriptedHuman(std::move(name)), rank_(critical_path_ranks(task)) {}
  AssemblyAction act(const AssemblyDecision& d, SplitMix64&) const override { return cooperate(d); }

 protected:
  AssemblyAction cooperate(const AssemblyDecision& d) const { return priority_action(d, rank_); }

 private:
  std::vector<int> rank_;
};

class Random final : public ScriptedHuman {
 public:
  Random() : ScriptedHuman("random") {}
  AssemblyAction act(const AssemblyDecision& d, SplitMix64& rng) const override {
    return draw(d, rng, [](int) { return true; });
  }
};

class Sloppy final : public Cooperative {
 public:
  Sloppy(std::string name, const AssemblyTask& task, double p) : Cooperative(std::move(name), task), p_(p) {}
  AssemblyAction act(const AssemblyDecision& d, SplitMix64& rng) const override {
    if (d.ep.mistakes_left > 0 && rng.unit() < p_) {
      const int n = d.layout.n;
      // A start whose predecessors are not all done: a mistake.
      const AssemblyAction m = draw(d, rng, [&](int i) {
        const AssemblyAction a = action_at(i, n);
        return a.verb == Verb::start && d.view.missing[a.op] > 0;
      });
      if (m.verb != Verb::wait) return m;
    }
    return cooperate(d);
  }

 private:
  double p_;
};

class Slow final : public Cooperative {
 public:
  Slow(std::string name, const AssemblyTask& task, double p) : Cooperative(std::move(name), task), p_(p) {}
  AssemblyAction act(const AssemblyDecision& d, SplitMix64& rng) const override {
    if (d.mask[0] && d.ep.delay_left > 0 && d.ep.human_open && rng.unit() < p_) return {};
    return cooperate(d);
  }

 private:
  double p_;
};

double probability(std::string_view name, std::string_view text, double fallback) {
  if (text.empty()) return fallback;
  double p = -1;
  const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), p);
  if (ec != std::errc() || end != text.data() + text.size() || !(p >= 0 && p <= 1))
    throw std::invalid_argument(std::string(name) + ": '" + std::string(text) + "' is not a probability in [0, 1]");
  return p;
}

}  // namespace

std::unique_ptr<ScriptedHuman> make_scripted_human(std::string_view spec, const AssemblyTask& task) {
  const size_t colon = spec.find(':');
  const std::string_view name = spec.substr(0, colon);
  const std::string_view param = colon == std::string_view::npos ? std::string_view{} : spec.substr(colon + 1);
  const bool has_param = colon != std::string_view::npos;
  if ((name == "cooperative" || name == "random") && has_param)
    throw std::invalid_argument(std::string(name) + " takes no parameter");
  if (name == "cooperative") return std::make_unique<Cooperative>("cooperative", task);
  if (name == "random") return std::make_unique<Random>();
  if (name == "sloppy") return std::make_unique<Sloppy>(std::string(spec), task, probability(name, param, 0.2));
  if (name == "slow") return std::make_unique<Slow>(std::string(spec), task, probability(name, param, 1.0));
  throw std::invalid_argument("unknown human model '" + std::string(spec) + "'");
}

}  // namespace rarl
