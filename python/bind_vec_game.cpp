// rarl._core.VecGameCore: the batched game of any kind (the BatchedGame its Kind makes) with
// NumPy arrays that are views of its own buffers: step() writes into the same memory, so nothing
// is copied per step, and an array taken once shows every later step. Each view keeps the game
// alive.
#include <memory>
#include <string>
#include <vector>

#include <fmt/format.h>
#include <pybind11/numpy.h>
#include <pybind11/stl.h>

#include "bindings.hpp"
#include "core/kind.hpp"

namespace rarl::python {
namespace {

class VecGameCore {
 public:
  VecGameCore(const TaskHandle& t, int num_games, uint64_t seed, const std::string& mode, const std::string& human,
              double exploring_starts) {
    if (num_games < 1) throw py::value_error("num_games: expected at least 1");
    if (!(exploring_starts >= 0 && exploring_starts <= 1)) throw py::value_error("exploring_starts: expected a share from 0 to 1");
    const Kind& kind = t.task.kind();
    game_ = kind.make_batch(t.task, num_games, seed, {mode, human, std::nullopt, exploring_starts});
    const std::vector<int> shape = kind.observation_spec(t.task).shape;
    obs_shape_.assign(shape.begin(), shape.end());
    game_->reset();
  }

  int num_games() const { return game_->num_games(); }
  int num_actions() const { return game_->num_actions(); }
  py::list agents() const {
    py::list l;
    for (Agent a : game_->agents()) l.append(std::string(name_of(a)));
    return l;
  }
  std::vector<py::ssize_t> observation_shape() const { return obs_shape_; }

  void reset() { game_->reset(); }

  // actions: [num_games][num_agents] action indices, integers (a float such as 2.7 is refused,
  // not cut to 2); read in place when already int32 and contiguous. Each must be legal where its
  // agent decides (the mask says).
  void step(const py::array& given) {
    const char kind = given.dtype().kind();
    if (kind != 'i' && kind != 'u')
      throw py::value_error(fmt::format("actions: expected integer action indices, got an array of {}",
                                        py::str(given.dtype()).cast<std::string>()));
    const auto actions = py::array_t<int32_t, py::array::c_style | py::array::forcecast>::ensure(given);
    const size_t want = static_cast<size_t>(num_games()) * game_->num_agents();
    if (static_cast<size_t>(actions.size()) != want)
      throw py::value_error(fmt::format("actions: expected {} x {} action indices, got {}", num_games(), game_->num_agents(),
                                        actions.size()));
    const std::span<const int32_t> a(actions.data(), want);
    const auto masks = game_->action_masks();
    const auto deciding = game_->deciding();
    const int n = num_actions();
    for (size_t i = 0; i < want; ++i) {
      if (a[i] < 0 || a[i] >= n)
        throw py::value_error(fmt::format("actions[{}, {}]: {} is not an action (expected 0 to {})", i / game_->num_agents(),
                                          i % game_->num_agents(), a[i], n - 1));
      if (deciding[i] && !masks[i * n + a[i]])
        throw py::value_error(fmt::format("actions[{}, {}]: {} is masked out", i / game_->num_agents(), i % game_->num_agents(), a[i]));
    }
    game_->step(a);
  }

  // A view of one buffer as [games][agents][...] (or [games]), owned by `self`.
  template <typename T, typename Out = T>
  static py::array view(const py::object& self, std::span<const T> data, std::vector<py::ssize_t> shape) {
    std::vector<py::ssize_t> strides(shape.size());
    py::ssize_t s = sizeof(Out);
    for (size_t i = shape.size(); i-- > 0;) strides[i] = s, s *= shape[i];
    py::array a(py::dtype::of<Out>(), shape, strides, reinterpret_cast<const Out*>(data.data()), self);
    a.attr("setflags")(py::arg("write") = false);  // the game's: written by step() only
    return a;
  }

  // How a buffer is indexed: [game], [game][agent], then per action or per observation entry.
  enum class Per { game, agent, action, observation };
  std::vector<py::ssize_t> shape(Per per) const {
    if (per == Per::game) return {num_games()};
    std::vector<py::ssize_t> s = {num_games(), game_->num_agents()};
    if (per == Per::action) s.push_back(num_actions());
    if (per == Per::observation) s.insert(s.end(), obs_shape_.begin(), obs_shape_.end());
    return s;
  }

  BatchedGame& game() { return *game_; }

 private:
  std::unique_ptr<BatchedGame> game_;
  std::vector<py::ssize_t> obs_shape_;
};

// A read-only property of the batch's buffer `buffer`, as a view of `Out` values.
template <typename T, typename Out = T>
void add_view(py::class_<VecGameCore>& c, const char* name, std::span<const T> (BatchedGame::*buffer)() const,
              VecGameCore::Per per) {
  c.def_property_readonly(name, [buffer, per](const py::object& self) {
    VecGameCore& v = self.cast<VecGameCore&>();
    return VecGameCore::view<T, Out>(self, (v.game().*buffer)(), v.shape(per));
  });
}

}  // namespace

void bind_vec_game(py::module_& m) {
  using V = VecGameCore;
  py::class_<V> c(m, "VecGameCore");
  c.def(py::init<const TaskHandle&, int, uint64_t, const std::string&, const std::string&, double>(), py::arg("task"),
           py::arg("num_games"), py::arg("seed") = 0, py::arg("mode") = "multi", py::arg("human") = "",
           py::arg("exploring_starts") = 0.0)
      .def_property_readonly("num_games", &V::num_games)
      .def_property_readonly("num_actions", &V::num_actions)
      .def_property_readonly("agents", &V::agents)
      .def_property_readonly("observation_shape", &V::observation_shape)
      .def("reset", &V::reset)
      .def("step", &V::step, py::arg("actions"));
  using P = V::Per;
  add_view<float>(c, "observations", &BatchedGame::observations, P::observation);
  add_view<float>(c, "final_observations", &BatchedGame::final_observations, P::observation);
  add_view<uint8_t, bool>(c, "action_masks", &BatchedGame::action_masks, P::action);
  add_view<uint8_t, bool>(c, "deciding", &BatchedGame::deciding, P::agent);
  add_view<float>(c, "rewards", &BatchedGame::rewards, P::agent);
  add_view<float>(c, "shaped_rewards", &BatchedGame::shaped_rewards, P::agent);
  add_view<uint8_t, bool>(c, "terminated", &BatchedGame::terminated, P::game);
  add_view<uint8_t, bool>(c, "truncated", &BatchedGame::truncated, P::game);
  add_view<float>(c, "episode_returns", &BatchedGame::episode_returns, P::agent);
  add_view<int32_t>(c, "episode_lengths", &BatchedGame::episode_lengths, P::game);
}

}  // namespace rarl::python
