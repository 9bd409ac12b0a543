#include "kinds/assembly/assembly_vec_game.hpp"

#include <algorithm>
#include <numeric>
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

// Each entry's product: the index of its layout among the distinct ones, in first-seen order.
std::vector<int32_t> products_of(const std::vector<AssemblyProduct>& entries) {
  std::vector<const AssemblyLayout*> seen;
  std::vector<int32_t> of;
  for (const auto& e : entries) {
    const auto it = std::find(seen.begin(), seen.end(), e.layout.get());
    of.push_back(static_cast<int32_t>(it - seen.begin()));
    if (it == seen.end()) seen.push_back(e.layout.get());
  }
  return of;
}

int count_products(const std::vector<AssemblyProduct>& entries) {
  const std::vector<int32_t> of = products_of(entries);
  return of.empty() ? 0 : 1 + *std::max_element(of.begin(), of.end());
}

// Of several products, the observation ends with the product's index.
int observation_size_of(const std::vector<AssemblyProduct>& entries) {
  return assembly_observation_size(widest(entries)) + (count_products(entries) > 1 ? 1 : 0);
}

}  // namespace

AssemblyVecGame::AssemblyVecGame(std::vector<AssemblyProduct> entries, int num_games, uint64_t seed)
    : VecGameOf(num_games, slots_for(entries), observation_size_of(entries), num_assembly_actions(widest(entries)),
                /*shaping=*/false),
      entries_(std::move(entries)),
      product_of_(products_of(entries_)),
      num_products_(count_products(entries_)),
      width_(widest(entries_)),
      rng_(seed),
      draw_(seed ^ 0xd1ceull) {
  const size_t games = static_cast<size_t>(num_games), n = width_;
  entry_.assign(games, 0);
  drawable_.resize(entries_.size());
  std::iota(drawable_.begin(), drawable_.end(), 0);
  episodes_.resize(games);
  status_.resize(games * n);
  missing_.resize(games * n);
  if (entries_.front().human) human_masks_.resize(games * num_actions());
  if (padded()) {  // per game: the rules rewrite only what changed in a step
    scratch_obs_.resize(games * kNumAgents * assembly_observation_size(width_));
    scratch_masks_.resize(games * kNumAgents * num_actions());
  }
  deciding_.assign(deciding_.size(), 0);
  episode_times_.assign(games, 0);
  episode_entries_.assign(games, 0);
  reset();
}

AssemblyBuffers AssemblyVecGame::buffers(int game) {
  const size_t g = static_cast<size_t>(game), n = width_;
  const AssemblyProduct& p = entry(game);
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
  const int n = layout(game).n, F = kOpFeatures, G = kGlobalFeatures;
  for (int a = 0; a < slots(); ++a) {
    const float* src = own_observation(game, a);
    float* obs = observation_row(game, a);
    std::copy_n(src, n * F, obs);
    std::fill(obs + n * F, obs + width_ * F, 0.0f);
    std::copy_n(src + n * F, G, obs + width_ * F);
    obs[width_ * F + G] = static_cast<float>(product(game));
    const uint8_t* m = own_mask(game, a);
    uint8_t* mask = mask_row(game, a);
    std::fill_n(mask, num_actions(), uint8_t{0});
    std::copy_n(m, kGlobalActions, mask);
    for (int verb = 0; verb < 3; ++verb) std::copy_n(m + kGlobalActions + verb * n, n, mask + kGlobalActions + verb * width_);
  }
}

int32_t AssemblyVecGame::product_action(int game, int32_t index) const {
  if (!padded() || index < kGlobalActions) return index;
  const AssemblyAction a = action_at(index, width_);
  if (a.op >= layout(game).n) throw std::invalid_argument("an action on an operation past the game's product");
  return action_index(a, layout(game).n);
}

void AssemblyVecGame::draw_among_smallest(int count) {
  std::vector<int> size(num_products_), by_size(num_products_), rank(num_products_);
  for (size_t e = 0; e < entries_.size(); ++e) size[product_of_[e]] = entries_[e].layout->n;
  std::iota(by_size.begin(), by_size.end(), 0);
  std::stable_sort(by_size.begin(), by_size.end(), [&](int a, int b) { return size[a] < size[b]; });
  for (int i = 0; i < num_products_; ++i) rank[by_size[i]] = i;
  drawable_.clear();
  for (size_t e = 0; e < entries_.size(); ++e)
    if (rank[product_of_[e]] < std::max(count, 1)) drawable_.push_back(static_cast<int32_t>(e));
}

void AssemblyVecGame::publish_deciding(int game) {
  for (int a = 0; a < num_agents(); ++a) deciding_[row(game) + a] = episodes_[game].decides(kAgents[a]);
}

AssemblyAction AssemblyVecGame::scripted_choice(int game, AssemblyAction robot_now) {
  const size_t n = width_, acts = num_actions();
  const AssemblyProduct& p = entry(game);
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
  if (drawn()) entry_[game] = drawable_[draw_.below(drawable_.size())];
  const AssemblyBuffers b = buffers(game);
  reset_assembly(layout(game), episodes_[game], b);
  double ignored[kNumAgents] = {0, 0};  // the human moves first at time 0: no time passes
  if (entry(game).human) settle(game, b, ignored);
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
  if (entry(game).human) {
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
  episode_entries_[game] = entry_[game];
}

// Episodes are plain structs, so the snapshot is their bytes, then the per-game buffers and the
// scripted human's random state (and, for several entries, each game's entry and the draw; for
// several products, the rows as the products lay them out).
std::string AssemblyVecGame::snapshot() const {
  std::vector<std::span<const std::byte>> parts = {bytes_of(episodes_), bytes_of(status_),     bytes_of(missing_), bytes_of(observations_),
                                         bytes_of(masks_),    bytes_of(human_masks_), value_bytes(rng_)};
  if (drawn()) parts.insert(parts.end(), {bytes_of(entry_), value_bytes(draw_)});
  if (padded()) parts.insert(parts.end(), {bytes_of(scratch_obs_), bytes_of(scratch_masks_)});
  return save_parts(parts);
}

void AssemblyVecGame::restore(std::string_view bytes) {
  std::vector<std::span<std::byte>> parts = {bytes_of(episodes_), bytes_of(status_),      bytes_of(missing_), bytes_of(observations_),
                                        bytes_of(masks_),    bytes_of(human_masks_), value_bytes(rng_)};
  if (drawn()) parts.insert(parts.end(), {bytes_of(entry_), value_bytes(draw_)});
  if (padded()) parts.insert(parts.end(), {bytes_of(scratch_obs_), bytes_of(scratch_masks_)});
  load_parts(bytes, parts);
  for (int i = 0; i < num_games(); ++i) publish_deciding(i);
}

template class VecGameOf<AssemblyVecGame>;  // here, where the step it calls is defined

}  // namespace rarl
