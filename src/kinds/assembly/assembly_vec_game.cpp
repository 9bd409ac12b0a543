#include "kinds/assembly/assembly_vec_game.hpp"

#include <algorithm>
#include <stdexcept>

#include "core/snapshot_bytes.hpp"

namespace rarl {

AssemblyVecGame::AssemblyVecGame(const AssemblyTask& task, int num_games)
    : AssemblyVecGame(std::make_shared<const AssemblyLayout>(task), num_games) {}

AssemblyVecGame::AssemblyVecGame(std::shared_ptr<const AssemblyLayout> layout, int num_games,
                                 std::shared_ptr<const ScriptedHuman> human, uint64_t seed)
    : AssemblyVecGame(std::vector{AssemblyProduct{std::move(layout), std::move(human)}}, num_games, seed) {}

namespace {

// With a scripted human the batch shows the robot alone: one slot.
std::span<const Agent> slots_for(const std::vector<AssemblyProduct>& products) {
  if (products.empty()) throw std::invalid_argument("an assembly batch needs a product");
  const bool scripted = products.front().human != nullptr;
  for (const auto& p : products)
    if ((p.human != nullptr) != scripted) throw std::invalid_argument("every product of a batch has a scripted human, or none");
  return std::span(kAgents).first(scripted ? 1 : kNumAgents);
}

int widest(const std::vector<AssemblyProduct>& products) {
  int n = 0;
  for (const auto& p : products) n = std::max(n, p.layout->n);
  return n;
}

// Padded, the observation ends with the product's index.
int observation_size_of(const std::vector<AssemblyProduct>& products) {
  return assembly_observation_size(widest(products)) + (products.size() > 1 ? 1 : 0);
}

}  // namespace

AssemblyVecGame::AssemblyVecGame(std::vector<AssemblyProduct> products, int num_games, uint64_t seed)
    : VecGameOf(num_games, slots_for(products), observation_size_of(products), num_assembly_actions(widest(products)),
                /*shaping=*/false),
      products_(std::move(products)),
      width_(widest(products_)),
      rng_(seed),
      draw_(seed ^ 0xd1ceull) {
  const size_t games = static_cast<size_t>(num_games), n = width_;
  product_.assign(games, 0);
  episodes_.resize(games);
  status_.resize(games * n);
  missing_.resize(games * n);
  if (products_.front().human) human_masks_.resize(games * num_actions());
  if (padded()) {  // per game: the rules rewrite only what changed in a step
    scratch_obs_.resize(games * kNumAgents * assembly_observation_size(width_));
    scratch_masks_.resize(games * kNumAgents * num_actions());
  }
  deciding_.assign(deciding_.size(), 0);
  episode_times_.assign(games, 0);
  episode_products_.assign(games, 0);
  reset();
}

AssemblyBuffers AssemblyVecGame::buffers(int game) {
  const size_t g = static_cast<size_t>(game), n = width_;
  const AssemblyProduct& p = products_[product_[game]];
  AssemblyBuffers b{status_.data() + g * n, missing_.data() + g * n, {}, {}};
  const bool scripted = p.human != nullptr;
  for (int a = 0; a < slots(); ++a) {
    if (padded()) {  // written as the product lays them out, then spread into the game's rows (publish)
      b.observation[a] = own_observation(game, a);
      b.mask[a] = own_mask(game, a);
    } else {
      b.observation[a] = observation_row(game, a);
      b.mask[a] = mask_row(game, a);
    }
  }
  if (scripted) b.mask[index_of(Agent::human)] = human_masks_.data() + g * num_actions();  // no observation: the script reads the state
  return b;
}

void AssemblyVecGame::publish(int game) {
  if (!padded()) return;
  const int n = products_[product_[game]].layout->n, F = kOpFeatures, G = kGlobalFeatures;
  for (int a = 0; a < slots(); ++a) {
    const float* src = own_observation(game, a);
    float* obs = observation_row(game, a);
    std::copy_n(src, n * F, obs);
    std::fill(obs + n * F, obs + width_ * F, 0.0f);
    std::copy_n(src + n * F, G, obs + width_ * F);
    obs[width_ * F + G] = static_cast<float>(product_[game]);
    const uint8_t* m = own_mask(game, a);
    uint8_t* mask = mask_row(game, a);
    std::fill_n(mask, num_actions(), uint8_t{0});
    mask[0] = m[0];
    for (int verb = 0; verb < 3; ++verb) std::copy_n(m + 1 + verb * n, n, mask + 1 + verb * width_);
  }
}

int32_t AssemblyVecGame::product_action(int game, int32_t index) const {
  if (!padded() || index <= 0) return index;
  const int n = products_[product_[game]].layout->n, verb = (index - 1) / width_, x = (index - 1) % width_;
  if (x >= n) throw std::invalid_argument("an action on an operation past the game's product");
  return 1 + verb * n + x;
}

void AssemblyVecGame::publish_deciding(int game) {
  for (int a = 0; a < num_agents(); ++a) deciding_[row(game) + a] = episodes_[game].decides(kAgents[a]);
}

AssemblyAction AssemblyVecGame::scripted_choice(int game, AssemblyAction robot_now) {
  const size_t n = width_, acts = num_actions();
  const AssemblyProduct& p = products_[product_[game]];
  const AssemblyDecision d{*p.layout, episodes_[game], {status_.data() + game * n, missing_.data() + game * n},
                           std::span(human_masks_).subspan(game * acts, p.layout->num_actions), robot_now};
  return p.human->act(d, rng_);
}

void AssemblyVecGame::settle(int game, const AssemblyBuffers& b, double reward[kNumAgents]) {
  AssemblyEpisode& ep = episodes_[game];
  const AssemblyLayout& L = layout(game);
  while (!ep.over() && !ep.decides(Agent::robot)) {
    const int32_t actions[kNumAgents] = {0, action_index(scripted_choice(game, {}), L.n)};
    step_assembly(L, ep, b, actions, outcome_);
    for (int a = 0; a < kNumAgents; ++a) reward[a] += outcome_.reward[a];
  }
}

void AssemblyVecGame::start_episode(int game) {
  if (padded()) product_[game] = static_cast<int32_t>(draw_.below(products_.size()));
  const AssemblyBuffers b = buffers(game);
  reset_assembly(layout(game), episodes_[game], b);
  double ignored[kNumAgents] = {0, 0};  // the human moves first at time 0: no time passes
  if (products_[product_[game]].human) settle(game, b, ignored);
  publish(game);
  publish_deciding(game);
}

// Inlined into the loop (VecGameOf<AssemblyVecGame>, instantiated below): it runs once per game and step.
[[gnu::always_inline]] inline AssemblyVecGame::StepEnd AssemblyVecGame::play_step(int game, const int32_t* padded_actions) {
  const AssemblyBuffers b = buffers(game);
  const AssemblyLayout& L = layout(game);
  AssemblyEpisode& ep = episodes_[game];
  int32_t actions[kNumAgents] = {product_action(game, padded_actions[0]), 0};
  double reward[kNumAgents];
  bool acted[kNumAgents];
  if (products_[product_[game]].human) {
    if (ep.decides(Agent::human)) actions[1] = action_index(scripted_choice(game, action_at(actions[0], L.n)), L.n);
    step_assembly(L, ep, b, actions, outcome_);
    for (int a = 0; a < kNumAgents; ++a) reward[a] = outcome_.reward[a], acted[a] = outcome_.acted[a];
    settle(game, b, reward);
  } else {
    actions[1] = product_action(game, padded_actions[1]);
    step_assembly(L, ep, b, actions, outcome_);
    for (int a = 0; a < kNumAgents; ++a) reward[a] = outcome_.reward[a], acted[a] = outcome_.acted[a];
  }
  for (int a = 0; a < num_agents(); ++a) {
    const size_t k = row(game) + a;
    rewards_[k] = static_cast<float>(reward[a]);
    acted_[k] = acted[a];
    agent_done_[k] = ep.terminated;
  }
  if (!ep.over()) {
    publish(game);
    publish_deciding(game);
  }
  return {ep.terminated, ep.truncated};
}

void AssemblyVecGame::end_episode(int game) {
  const AssemblyEpisode& ep = episodes_[game];
  for (int a = 0; a < num_agents(); ++a)
    episode_returns_[row(game) + a] = static_cast<float>(ep.returns[a]);
  episode_lengths_[game] = ep.steps;
  episode_times_[game] = ep.t;
  episode_products_[game] = product_[game];
}

// Episodes are plain structs, so the snapshot is their bytes, then the per-game buffers and the
// scripted human's random state (and, for several products, each game's product, the draw and
// the rows as the products lay them out).
std::string AssemblyVecGame::snapshot() const {
  std::vector<std::span<const std::byte>> parts = {bytes_of(episodes_), bytes_of(status_),     bytes_of(missing_), bytes_of(observations_),
                                         bytes_of(masks_),    bytes_of(human_masks_), value_bytes(rng_)};
  if (padded()) parts.insert(parts.end(), {bytes_of(product_), value_bytes(draw_), bytes_of(scratch_obs_), bytes_of(scratch_masks_)});
  return save_parts(parts);
}

void AssemblyVecGame::restore(std::string_view bytes) {
  std::vector<std::span<std::byte>> parts = {bytes_of(episodes_), bytes_of(status_),      bytes_of(missing_), bytes_of(observations_),
                                        bytes_of(masks_),    bytes_of(human_masks_), value_bytes(rng_)};
  if (padded()) parts.insert(parts.end(), {bytes_of(product_), value_bytes(draw_), bytes_of(scratch_obs_), bytes_of(scratch_masks_)});
  load_parts(bytes, parts);
  for (int i = 0; i < num_games(); ++i) publish_deciding(i);
}

template class VecGameOf<AssemblyVecGame>;  // here, where the step it calls is defined

}  // namespace rarl
