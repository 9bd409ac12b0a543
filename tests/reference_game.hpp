#pragma once
// A second, deliberately plain implementation of the rules, written from case-study.md with
// none of the engine's tables or bitsets: coordinates, std::vector<bool> paths and if-chains.
// The random-play harness steps it beside the engine and demands identical results.
#include <array>
#include <vector>

#include "kinds/grid/grid_layout.hpp"
#include "kinds/grid/grid_rules.hpp"

namespace rarl::testing {

class ReferenceGame {
 public:
  struct Record {
    bool acted = false;
    int from = -1, to = -1;
    uint8_t events = 0;
    StateId terminal = 0;
    double reward = 0;
  };

  ReferenceGame(const GridTask& task, GridMode mode) : t_(task), mode_(mode) { reset(); }

  void reset() {
    time_ = 0;
    terminated_ = truncated_ = false;
    for (int a = 0; a < kNumAgents; ++a) {
      Agent_& ag = agents_[a];
      ag.present = (a == 0) ? mode_ != GridMode::single_human : mode_ != GridMode::single;
      ag.done = false;
      ag.cell = ag.present ? t_.cell_of(a == 0 ? t_.start.robot : t_.start.human) : -1;
      ag.path.assign(t_.num_cells(), false);
      if (ag.present) ag.path[ag.cell] = true;
    }
  }

  std::array<Record, kNumAgents> step(GridAction robot, GridAction human) {
    std::array<Record, kNumAgents> rec{};
    const GridAction act[2] = {robot, human};
    bool paid[2] = {false, false};
    auto collide = [&](int mover) {
      rec[mover].events |= kCollision;
      if (t_.rules.collision_reward_to == CollisionRewardTo::mover) {
        rec[mover].reward += t_.rewards.collision[kAgents[mover]];
      } else {
        for (int b = 0; b < 2; ++b)
          if (!paid[b]) {
            paid[b] = true;
            rec[b].events |= kCollision;
            rec[b].reward += t_.rewards.collision[kAgents[b]];
          }
      }
    };
    auto target = [&](int a) -> int {  // -1 wait, -2 illegal
      if (act[a] == GridAction::wait) return -1;
      const Cell c = t_.cell_coords(agents_[a].cell);
      Cell n = c;
      if (act[a] == GridAction::up) n.row--;
      if (act[a] == GridAction::down) n.row++;
      if (act[a] == GridAction::left) n.col--;
      if (act[a] == GridAction::right) n.col++;
      if (n.row < 0 || n.col < 0 || n.row >= t_.rows || n.col >= t_.cols) return -2;
      if (!t_.is_open(t_.cell_index(n))) return -2;
      return t_.cell_index(n);
    };
    auto begin = [&](int a, int tgt) {
      rec[a].acted = true;
      rec[a].from = rec[a].to = agents_[a].cell;
      if (tgt == -1) rec[a].events |= kIdle, rec[a].reward += t_.rewards.idle[kAgents[a]];
      if (tgt == -2) rec[a].events |= kIllegal, rec[a].reward += t_.rewards.illegal[kAgents[a]];
    };
    auto on_grid = [&](int a) { return agents_[a].present && !agents_[a].done; };
    auto enter = [&](int a, int cell) {
      Agent_& ag = agents_[a];
      const Agent who = kAgents[a];
      rec[a].events |= kMove;
      rec[a].reward += t_.rewards.move[who];
      const bool mine = ag.path[cell];
      const bool theirs = agents_[1 - a].present && agents_[1 - a].path[cell];
      if (mine || (t_.rules.explored_by == ExploredBy::any && theirs)) {
        rec[a].events |= kExplored;
        rec[a].reward += t_.rewards.explored[who];
      }
      const Terminal* term = t_.terminal(t_.state_at(cell));
      if (term && !mine) {
        rec[a].events |= kTerminal;
        rec[a].terminal = term->state;
        rec[a].reward += term->reward[who];
      }
      ag.path[cell] = true;
      ag.cell = cell;
      rec[a].to = cell;
      if (term && (mode_ != GridMode::multi || t_.is_designated(term->state))) {
        rec[a].events |= kDone;
        ag.done = true;
      }
    };
    auto ended = [&] {
      bool any = false, all = true;
      for (const auto& ag : agents_)
        if (ag.present) any |= ag.done, all &= ag.done;
      return t_.rules.episode_ends_when == EpisodeEndsWhen::any_done ? any : all;
    };

    if (t_.rules.turns == Turns::alternating) {
      for (int a : {1, 0}) {
        if (!on_grid(a)) continue;
        const int tgt = target(a);
        begin(a, tgt);
        if (tgt >= 0) {
          if (on_grid(1 - a) && agents_[1 - a].cell == tgt) collide(a);
          else enter(a, tgt);
        }
        if (ended()) break;
      }
    } else {
      int tgt[2] = {-3, -3};
      for (int a : {1, 0})
        if (on_grid(a)) begin(a, tgt[a] = target(a));
      bool blocked[2] = {false, false};
      const bool both_move = tgt[0] >= 0 && tgt[1] >= 0;
      if (both_move && (tgt[0] == tgt[1] || (tgt[0] == agents_[1].cell && tgt[1] == agents_[0].cell)))
        blocked[0] = blocked[1] = true;
      for (int a : {1, 0})
        if (tgt[a] >= 0 && !blocked[a] && on_grid(1 - a) && tgt[1 - a] < 0 && tgt[a] == agents_[1 - a].cell)
          blocked[a] = true;
      for (int a : {1, 0})
        if (tgt[a] >= 0 && blocked[a]) collide(a);
      for (int a : {1, 0})
        if (tgt[a] >= 0 && !blocked[a]) enter(a, tgt[a]);
    }
    ++time_;
    terminated_ = ended();
    truncated_ = !terminated_ && time_ >= t_.rules.max_steps;
    return rec;
  }

  bool over() const { return terminated_ || truncated_; }
  bool terminated() const { return terminated_; }
  bool truncated() const { return truncated_; }
  bool acts(int a) const { return !over() && agents_[a].present && !agents_[a].done; }
  int cell(int a) const { return agents_[a].present && !agents_[a].done ? agents_[a].cell : -1; }

  // The observation of section 5, built from scratch.
  std::vector<float> observation(int a) const {
    const int n = t_.num_cells();
    std::vector<float> obs(4 * n, 0.0f);
    for (int c = 0; c < n; ++c) {
      obs[c] = t_.is_open(c) ? 0.0f : 1.0f;
      if (const Terminal* term = t_.terminal(t_.state_at(c)))
        obs[3 * n + c] = (mode_ != GridMode::multi || t_.is_designated(term->state)) ? 1.0f : 0.5f;
      for (int k : {0, 1}) {
        const Agent_& ag = agents_[k == 0 ? a : 1 - a];
        if (!ag.present) continue;
        float v = ag.path[c] ? 0.5f : 0.0f;
        if (!ag.done && ag.cell == c) v = 1.0f;
        obs[(1 + k) * n + c] = v;
      }
    }
    return obs;
  }

 private:
  struct Agent_ {
    bool present = false, done = false;
    int cell = -1;
    std::vector<bool> path;
  };
  const GridTask& t_;
  GridMode mode_;
  Agent_ agents_[2];
  int time_ = 0;
  bool terminated_ = false, truncated_ = false;
};

}  // namespace rarl::testing
