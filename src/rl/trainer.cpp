#include "rl/trainer.hpp"

#include <algorithm>
#include <chrono>
#include <cstring>
#include <deque>
#include <fstream>
#include <numeric>

#include <fmt/format.h>

#include "core/kind.hpp"
#include "rl/checkpoint.hpp"
#include "rl/learner.hpp"
#include "rl/rollout_buffer.hpp"
#include "util/atomic_file.hpp"
#include "util/input_error.hpp"

namespace rarl {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

constexpr size_t kReturnWindow = 50;

// A fresh learner of the run's network: the kind's opponent keeps such a copy of the robot.
PolicyFactory copies_of(const TrainConfig& c) {
  return [c](const ObservationShape& shape, int num_actions) -> std::unique_ptr<Policy> {
    return make_learner(c, shape, num_actions);
  };
}

// One learning agent: its learner, its share of the rollout and its recent returns.
struct AgentLearner {
  AgentLearner(Agent a, const TrainConfig& c, ObservationShape shape, int obs_size, int num_actions)
      : agent(a),
        learner(make_learner(seeded(c, a), shape, num_actions)),
        buffer(c.rollout_steps, c.num_games, obs_size, num_actions),
        actions(c.num_games) {}

  // Each agent samples from its own random stream.
  static TrainConfig seeded(TrainConfig c, Agent a) {
    if (a == Agent::human) c.seed += 1000003;
    return c;
  }

  Agent agent;
  std::unique_ptr<Learner> learner;
  RolloutBuffer buffer;
  std::vector<int32_t> actions;
  std::deque<double> recent_returns;
  std::string name() const { return std::string(name_of(agent)); }
};

// A rank of a data-parallel run plays train.num_games games of its own (RankShare): as in DD-PPO,
// an iteration's batch is every rank's, so N ranks take 1/N of the iterations for the same
// train.total_steps.
RankShare share_of(const Collective* ranks) { return ranks ? RankShare{ranks->rank(), ranks->world_size()} : RankShare{}; }

// Its learners sample with a seed of its own.
TrainConfig rank_config(const TrainConfig& c, const Collective* ranks) {
  TrainConfig mine = c;
  mine.seed = share_of(ranks).seed(c.seed);
  return mine;
}

int64_t world_of(const Collective* ranks) { return ranks ? ranks->world_size() : 1; }

// Rank 0 (or a run without ranks) writes the run folder; the other ranks write nothing.
bool writes_the_folder(const Collective* ranks) { return !ranks || ranks->rank() == 0; }

// Iterations of the whole run: its steps over every rank's batch.
int64_t iterations_of(const TrainConfig& c, const Collective* ranks) {
  const int64_t batch = c.batch_size() * world_of(ranks);
  if (c.total_steps < batch)
    throw InputError({"train.total_steps", 0, 0},
                     fmt::format("{} steps are less than one iteration of {} ranks ({} games x {} steps each)", c.total_steps,
                                 world_of(ranks), c.num_games, c.rollout_steps),
                     fmt::format("at least {}", batch));
  return c.total_steps / batch;
}

struct Trainer::State {
  State(const TrainConfig& whole, const TaskFile& t, fs::path dir, Collective* r)
      : config(whole),
        local(rank_config(whole, r)),
        ranks(r),
        iterations(iterations_of(whole, r)),
        task(t),
        run_dir(std::move(dir)),
        games(task.kind().training_games(task, whole, copies_of(local), share_of(r))),
        batch(*games.batch),
        joint(static_cast<size_t>(config.num_games) * batch.num_agents()),
        live(joint.size(), 1),
        final_obs(static_cast<size_t>(config.num_games) * batch.observation_size()),
        final_values(config.num_games),
        expert_now(config.num_games, -1) {
    const TrainConfig& c = local;
    if (c.teach > 0 && !games.teacher)
      throw InputError({"train.teach", 0, 0}, "this kind of task has no teacher", "train.teach: 0 (an assembly's exact programme or rule teaches)");
    if (c.curriculum > 0 && !games.curriculum)
      throw InputError({"train.curriculum", 0, 0}, "a curriculum over size needs products of several sizes",
                       "train.products or train.generate (assembly tasks), or train.curriculum: 0");
    for (Agent a : batch.agents())
      agents.push_back(std::make_unique<AgentLearner>(a, c, games.shape, batch.observation_size(), batch.num_actions()));
    for (auto& a : agents) warm_start(*a, a->agent == Agent::robot ? c.robot_init : c.human_init);
    if (games.opponent) games.opponent->refresh(agents[0]->learner->save_policy());
  }

  // The opponent answers the robot as it is now, from this iteration on.
  void refresh_opponent() {
    // Whether it answered the last robot exactly, or stopped short (past its state limit).
    Json j = {{"type", "oracle"}, {"iteration", iteration}, {"step", global_step}, {"stopped", games.opponent->stopped()}};
    metrics << j.dump() << '\n';
    games.opponent->refresh(agents[0]->learner->save_policy());
  }

  // Starts an agent from the final policy of an earlier run (train.robot_init / human_init).
  static void warm_start(AgentLearner& a, const std::string& run) {
    if (run.empty()) return;
    run_files::require_run(run);
    const fs::path policy = fs::path(run) / run_files::kPolicy;
    const Sections sections = read_checkpoint(policy);
    try {
      a.learner->load_policy(section(sections, run_files::policy_section(a.agent), policy));
    } catch (const std::runtime_error& e) {
      throw InputError({policy.string(), 0, 0}, e.what(), "expected a run trained with the same network");
    }
  }

  TrainConfig config;  // the whole run's
  TrainConfig local;   // this rank's seed, for its learners
  Collective* ranks;   // null: a run of one process
  int64_t iterations;  // of the whole run
  TaskFile task;
  fs::path run_dir;
  TrainingGames games;
  BatchedGame& batch;
  std::vector<std::unique_ptr<AgentLearner>> agents;  // in slot order
  std::vector<int32_t> joint;                         // [game][slot]
  std::vector<uint8_t> live;                          // [game][slot]: the agent's episode goes on
  std::vector<float> final_obs, final_values;
  std::vector<int32_t> expert_now;  // the teacher's moves for the robot at this step
  std::vector<int> truncated_games;

  bool writes() const { return writes_the_folder(ranks); }

  // Every rank takes rank 0's learners, counters and opponent, and learns with the others from
  // now on.
  void join_ranks() {
    if (!ranks) return;
    std::string counters = writes() ? Json{{"iteration", iteration}, {"global_step", global_step}, {"episodes", episodes}}.dump()
                                    : std::string();
    ranks->broadcast(counters, "taking rank 0's counters");
    const Json j = Json::parse(counters);
    iteration = j.at("iteration").get<int64_t>();
    global_step = j.at("global_step").get<int64_t>();
    episodes = j.at("episodes").get<int64_t>();
    for (auto& a : agents) a->learner->join(*ranks, static_cast<uint64_t>(iteration));
    if (games.opponent) {
      std::string robot = writes() ? games.opponent->policy() : std::string();
      ranks->broadcast(robot, "taking rank 0's opponent");
      games.opponent->refresh(robot);
    }
  }

  // The episodes every rank ended in this iteration.
  int64_t episodes_of_all_ranks(int64_t mine) const {
    if (!ranks) return mine;
    double n[1] = {static_cast<double>(mine)};
    ranks->sum(n, "counting the episodes");
    return static_cast<int64_t>(n[0]);
  }

  // The share of the run done at the start of this iteration.
  double progress() const { return static_cast<double>(iteration) / static_cast<double>(iterations); }
  // The teacher's weight in this iteration: train.teach, decayed linearly to teach_floor x teach
  // at teach_until.
  double teach_weight() const {
    if (config.teach <= 0 || config.teach_until <= 0) return 0;
    return config.teach * std::max(config.teach_floor, 1.0 - progress() / config.teach_until);
  }

  // Counters that a checkpoint carries.
  int64_t iteration = 0, global_step = 0, episodes = 0;
  int64_t episodes_now = 0;  // ended on this rank in this iteration
  std::ofstream metrics;

  void open_metrics(uint64_t keep_bytes, bool fresh) {
    const fs::path path = run_dir / run_files::kMetrics;
    if (!fresh) fs::resize_file(path, keep_bytes);  // drop lines written after the checkpoint
    metrics.open(path, fresh ? std::ios::trunc : std::ios::app);
  }

  // Which learners update in this iteration: all of them, or under the alternating schedule
  // (Pinto et al. 2017) the robot for robot_iterations, then the human for human_iterations.
  bool updates(const AgentLearner& a, int64_t it) const {
    if (agents.size() == 1 || config.schedule == "simultaneous") return true;
    const int64_t phase = it % (config.robot_iterations + config.human_iterations);
    return (phase < config.robot_iterations) == (a.agent == Agent::robot);
  }

  void log_episode(int game) {
    ++episodes_now;
    if (!writes()) return;
    const int n = batch.num_agents();
    for (int slot = 0; slot < n; ++slot) {
      AgentLearner& a = *agents[slot];
      const size_t k = static_cast<size_t>(game) * n + slot;
      const double ret = batch.episode_returns()[k];
      a.recent_returns.push_back(ret);
      if (a.recent_returns.size() > kReturnWindow) a.recent_returns.pop_front();
      Json j;
      j["type"] = "episode";
      j["step"] = global_step;
      j["agent"] = a.name();
      j["return"] = ret;
      if (n > 1) j["shaped_return"] = batch.episode_shaped_returns()[k];
      j["length"] = batch.episode_lengths()[game];
      games.describe(game, slot, j);
      metrics << j.dump() << '\n';
    }
  }

  // One rollout of rollout_steps steps in every game, for every agent. Every step of a live
  // episode is a sample of each agent's value; the steps at which it decides are samples of its
  // policy (on an assembly, an agent that is busy or waits for its turn does not decide).
  void collect() {
    const int n = config.num_games, slots = batch.num_agents();
    const int64_t world = world_of(ranks);
    const size_t obs = batch.observation_size(), acts = batch.num_actions();
    const float scale = static_cast<float>(config.reward_scale);
    const bool teaching = teach_weight() > 0;
    for (int t = 0; t < config.rollout_steps; ++t) {
      const size_t first = agents[0]->buffer.at(t, 0);
      if (teaching) games.teacher(expert_now);  // the robot is slot 0
      for (int slot = 0; slot < slots; ++slot) {
        AgentLearner& a = *agents[slot];
        RolloutBuffer& b = a.buffer;
        float* dst = b.observations.data() + first * obs;
        uint8_t* mask = b.masks.data() + first * acts;
        for (int i = 0; i < n; ++i) {
          const size_t k = static_cast<size_t>(i) * slots + slot;
          std::memcpy(dst + i * obs, batch.observations().data() + k * obs, obs * sizeof(float));
          std::memcpy(mask + i * acts, batch.action_masks().data() + k * acts, acts);
          b.decided[first + i] = batch.deciding()[k];
          b.valid[first + i] = live[k];
          b.expert[first + i] = teaching && slot == 0 ? expert_now[i] : -1;
        }
        const std::span<const float> mine(dst, n * obs);
        // A frozen learner is frozen whole: its input normalisation does not move either.
        if (updates(a, iteration)) a.learner->observe(mine, n);
        a.learner->act(mine, std::span<const uint8_t>(mask, n * acts), n, false, a.actions,
                      std::span(b.log_probs).subspan(first, n), std::span(b.values).subspan(first, n));
        for (int i = 0; i < n; ++i) joint[static_cast<size_t>(i) * slots + slot] = a.actions[i];
      }
      batch.step(joint);
      global_step += n * world;
      for (int slot = 0; slot < slots; ++slot) {
        AgentLearner& a = *agents[slot];
        RolloutBuffer& b = a.buffer;
        truncated_games.clear();
        for (int i = 0; i < n; ++i) {
          const size_t k = static_cast<size_t>(i) * slots + slot;
          const bool done = batch.agent_done()[k];
          b.actions[first + i] = a.actions[i];
          b.rewards[first + i] = batch.shaped_rewards()[k] * scale;
          // For this agent the episode ends when it is done or the game ends; a time limit is
          // a truncation unless the agent finished in that very step.
          b.terminated[first + i] = done || batch.terminated()[i];
          b.truncated[first + i] = !b.terminated[first + i] && batch.truncated()[i];
          if (b.truncated[first + i] && b.valid[first + i]) truncated_games.push_back(i);
          live[k] = batch.terminated()[i] || batch.truncated()[i] || (live[k] && !done);
        }
        // Truncation bootstraps from the value of the observation the time limit cut off.
        if (!truncated_games.empty()) {
          const int m = static_cast<int>(truncated_games.size());
          for (int j = 0; j < m; ++j)
            std::memcpy(final_obs.data() + j * obs,
                        batch.final_observations().data() + (static_cast<size_t>(truncated_games[j]) * slots + slot) * obs,
                        obs * sizeof(float));
          a.learner->value(std::span(final_obs).first(m * obs), m, final_values);
          for (int j = 0; j < m; ++j) b.final_values[first + truncated_games[j]] = final_values[j];
        }
      }
      for (int i = 0; i < n; ++i)
        if (batch.terminated()[i] || batch.truncated()[i]) log_episode(i);
    }
    for (int slot = 0; slot < slots; ++slot) {
      AgentLearner& a = *agents[slot];
      for (int i = 0; i < n; ++i)
        std::memcpy(final_obs.data() + i * obs, batch.observations().data() + (static_cast<size_t>(i) * slots + slot) * obs,
                    obs * sizeof(float));
      a.learner->value(final_obs, n, a.buffer.last_values);
    }
  }

  std::string learner_section(const AgentLearner& a) const { return "learner_" + a.name(); }

  void save_checkpoint() {
    if (!writes()) return;
    metrics.flush();
    Json counters;
    counters["iteration"] = iteration;
    counters["global_step"] = global_step;
    counters["episodes"] = episodes;
    counters["world_size"] = world_of(ranks);
    for (const auto& a : agents) counters["recent_returns_" + a->name()] = a->recent_returns;
    counters["metrics_bytes"] = fs::file_size(run_dir / run_files::kMetrics);
    counters["live"] = live;
    Sections sections = {{"trainer", counters.dump()}, {"games", batch.snapshot()}};
    for (const auto& a : agents) {
      sections.emplace_back(learner_section(*a), a->learner->save());
      sections.emplace_back("policy_" + a->name(), a->learner->save_policy());
    }
    if (games.opponent) sections.emplace_back("oracle", games.opponent->policy());
    write_checkpoint(run_dir / run_files::kCheckpoint, sections);
  }

  void load_checkpoint() {
    const fs::path path = run_dir / run_files::kCheckpoint;
    const Sections sections = read_checkpoint(path);
    try {
      const Json counters = Json::parse(section(sections, "trainer", path));
      iteration = counters.at("iteration").get<int64_t>();
      global_step = counters.at("global_step").get<int64_t>();
      episodes = counters.at("episodes").get<int64_t>();
      // An iteration is every rank's batch: another world size would change the run's length.
      const int64_t world = counters.value("world_size", int64_t{1});
      if (world != world_of(ranks))
        throw InputError({path.string(), 0, 0}, fmt::format("the run was checkpointed with {} rank(s), this resume has {}", world, world_of(ranks)),
                         world == 1 ? std::string("rarl train --resume RUN without --nproc or WORLD_SIZE")
                                    : fmt::format("the same world size: --nproc {} (or WORLD_SIZE={})", world, world));
      for (auto& a : agents) {
        for (double r : counters.at("recent_returns_" + a->name())) a->recent_returns.push_back(r);
        a->learner->load(section(sections, learner_section(*a), path));
      }
      live = counters.at("live").get<std::vector<uint8_t>>();
      if (live.size() != joint.size()) throw std::runtime_error("its games do not match this run's");
      batch.restore(section(sections, "games", path));
      if (games.opponent) games.opponent->refresh(section(sections, "oracle", path));
      open_metrics(counters.at("metrics_bytes").get<uint64_t>(), false);
    } catch (const InputError&) {
      throw;
    } catch (const std::exception& e) {
      throw InputError({path.string(), 0, 0}, std::string("the checkpoint does not fit this run: ") + e.what(),
                       "expected the checkpoint of the run in " + run_dir.string());
    }
  }

  void save_policies() {
    if (!writes()) return;
    Sections sections;
    for (const auto& a : agents) sections.emplace_back(run_files::policy_section(a->agent), a->learner->save_policy());
    write_checkpoint(run_dir / run_files::kPolicy, sections);
  }
};

Trainer::Trainer(std::unique_ptr<State> state) : s_(std::move(state)) {}
Trainer::~Trainer() = default;
const TrainConfig& Trainer::config() const { return s_->config; }

Trainer::Trainer(const TrainConfig& config, const TaskFile& task, const fs::path& run_dir, Collective* ranks) {
  const bool writes = writes_the_folder(ranks);
  if (writes && fs::exists(run_dir / run_files::kConfig))
    throw InputError({run_dir.string(), 0, 0}, "already holds a training run",
                     "expected a new folder (--out), or --resume to continue that run");
  s_ = std::make_unique<State>(config, task, run_dir, ranks);  // first: a bad warm start writes nothing
  if (writes) {
    // config.yaml last: it marks the folder as a run, and resume() needs everything before it.
    fs::create_directories(run_dir / "checkpoints");
    write_file_atomic(run_dir / run_files::kTask, to_yaml(task));
    s_->open_metrics(0, true);
    write_file_atomic(run_dir / run_files::kConfig, to_yaml(config));
  }
  s_->join_ranks();
}

std::unique_ptr<Trainer> Trainer::resume(const fs::path& run_dir, Collective* ranks) {
  const RunFolder run = open_run_folder(run_dir);
  auto state = std::make_unique<State>(run.config, run.task, run_dir, ranks);
  // Killed before its first checkpoint: the run starts again from the beginning, which is
  // where a checkpoint would have left it (a run is a function of its config and task).
  if (state->writes()) {
    if (fs::exists(run_dir / run_files::kCheckpoint)) state->load_checkpoint();
    else state->open_metrics(0, true);
  }
  state->join_ranks();
  return std::unique_ptr<Trainer>(new Trainer(std::move(state)));
}

TrainOutcome Trainer::run(const std::function<bool(const TrainProgress&)>& on_progress) {
  State& s = *s_;
  const TrainConfig& c = s.config;
  const int64_t iterations = s.iterations;
  const int64_t batch = c.batch_size() * world_of(s.ranks);  // every rank's
  const auto start = Clock::now();
  const int64_t start_step = s.global_step;
  TrainOutcome outcome;
  while (s.iteration < iterations) {
    const auto t0 = Clock::now();
    const double collective_before = s.ranks ? s.ranks->seconds() : 0.0;
    const double lr = c.anneal_lr ? c.learning_rate * (1.0 - static_cast<double>(s.iteration) / iterations) : c.learning_rate;
    if (s.games.opponent && s.iteration > 0 && s.iteration % c.oracle_every == 0) s.refresh_opponent();
    if (s.games.curriculum) s.games.curriculum(s.progress());
    s.collect();
    s.episodes += s.episodes_of_all_ranks(s.episodes_now);
    s.episodes_now = 0;
    const auto t1 = Clock::now();
    const double teach = s.teach_weight();
    std::vector<std::pair<const AgentLearner*, UpdateStats>> updates;
    for (auto& a : s.agents) {
      if (!s.updates(*a, s.iteration)) continue;  // frozen in this phase: acts, does not learn
      compute_gae(a->buffer, c.gamma, c.gae_lambda);
      updates.emplace_back(a.get(), a->learner->update(a->buffer, lr, a->agent == Agent::robot ? teach : 0.0));
      if (!updates.back().second.finite) outcome.diverged = true;
    }
    const auto t2 = Clock::now();
    if (outcome.diverged) {
      outcome.message = "training stopped at step " + std::to_string(s.global_step) +
                        ": a loss became NaN or infinite; the last good checkpoint is kept";
      break;
    }
    ++s.iteration;
    const double seconds = std::chrono::duration<double>(Clock::now() - t0).count();
    const double sps = static_cast<double>(batch) / std::max(seconds, 1e-9);
    for (const auto& [a, u] : updates) {
      Json j;
      j["type"] = "update";
      j["agent"] = a->name();
      j["iteration"] = s.iteration;
      j["step"] = s.global_step;
      j["losses/policy"] = u.policy_loss;
      j["losses/value"] = u.value_loss;
      j["losses/entropy"] = u.entropy;
      j["losses/approx_kl"] = u.approx_kl;
      j["losses/clip_fraction"] = u.clip_fraction;
      j["losses/explained_variance"] = u.explained_variance;
      if (u.expert_agreement >= 0) {
        j["losses/imitation"] = u.imitation;
        j["charts/expert_agreement"] = u.expert_agreement;
        j["charts/teach_weight"] = teach;
      }
      j["charts/learning_rate"] = lr;
      j["charts/steps_per_second"] = sps;
      j["charts/rollout_seconds"] = std::chrono::duration<double>(t1 - t0).count();
      j["charts/update_seconds"] = std::chrono::duration<double>(t2 - t1).count();
      if (s.ranks) j["charts/collective_seconds"] = s.ranks->seconds() - collective_before;  // all agents' updates
      s.metrics << j.dump() << '\n';
    }
    if (s.iteration % c.checkpoint_every == 0 || s.iteration == iterations) s.save_checkpoint();
    if (on_progress) {
      TrainProgress p;
      p.step = s.global_step;
      p.total_steps = iterations * batch;
      p.iteration = s.iteration;
      p.iterations = iterations;
      p.episodes = s.episodes;
      for (const auto& a : s.agents) {
        const auto& r = a->recent_returns;
        p.mean_return[index_of(a->agent)] = r.empty() ? 0.0 : std::accumulate(r.begin(), r.end(), 0.0) / r.size();
      }
      const double elapsed = std::chrono::duration<double>(Clock::now() - start).count();
      p.steps_per_second = (s.global_step - start_step) / std::max(elapsed, 1e-9);
      p.seconds_left = (p.total_steps - s.global_step) / std::max(p.steps_per_second, 1e-9);
      if (!on_progress(p)) {
        if (s.iteration % c.checkpoint_every != 0 && s.iteration != iterations) s.save_checkpoint();
        outcome.stopped = true;
        break;
      }
    }
  }
  s.metrics.flush();
  outcome.steps = s.global_step;
  if (!outcome.diverged && !outcome.stopped) s.save_policies();
  return outcome;
}

}  // namespace rarl
