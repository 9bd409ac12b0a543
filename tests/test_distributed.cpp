// Data-parallel learners (rl/collective.hpp): two ranks in two threads of this process, joined
// over loopback with c10d's Gloo, each updating on a rollout of its own.
#include <dirent.h>
#include <gtest/gtest.h>
#include <sched.h>

#include <algorithm>
#include <chrono>
#include <functional>
#include <random>
#include <thread>

#include "kinds/grid/grid_action.hpp"
#include "kinds/grid/grid_layout.hpp"
#include "free_port.hpp"
#include "rl/collective.hpp"
#include "rl/learner.hpp"
#include "util/await_listener.hpp"
#include "util/input_error.hpp"

namespace rarl {
namespace {

const ObservationShape kShape{kNumChannels, 2, 3};

TrainConfig small_config(uint64_t seed) {
  TrainConfig c;
  c.num_games = 4;
  c.rollout_steps = 8;
  c.seed = seed;
  return c;
}

// A rollout of random observations and returns; `valid` of its steps are samples.
RolloutBuffer random_rollout(Learner& learner, const TrainConfig& c, uint64_t seed, size_t valid) {
  RolloutBuffer b(c.rollout_steps, c.num_games, kShape.size(), kGridActions);
  std::mt19937 rng(static_cast<uint32_t>(seed));
  std::uniform_real_distribution<float> u(-1, 1);
  for (float& x : b.observations) x = u(rng);
  const int n = c.rollout_steps * c.num_games;
  std::vector<int32_t> actions(n);
  learner.act(b.observations, {}, n, false, actions, b.log_probs, b.values);
  for (int k = 0; k < n; ++k) {
    b.actions[k] = actions[k];
    b.advantages[k] = u(rng), b.returns[k] = u(rng);
    b.valid[k] = static_cast<size_t>(k) < valid;
    b.decided[k] = 1;
  }
  return b;
}

// Runs `body(rank, ranks)` on `world` ranks at once, each in its own thread.
void on_ranks(int world, const std::function<void(int, Collective&)>& body, double timeout_seconds = 20) {
  const int port = testing::free_port();
  std::vector<std::thread> threads;
  std::vector<std::string> errors(world);
  for (int rank = 0; rank < world; ++rank)
    threads.emplace_back([&, rank] {
      try {
        Rendezvous r;
        r.master_port = port, r.world_size = world, r.rank = rank, r.local_rank = rank, r.timeout_seconds = timeout_seconds;
        const std::unique_ptr<Collective> ranks = join_ranks(r);
        body(rank, *ranks);
      } catch (const std::exception& e) {
        errors[rank] = e.what();
      }
    });
  for (auto& t : threads) t.join();
  for (const auto& e : errors) EXPECT_EQ(e, "");
}

void on_two_ranks(const std::function<void(int, Collective&)>& body, double timeout_seconds = 20) {
  on_ranks(2, body, timeout_seconds);
}

TEST(RankedLearners, TwoRanksHoldTheSameParametersAfterUpdatesOnRolloutsOfTheirOwn) {
  std::string after[2], alone;
  on_two_ranks([&](int rank, Collective& ranks) {
    const TrainConfig c = small_config(11 + rank);  // initialised apart: join takes rank 0's
    const auto learner = make_learner(c, kShape, kGridActions);
    if (rank == 0) {  // what rank 0 would learn from its own rollouts alone
      const auto solo = make_learner(c, kShape, kGridActions);
      for (int u = 0; u < 3; ++u) {
        const RolloutBuffer b = random_rollout(*solo, c, 100 * u, 32);
        solo->observe(b.observations, 32);
        solo->update(b, 1e-3);
      }
      alone = solo->save_policy();
    }
    learner->join(ranks, 0);
    for (int u = 0; u < 3; ++u) {
      // Rank 1 has fewer samples (a short episode): it still takes every minibatch step.
      const RolloutBuffer b = random_rollout(*learner, c, 100 * u + rank, rank == 0 ? 32 : 3);
      learner->observe(b.observations, 32);
      EXPECT_TRUE(learner->update(b, 1e-3).finite);
    }
    after[rank] = learner->save_policy();
  });
  ASSERT_FALSE(after[0].empty());
  EXPECT_EQ(after[0], after[1]);  // bit for bit, input statistics included
  EXPECT_NE(after[0], alone);     // and rank 1's gradients and observations counted
}

// The scheduling policy of every thread of this process.
std::vector<int> thread_policies() {
  std::vector<int> policies;
  DIR* d = opendir("/proc/self/task");
  while (const dirent* e = d ? readdir(d) : nullptr)
    if (e->d_name[0] != '.') policies.push_back(sched_getscheduler(std::atoi(e->d_name)));
  if (d) closedir(d);
  return policies;
}

// Gloo's I/O thread, which spins while a rank's thread holds a connection's lock, is made one
// whose wake-ups never preempt (SCHED_BATCH); the ranks' own threads stay as they were.
TEST(RankedLearners, GloosThreadsNeverPreemptTheRanksOwn) {
  int batch_threads = 0;
  int rank_policy[2] = {-1, -1};
  on_two_ranks([&](int rank, Collective& ranks) {
    float x[1] = {1};
    ranks.sum(x, "a sum");  // both ranks joined and their I/O threads started
    rank_policy[rank] = sched_getscheduler(0);
    if (rank == 0) {
      const std::vector<int> p = thread_policies();
      batch_threads = static_cast<int>(std::count(p.begin(), p.end(), SCHED_BATCH));
    }
    ranks.sum(x, "a sum");  // rank 1 stays joined while rank 0 looks
  });
  EXPECT_GE(batch_threads, 2);  // at least each rank's I/O loop
  EXPECT_EQ(rank_policy[0], SCHED_OTHER);
  EXPECT_EQ(rank_policy[1], SCHED_OTHER);
}

// Past two ranks the values are gathered (not exchanged) and combined in rank order: the sums
// and the maxima every rank gets are the same, and right.
TEST(RankedLearners, ThreeRanksSumAndCompareAlike) {
  std::vector<std::vector<double>> sums(3);
  std::vector<std::vector<int64_t>> maxima(3);
  std::string after[3];
  on_ranks(3, [&](int rank, Collective& ranks) {
    sums[rank] = {1.0 * rank, 0.1, 1e16};
    ranks.sum(sums[rank], "a test sum");
    maxima[rank] = {rank, -rank};
    ranks.max(maxima[rank], "a test max");
    const TrainConfig c = small_config(21 + rank);
    const auto learner = make_learner(c, kShape, kGridActions);
    learner->join(ranks, 0);
    const RolloutBuffer b = random_rollout(*learner, c, 40 + rank, 32 - 10 * rank);
    learner->observe(b.observations, 32);
    EXPECT_TRUE(learner->update(b, 1e-3).finite);
    after[rank] = learner->save_policy();
  });
  for (int r = 0; r < 3; ++r) {
    EXPECT_EQ(sums[r], (std::vector<double>{3.0, (0.1 + 0.1) + 0.1, 3e16})) << r;
    EXPECT_EQ(maxima[r], (std::vector<int64_t>{2, 0})) << r;
  }
  EXPECT_EQ(after[0], after[1]);
  EXPECT_EQ(after[0], after[2]);
}

TEST(RankedLearners, ARankWithoutSamplesSitsOutAndTheOthersStillLearn) {
  std::string before, after[2];
  on_two_ranks([&](int rank, Collective& ranks) {
    const TrainConfig c = small_config(5);
    const auto learner = make_learner(c, kShape, kGridActions);
    learner->join(ranks, 0);
    if (rank == 0) before = learner->save_policy();
    const RolloutBuffer b = random_rollout(*learner, c, 7 + rank, rank == 0 ? 32 : 0);
    EXPECT_TRUE(learner->update(b, 1e-3).finite);
    after[rank] = learner->save_policy();
  });
  EXPECT_EQ(after[0], after[1]);
  EXPECT_NE(after[0], before);
}

TEST(RankedLearners, ParametersThatDifferBetweenRanksAreCaught) {
  std::string errors[2];
  on_two_ranks([&](int rank, Collective& ranks) {
    const TrainConfig c = small_config(3);
    const auto learner = make_learner(c, kShape, kGridActions);
    learner->join(ranks, 0);
    if (rank == 1) learner->load_policy(make_learner(small_config(99), kShape, kGridActions)->save_policy());
    const RolloutBuffer b = random_rollout(*learner, c, 1, 32);
    try {
      learner->update(b, 1e-3);
    } catch (const std::logic_error& e) {
      errors[rank] = e.what();
    }
  });
  for (const auto& e : errors) EXPECT_NE(e.find("parameters differ"), std::string::npos) << e;
}

TEST(RankedLearners, ANonFiniteLossOnOneRankStopsEveryRankUnchanged) {
  bool finite[2] = {true, true};
  std::string before[2], after[2];
  on_two_ranks([&](int rank, Collective& ranks) {
    const TrainConfig c = small_config(3);
    const auto learner = make_learner(c, kShape, kGridActions);
    learner->join(ranks, 0);
    RolloutBuffer b = random_rollout(*learner, c, rank, 32);
    if (rank == 1) std::fill(b.advantages.begin(), b.advantages.end(), std::numeric_limits<float>::quiet_NaN());
    before[rank] = learner->save_policy();
    finite[rank] = learner->update(b, 1e-3).finite;
    after[rank] = learner->save_policy();
  });
  EXPECT_FALSE(finite[0]);
  EXPECT_FALSE(finite[1]);
  EXPECT_EQ(after[0], before[0]);
  EXPECT_EQ(after[1], before[1]);
}

TEST(RankedLearners, ADeadRankIsReportedWithinTheTimeout) {
  std::string lost;
  double seconds = 0;
  on_two_ranks(
      [&](int rank, Collective& ranks) {
        const TrainConfig c = small_config(3);
        const auto learner = make_learner(c, kShape, kGridActions);
        learner->join(ranks, 0);
        if (rank == 1) return;  // leaves: its process group closes its connections
        const RolloutBuffer b = random_rollout(*learner, c, 1, 32);
        const auto start = std::chrono::steady_clock::now();
        try {
          learner->update(b, 1e-3);
        } catch (const RanksLost& e) {
          lost = e.what();
        }
        seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
      },
      /*timeout_seconds=*/5);
  EXPECT_NE(lost.find("rank 0 of 2: "), std::string::npos) << lost;
  EXPECT_NE(lost.find("another rank died or did not answer within 5 s"), std::string::npos) << lost;
  EXPECT_LT(seconds, 10);
}

// A rank that hangs in the middle of an exchange, its connection still open: the other, which
// reads the socket itself while it waits (torch_collective.cpp, exchange), stops at the timeout
// rather than when the hung rank at last goes away.
TEST(RankedLearners, ARankThatHangsIsReportedAtTheTimeout) {
  std::string lost;
  double seconds = 0;
  on_two_ranks(
      [&](int rank, Collective& ranks) {
        std::vector<float> values(1000, 1.0f);
        if (rank == 1) {
          std::this_thread::sleep_for(std::chrono::milliseconds(4500));  // past the 2 s timeout
          return;
        }
        const auto start = std::chrono::steady_clock::now();
        try {
          ranks.sum(values, "a test sum");
        } catch (const RanksLost& e) {
          lost = e.what();
        }
        seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
      },
      /*timeout_seconds=*/2);
  EXPECT_NE(lost.find("rank 0 of 2: a test sum: another rank died or did not answer within 2 s"), std::string::npos) << lost;
  EXPECT_GT(seconds, 1.5);
  EXPECT_LT(seconds, 4.0);
}

// wait_for_all waits for a rank that is slow past the timeout while its heartbeat goes on, and
// names one whose heartbeat stopped.
TEST(RankedLearners, WaitingForAllTellsASlowRankFromADeadOne) {
  double waited = 0;
  on_ranks(
      2,
      [&](int rank, Collective& ranks) {
        const auto start = std::chrono::steady_clock::now();
        if (rank == 1) std::this_thread::sleep_for(std::chrono::milliseconds(3500));  // past the 2 s timeout
        ranks.wait_for_all("a test barrier");
        if (rank == 0) waited = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
      },
      /*timeout_seconds=*/2);
  EXPECT_GT(waited, 3.0);
  std::string lost;
  on_ranks(
      2,
      [&](int rank, Collective& ranks) {
        if (rank == 1) return;  // leaves: its heartbeat stops
        try {
          ranks.wait_for_all("a test barrier");
        } catch (const RanksLost& e) {
          lost = e.what();
        }
      },
      /*timeout_seconds=*/2);
  EXPECT_NE(lost.find("rank 0 of 2: a test barrier: another rank died"), std::string::npos) << lost;
  EXPECT_NE(lost.find("rank 1's heartbeat stopped"), std::string::npos) << lost;
}

// Ranks whose sum differs in length (a bug): the last rank's is longer. Every rank stops with
// RanksLost at the timeout, rather than a receiving process aborting inside Gloo.
void expect_sums_of_different_lengths_to_stop_every_rank(int world) {
  std::vector<std::string> lost(world);
  on_ranks(
      world,
      [&](int rank, Collective& ranks) {
        std::vector<float> values(rank == world - 1 ? 4 : 3, 1.0f);
        try {
          ranks.sum(values, "a test sum");
        } catch (const RanksLost& e) {
          lost[rank] = e.what();
        }
      },
      /*timeout_seconds=*/2);
  for (int r = 0; r < world; ++r) EXPECT_NE(lost[r].find("a test sum: another rank died or did not answer"), std::string::npos) << lost[r];
}

// Two ranks exchange, each message ending with its length.
TEST(RankedLearners, ExchangesOfDifferentLengthsStopBothRanksCleanly) { expect_sums_of_different_lengths_to_stop_every_rank(2); }

// Three all-gather, after agreeing on the length in the store.
TEST(RankedLearners, ThreeRanksWhoseSumsDifferInLengthAllStopCleanly) { expect_sums_of_different_lengths_to_stop_every_rank(3); }

// The other ranks wait for rank 0's store to listen (c10d's own client retries only every
// second): false at the deadline while nothing listens, true once something does.
TEST(RankedLearners, TheOtherRanksSeeRankZerosStoreListenOnceItDoes) {
  const int port = testing::free_port();
  using Clock = std::chrono::steady_clock;
  EXPECT_FALSE(await_listener("127.0.0.1", port, Clock::now() + std::chrono::milliseconds(100)));
  const int server = socket(AF_INET, SOCK_STREAM, 0);
  std::thread later([&] {
    std::this_thread::sleep_for(std::chrono::milliseconds(150));
    sockaddr_in a{};
    a.sin_family = AF_INET;
    a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    a.sin_port = htons(static_cast<uint16_t>(port));
    ASSERT_EQ(bind(server, reinterpret_cast<sockaddr*>(&a), sizeof a), 0);
    ASSERT_EQ(listen(server, 4), 0);
  });
  EXPECT_TRUE(await_listener("localhost", port, Clock::now() + std::chrono::seconds(20)));
  later.join();
  close(server);
}

TEST(RankedLearners, NoRankToMeetIsALocatedErrorWithinTheTimeout) {
  Rendezvous r;
  r.master_port = testing::free_port(), r.world_size = 2, r.rank = 0, r.timeout_seconds = 1;
  const auto start = std::chrono::steady_clock::now();
  try {
    join_ranks(r);
    FAIL() << "joined no one";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("rendezvous at 127.0.0.1:" + std::to_string(r.master_port)), std::string::npos) << e.what();
  }
  EXPECT_LT(std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count(), 10);
}

}  // namespace
}  // namespace rarl
