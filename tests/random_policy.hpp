#pragma once
// Random play for the harnesses: uniform actions mixed with steps along a shortest path to a
// designated terminal, so that long random walks, collisions in corridors and finished
// episodes all occur often.
#include <queue>
#include <random>
#include <vector>

#include "kinds/grid/grid_layout.hpp"

namespace rarl::testing {

class RandomPolicy {
 public:
  RandomPolicy(const GridLayout& layout, uint64_t seed) : layout_(layout), rng_(seed), distance_(layout.cells, -1) {
    std::queue<int> q;
    for (int c = 0; c < layout.cells; ++c)
      if (layout.ends_agent[c]) distance_[c] = 0, q.push(c);
    while (!q.empty()) {
      const int c = q.front();
      q.pop();
      for (int a = 0; a < kGridMoves; ++a) {
        const int n = layout.move_target[c * kGridMoves + a];  // moves are symmetric
        if (n >= 0 && distance_[n] < 0) distance_[n] = distance_[c] + 1, q.push(n);
      }
    }
  }

  // Probability of a guided step; changed per episode by the harness.
  void set_guidance(double p) { guidance_ = p; }

  GridAction act(int cell) {
    if (cell >= 0 && std::uniform_real_distribution<double>(0, 1)(rng_) < guidance_) {
      for (int a = 0; a < kGridMoves; ++a) {
        const int n = layout_.move_target[cell * kGridMoves + a];
        if (n >= 0 && distance_[n] >= 0 && distance_[n] < distance_[cell]) return static_cast<GridAction>(a);
      }
    }
    return static_cast<GridAction>(std::uniform_int_distribution<int>(0, kGridActions - 1)(rng_));
  }

 private:
  const GridLayout& layout_;
  std::mt19937_64 rng_;
  std::vector<int> distance_;
  double guidance_ = 0.0;
};

}  // namespace rarl::testing
