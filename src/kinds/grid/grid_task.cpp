#include "kinds/grid/grid_task.hpp"

#include <algorithm>

namespace rarl {

std::string_view name_of(ExploredBy v) { return v == ExploredBy::self ? "self" : "any"; }
std::string_view name_of(CollisionRewardTo v) { return v == CollisionRewardTo::mover ? "mover" : "both"; }
std::string_view name_of(EpisodeEndsWhen v) {
  return v == EpisodeEndsWhen::all_done ? "all_done" : "any_done";
}

int GridTask::cell_of(StateId s) const {
  auto it = std::find(grid.begin(), grid.end(), s);
  return (s <= 0 || it == grid.end()) ? -1 : static_cast<int>(it - grid.begin());
}

const Terminal* GridTask::terminal(StateId s) const {
  for (const auto& t : terminals)
    if (t.state == s) return &t;
  return nullptr;
}

bool GridTask::is_designated(StateId s) const {
  return std::find(designated.begin(), designated.end(), s) != designated.end();
}

const Label* GridTask::label(StateId from, StateId to) const {
  for (const auto& l : labels)
    if (l.from == from && l.to == to) return &l;
  return nullptr;
}

int GridTask::num_states() const {
  return static_cast<int>(std::count_if(grid.begin(), grid.end(), [](StateId s) { return s != 0; }));
}

}  // namespace rarl
