// The kinds of task: the registry (a task file's `kind:` picks its kind; a kind that is not
// registered is a located error, never a default), and the conformance suite every registered
// kind runs through the Kind interface alone (OpenSpiel's basic_tests): random play beside the
// kind's plain reference, a batch equal to N single games across auto-resets, the snapshot's
// round trip, masks that are the legal actions, and observations within their bounds.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <numeric>
#include <random>
#include <stdexcept>

#include "core/kind.hpp"
#include "core/kind_registry.hpp"
#include "kind_testbed.hpp"
#include "util/input_error.hpp"

namespace rarl {
namespace {

using testing::ConformanceCase;

// ---- the registry ---------------------------------------------------------------------------

TEST(KindRegistry, HoldsEachKindOnceByName) {
  const auto kinds = registered_kinds();
  ASSERT_GE(kinds.size(), 2u);
  EXPECT_EQ(kinds[0]->name(), kUnnamedKind);  // the grid's files came first, and name no kind
  for (size_t i = 0; i < kinds.size(); ++i) {
    EXPECT_EQ(find_kind(kinds[i]->name()), kinds[i]);
    if (i > 1) {
      EXPECT_LT(kinds[i - 1]->name(), kinds[i]->name());  // the others by name, none twice
    }
  }
  EXPECT_EQ(kind_names().rfind("grid", 0), 0u) << kind_names();  // messages list the grid first, as they always have
  for (const Kind* k : kinds) EXPECT_NE(kind_names().find(k->name()), std::string::npos) << k->name();
  EXPECT_EQ(find_kind("spreadsheet"), nullptr);
  EXPECT_EQ(load_task_text("name: x\n", "x.yaml").kind().name(), "grid");  // the paper's files name no kind
}

TEST(KindRegistry, AFileNamesItsKindAndAnUnknownKindIsALocatedError) {
  EXPECT_EQ(load_task_text("kind: assembly\nname: x\noperations: [{id: a, robot: 1}]\n", "a.yaml").kind().name(), "assembly");
  EXPECT_EQ(&load_task_text(builtin_task_text(), "w.yaml").kind(), find_kind(kUnnamedKind));
  try {
    load_task_text("name: x\nkind: assemby\n", "k.yaml");
    FAIL() << "an unknown kind was loaded";
  } catch (const InputError& e) {
    EXPECT_EQ(e.where().source, "k.yaml");
    EXPECT_EQ(e.where().line, 2);
    EXPECT_EQ(e.where().column, 7);
    EXPECT_EQ(e.problem(), "kind is 'assemby'; did you mean 'assembly'?");
    EXPECT_EQ(e.expected(), "expected " + kind_names());
  }
  EXPECT_THROW(load_task_text("kind: \"grid\"\n", "q.yaml"), InputError);  // quoted: not a name
  EXPECT_THROW(load_task_text("kind: [grid]\n", "l.yaml"), InputError);
  EXPECT_THROW(expect_kind(builtin_task(), "assembly", "w.yaml"), InputError);
  EXPECT_NO_THROW(expect_kind(builtin_task(), "grid", "w.yaml"));
}

TEST(KindRegistry, EveryKindHasATestbed) {
  const auto beds = testing::kinds_with_testbeds();
  for (const Kind* k : registered_kinds())
    EXPECT_NE(std::find(beds.begin(), beds.end(), k->name()), beds.end())
        << "kind '" << k->name() << "' has no testbed for the conformance suite (tests/KIND_testbed.cpp)";
  for (const auto& bed : beds) EXPECT_NE(find_kind(bed), nullptr) << "a testbed of no kind: " << bed;
  // ... and each plays some of its games beside its plain reference.
  for (const Kind* k : registered_kinds()) {
    int referenced = 0;
    for (const ConformanceCase& c : testing::conformance_cases()) referenced += &c.task.kind() == k && c.reference != nullptr;
    EXPECT_GT(referenced, 0) << "kind '" << k->name() << "' plays no case beside a reference";
  }
}

// ---- the conformance suite ------------------------------------------------------------------

class KindConformance : public ::testing::TestWithParam<ConformanceCase> {
 protected:
  const ConformanceCase& c() const { return GetParam(); }
  const Kind& kind() const { return c().task.kind(); }
  std::unique_ptr<Environment> environment() const { return kind().make_environment(c().task, c().settings); }
  std::unique_ptr<BatchedGame> batch(int games) const { return kind().make_batch(c().task, games, 11, c().settings); }

  // A uniformly random legal action for each live agent, read from the environment's masks.
  std::vector<int32_t> random_actions(const Environment& env, std::mt19937_64& rng) const {
    std::vector<int32_t> actions(kNumAgents, 0);
    for (Agent a : env.agents()) actions[index_of(a)] = random_legal(env.observation_spec().masked ? env.mask(a) : std::span<const uint8_t>{}, env.num_actions(), rng);
    return actions;
  }
  static int32_t random_legal(std::span<const uint8_t> mask, int num_actions, std::mt19937_64& rng) {
    std::vector<int32_t> legal;
    for (int32_t x = 0; x < num_actions; ++x)
      if (mask.empty() || mask[x]) legal.push_back(x);
    if (legal.empty()) throw std::logic_error("an agent with no legal action");
    return legal[rng() % legal.size()];
  }
};

std::string agents_text(std::span<const Agent> agents) {
  std::string s;
  for (Agent a : agents) s += std::string(name_of(a)) + " ";
  return s;
}

// The cases with a reference (a reference plays no scripted human).
class KindReference : public KindConformance {};

TEST_P(KindReference, RandomPlayMatchesTheKindsPlainReference) {
  auto env = environment();
  auto ref = c().reference();
  std::mt19937_64 rng(5);
  int steps = 0;
  for (int episode = 0; episode < 40; ++episode) {
    env->reset(episode + 1);
    ref->reset();
    for (int step = 0;; ++step) {
      const std::string where = "episode " + std::to_string(episode) + " step " + std::to_string(step);
      std::vector<Agent> live(env->agents().begin(), env->agents().end());
      ASSERT_EQ(agents_text(live), agents_text(ref->agents())) << where;
      if (live.empty()) break;
      for (Agent a : live) {
        ASSERT_EQ(env->decides(a), ref->decides(a)) << where << " " << name_of(a);
        const std::vector<float> expected = ref->observation(a);
        const auto got = env->observation(a);
        ASSERT_TRUE(std::equal(got.begin(), got.end(), expected.begin(), expected.end())) << where << " " << name_of(a);
        const std::vector<uint8_t> mask = ref->mask(a);
        if (!mask.empty()) {
          const auto m = env->mask(a);
          ASSERT_TRUE(std::equal(m.begin(), m.end(), mask.begin(), mask.end())) << where << " " << name_of(a);
        }
      }
      const std::vector<int32_t> actions = random_actions(*env, rng);
      env->step(actions);
      ref->step(actions);
      for (Agent a : live) {
        ASSERT_EQ(env->reward(a), ref->reward(a)) << where << " " << name_of(a);
        ASSERT_EQ(env->terminated(a), ref->terminated(a)) << where << " " << name_of(a);
        ASSERT_EQ(env->truncated(a), ref->truncated(a)) << where << " " << name_of(a);
      }
      ++steps;
    }
  }
  EXPECT_GT(steps, 40 * 3);  // whole episodes were compared, not only their starts
}

TEST_P(KindConformance, ABatchIsNSingleGamesAcrossAutoResets) {
  constexpr int kGames = 4, kSteps = 1200;
  auto b = batch(kGames);
  b->reset();
  std::vector<std::unique_ptr<Environment>> singles;
  for (int i = 0; i < kGames; ++i) singles.push_back(environment()), singles.back()->reset(1);
  const std::span<const Agent> slots = b->agents();
  ASSERT_TRUE(std::equal(slots.begin(), slots.end(), singles[0]->possible_agents().begin(), singles[0]->possible_agents().end()));
  const size_t n = slots.size(), obs = b->observation_size(), A = b->num_actions();
  const bool masked = singles[0]->observation_spec().masked;
  std::vector<int32_t> actions(kGames * n);
  std::vector<std::vector<double>> returns(kGames, std::vector<double>(n, 0));
  std::vector<int> lengths(kGames, 0);
  std::mt19937_64 rng(9);
  int episodes = 0;
  const auto expect_rows_equal = [&](int i, const std::string& where) {
    for (size_t s = 0; s < n; ++s) {
      const size_t k = i * n + s;
      const auto got = b->observations().subspan(k * obs, obs), expected = singles[i]->observation(slots[s]);
      ASSERT_TRUE(std::equal(got.begin(), got.end(), expected.begin(), expected.end())) << where << " game " << i;
      const auto live = singles[i]->agents();
      if (std::find(live.begin(), live.end(), slots[s]) == live.end()) continue;
      ASSERT_EQ(b->deciding()[k] != 0, singles[i]->decides(slots[s])) << where << " game " << i;
      const auto m = b->action_masks().subspan(k * A, A);
      if (masked) {
        const auto expected_mask = singles[i]->mask(slots[s]);
        ASSERT_TRUE(std::equal(m.begin(), m.end(), expected_mask.begin(), expected_mask.end())) << where << " game " << i;
      } else {
        ASSERT_EQ(std::count(m.begin(), m.end(), 1), static_cast<ptrdiff_t>(A)) << where;
      }
    }
  };
  for (int i = 0; i < kGames; ++i) expect_rows_equal(i, "after reset");
  for (int step = 0; step < kSteps; ++step) {
    const std::string where = "step " + std::to_string(step);
    for (int i = 0; i < kGames; ++i) {
      for (size_t s = 0; s < n; ++s)  // the batch's own mask covers the slots that do not act
        actions[i * n + s] = random_legal(b->action_masks().subspan((i * n + s) * A, A), static_cast<int>(A), rng);
    }
    b->step(actions);
    for (int i = 0; i < kGames; ++i) {
      Environment& e = *singles[i];
      std::vector<int32_t> per_agent(kNumAgents, 0);
      for (size_t s = 0; s < n; ++s) per_agent[index_of(slots[s])] = actions[i * n + s];
      const std::vector<Agent> acting(e.agents().begin(), e.agents().end());
      e.step(per_agent);
      ++lengths[i];
      for (size_t s = 0; s < n; ++s) {
        const bool acted = std::find(acting.begin(), acting.end(), slots[s]) != acting.end();
        const double r = acted ? e.reward(slots[s]) : 0.0;
        ASSERT_EQ(b->rewards()[i * n + s], static_cast<float>(r)) << where << " game " << i;
        returns[i][s] += r;
        if (acted) {
          ASSERT_EQ(b->truncated()[i] != 0, e.truncated(slots[s])) << where << " game " << i;
        }
      }
      const bool over = e.agents().empty();
      ASSERT_EQ(b->terminated()[i] || b->truncated()[i], over) << where << " game " << i;
      if (over) {
        ++episodes;
        // A scripted human plays inside the game: its steps count too.
        if (c().settings.human.empty()) {
          ASSERT_EQ(b->episode_lengths()[i], lengths[i]) << where;
        } else {
          ASSERT_GE(b->episode_lengths()[i], lengths[i]) << where;
        }
        for (size_t s = 0; s < n; ++s) {
          const size_t k = i * n + s;
          ASSERT_EQ(b->episode_returns()[k], static_cast<float>(returns[i][s])) << where;
          const auto final_obs = b->final_observations().subspan(k * obs, obs), expected = e.observation(slots[s]);
          ASSERT_TRUE(std::equal(final_obs.begin(), final_obs.end(), expected.begin(), expected.end())) << where;
          returns[i][s] = 0;
        }
        lengths[i] = 0;
        e.reset(1);
      }
      expect_rows_equal(i, where);
      if (::testing::Test::HasFatalFailure()) return;
    }
  }
  EXPECT_GT(episodes, kGames);  // several auto-resets in every game
}

TEST_P(KindConformance, ASnapshotRestoresEveryLiveEpisode) {
  auto a = batch(3), b = batch(3);
  a->reset();
  b->reset();
  const size_t slots = a->num_games() * a->num_agents();
  const size_t A = a->num_actions();
  std::vector<int32_t> actions(slots);
  std::mt19937_64 rng(3);
  const auto pick = [&](const BatchedGame& g) {
    for (size_t k = 0; k < slots; ++k) actions[k] = random_legal(g.action_masks().subspan(k * A, A), static_cast<int>(A), rng);
  };
  for (int i = 0; i < 57; ++i) pick(*a), a->step(actions);
  b->restore(a->snapshot());
  const auto same = [](auto x, auto y) { return std::equal(x.begin(), x.end(), y.begin(), y.end()); };
  ASSERT_TRUE(same(a->observations(), b->observations()));
  ASSERT_TRUE(same(a->action_masks(), b->action_masks()));
  ASSERT_TRUE(same(a->deciding(), b->deciding()));
  for (int i = 0; i < 400; ++i) {
    pick(*a);
    a->step(actions);
    b->step(actions);
    ASSERT_TRUE(same(a->observations(), b->observations())) << i;
    ASSERT_TRUE(same(a->rewards(), b->rewards())) << i;
    ASSERT_TRUE(same(a->terminated(), b->terminated())) << i;
    ASSERT_TRUE(same(a->truncated(), b->truncated())) << i;
    // What the games that ended in this step leave: the rest of these rows is stale.
    for (int g = 0; g < a->num_games(); ++g) {
      if (!a->terminated()[g] && !a->truncated()[g]) continue;
      const size_t n = a->num_agents(), obs = a->observation_size();
      ASSERT_EQ(a->episode_lengths()[g], b->episode_lengths()[g]) << i;
      ASSERT_TRUE(same(a->episode_returns().subspan(g * n, n), b->episode_returns().subspan(g * n, n))) << i;
      ASSERT_TRUE(same(a->final_observations().subspan(g * n * obs, n * obs), b->final_observations().subspan(g * n * obs, n * obs)))
          << i;
    }
  }
  auto other = batch(2);
  EXPECT_THROW(other->restore(a->snapshot()), std::runtime_error);  // another batch's episodes do not fit
}

TEST_P(KindConformance, MasksAreTheLegalActions) {
  auto env = environment();
  const bool masked = env->observation_spec().masked;
  const int A = env->num_actions();
  std::mt19937_64 rng(7);
  std::vector<std::vector<int32_t>> history;
  // Replays the episode so far in a fresh game: what a game accepts is then tried on it.
  const auto replayed = [&] {
    auto e = environment();
    e->reset(1);
    for (const auto& step : history) e->step(step);
    return e;
  };
  int refused = 0, accepted = 0;
  env->reset(1);
  for (int step = 0; step < 60 && !env->agents().empty(); ++step) {
    const std::vector<int32_t> chosen = random_actions(*env, rng);
    for (Agent a : std::vector<Agent>(env->agents().begin(), env->agents().end())) {
      ASSERT_TRUE(!masked || env->decides(a) || std::count(env->mask(a).begin(), env->mask(a).end(), 1) == 1);
      for (int32_t x = 0; x < A; ++x) {
        std::vector<int32_t> actions = chosen;
        actions[index_of(a)] = x;
        const bool legal = !env->decides(a) || !masked || env->mask(a)[x];  // the action of one that does not decide is ignored
        if (legal) {
          if (step % 10 == 0) {  // every action a mask allows is accepted (replays cost; now and then)
            EXPECT_NO_THROW(replayed()->step(actions)) << "step " << step << " " << name_of(a) << " action " << x;
            ++accepted;
          }
          continue;
        }
        // Refused, and nothing changed: the same observations and live agents as before.
        const std::vector<float> before(env->observation(a).begin(), env->observation(a).end());
        const size_t live = env->agents().size();
        EXPECT_THROW(env->step(actions), std::invalid_argument) << "step " << step << " " << name_of(a) << " action " << x;
        EXPECT_TRUE(std::equal(before.begin(), before.end(), env->observation(a).begin(), env->observation(a).end()));
        EXPECT_EQ(env->agents().size(), live);
        ++refused;
      }
    }
    env->step(chosen);
    history.push_back(chosen);
  }
  EXPECT_GT(accepted, 0);
  if (masked) {
    EXPECT_GT(refused, 0);  // a kind with masks rules something out
  } else {
    EXPECT_EQ(refused, 0);
  }
}

TEST_P(KindConformance, ObservationsAreWithinTheirBoundsAndSizes) {
  auto env = environment();
  const ObservationSpec& spec = env->observation_spec();
  const int size = std::accumulate(spec.shape.begin(), spec.shape.end(), 1, std::multiplies<int>());
  EXPECT_EQ(kind().observation_spec(c().task).shape, spec.shape);
  EXPECT_EQ(kind().num_actions(c().task), env->num_actions());
  auto b = batch(1);
  EXPECT_EQ(b->observation_size(), size);
  EXPECT_EQ(b->num_actions(), env->num_actions());
  EXPECT_EQ(static_cast<int>(env->state().size()), size);
  std::mt19937_64 rng(13);
  int checked = 0;
  for (int episode = 0; episode < 20; ++episode) {
    env->reset(episode + 1);
    while (!env->agents().empty()) {
      for (Agent a : env->agents()) {
        const auto o = env->observation(a);
        ASSERT_EQ(static_cast<int>(o.size()), size);
        for (float x : o) {
          ASSERT_FALSE(std::isnan(x));
          ASSERT_GE(x, spec.low);
          ASSERT_LE(x, spec.high);
        }
        if (spec.masked) {
          ASSERT_EQ(static_cast<int>(env->mask(a).size()), env->num_actions());
        }
        ++checked;
      }
      env->step(random_actions(*env, rng));
    }
  }
  EXPECT_GT(checked, 100);
}

std::vector<ConformanceCase> cases_with_references() {
  std::vector<ConformanceCase> out;
  for (ConformanceCase& c : testing::conformance_cases())
    if (c.reference) out.push_back(std::move(c));
  return out;
}

std::string label(const ::testing::TestParamInfo<ConformanceCase>& info) { return info.param.label; }

INSTANTIATE_TEST_SUITE_P(EveryKind, KindConformance, ::testing::ValuesIn(testing::conformance_cases()), label);
INSTANTIATE_TEST_SUITE_P(EveryKind, KindReference, ::testing::ValuesIn(cases_with_references()), label);

}  // namespace
}  // namespace rarl
