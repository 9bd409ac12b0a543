#include "rl/trainer.hpp"

#include <chrono>
#include <cstring>
#include <deque>
#include <fstream>
#include <numeric>

#include <nlohmann/json.hpp>

#include "game/vec_game.hpp"
#include "rl/checkpoint.hpp"
#include "rl/learner.hpp"
#include "rl/rollout_buffer.hpp"
#include "task/task_loader.hpp"
#include "util/atomic_file.hpp"
#include "util/input_error.hpp"

namespace rarl {

namespace fs = std::filesystem;
using Json = nlohmann::ordered_json;
using Clock = std::chrono::steady_clock;

constexpr size_t kReturnWindow = 50;

struct Trainer::State {
  State(const TrainConfig& c, const Task& t, fs::path dir)
      : config(c),
        task(t),
        run_dir(std::move(dir)),
        games(task, Mode::single, c.num_games),
        learner(c, {kNumChannels, task.rows, task.cols}),
        buffer(c.rollout_steps, c.num_games, games.observation_size()),
        actions(c.num_games),
        final_obs(static_cast<size_t>(c.num_games) * games.observation_size()),
        final_values(c.num_games) {
    games.set_exploring_starts(c.exploring_starts, c.seed);
    games.reset();
  }

  TrainConfig config;
  Task task;
  fs::path run_dir;
  VecGame games;
  Learner learner;
  RolloutBuffer buffer;
  std::vector<Action> actions;
  std::vector<float> final_obs, final_values;
  std::vector<int> truncated_games;

  // Counters that a checkpoint carries.
  int64_t iteration = 0, global_step = 0, episodes = 0;
  std::deque<double> recent_returns;
  std::ofstream metrics;

  void open_metrics(uint64_t keep_bytes, bool fresh) {
    const fs::path path = run_dir / run_files::kMetrics;
    if (!fresh) fs::resize_file(path, keep_bytes);  // drop lines written after the checkpoint
    metrics.open(path, fresh ? std::ios::trunc : std::ios::app);
  }

  void log_episode(int game) {
    const double ret = games.episode_returns()[game];
    ++episodes;
    recent_returns.push_back(ret);
    if (recent_returns.size() > kReturnWindow) recent_returns.pop_front();
    Json j;
    j["type"] = "episode";
    j["step"] = global_step;
    j["agent"] = "robot";
    j["return"] = ret;
    j["length"] = games.episode_lengths()[game];
    j["terminal"] = games.episode_terminals()[game];
    metrics << j.dump() << '\n';
  }

  // One rollout of rollout_steps time steps in every game.
  void collect() {
    const int n = config.num_games;
    const size_t obs = games.observation_size();
    const float scale = static_cast<float>(config.reward_scale);
    for (int t = 0; t < config.rollout_steps; ++t) {
      const size_t first = buffer.at(t, 0);
      std::memcpy(buffer.observations.data() + first * obs, games.observations().data(), n * obs * sizeof(float));
      learner.observe(games.observations(), n);
      learner.act(games.observations(), n, false, actions,
                  std::span(buffer.log_probs).subspan(first, n), std::span(buffer.values).subspan(first, n));
      games.step(actions);
      global_step += n;
      truncated_games.clear();
      for (int i = 0; i < n; ++i) {
        buffer.actions[first + i] = static_cast<int64_t>(actions[i]);
        buffer.rewards[first + i] = games.shaped_rewards()[i] * scale;
        buffer.terminated[first + i] = games.terminated()[i];
        buffer.truncated[first + i] = games.truncated()[i];
        if (games.truncated()[i]) truncated_games.push_back(i);
        if (games.terminated()[i] || games.truncated()[i]) log_episode(i);
      }
      // Truncation bootstraps from the value of the observation the time limit cut off.
      if (!truncated_games.empty()) {
        const int k = static_cast<int>(truncated_games.size());
        for (int j = 0; j < k; ++j)
          std::memcpy(final_obs.data() + j * obs, games.final_observations().data() + truncated_games[j] * obs,
                      obs * sizeof(float));
        learner.value(std::span(final_obs).first(k * obs), k, final_values);
        for (int j = 0; j < k; ++j) buffer.final_values[first + truncated_games[j]] = final_values[j];
      }
    }
    learner.value(games.observations(), n, buffer.last_values);
  }

  void save_checkpoint() {
    metrics.flush();
    Json counters;
    counters["iteration"] = iteration;
    counters["global_step"] = global_step;
    counters["episodes"] = episodes;
    counters["recent_returns"] = recent_returns;
    counters["metrics_bytes"] = fs::file_size(run_dir / run_files::kMetrics);
    write_checkpoint(run_dir / run_files::kCheckpoint,
                     {{"trainer", counters.dump()}, {"learner", learner.save()}, {"games", games.snapshot()}});
  }

  void load_checkpoint() {
    const fs::path path = run_dir / run_files::kCheckpoint;
    const Sections sections = read_checkpoint(path);
    try {
      const Json counters = Json::parse(section(sections, "trainer", path));
      iteration = counters.at("iteration").get<int64_t>();
      global_step = counters.at("global_step").get<int64_t>();
      episodes = counters.at("episodes").get<int64_t>();
      for (double r : counters.at("recent_returns")) recent_returns.push_back(r);
      learner.load(section(sections, "learner", path));
      games.restore(section(sections, "games", path));
      open_metrics(counters.at("metrics_bytes").get<uint64_t>(), false);
    } catch (const InputError&) {
      throw;
    } catch (const std::exception& e) {
      throw InputError({path.string(), 0, 0}, std::string("the checkpoint does not fit this run: ") + e.what(),
                       "expected the checkpoint of the run in " + run_dir.string());
    }
  }
};

Trainer::Trainer(std::unique_ptr<State> state) : s_(std::move(state)) {}
Trainer::~Trainer() = default;
const TrainConfig& Trainer::config() const { return s_->config; }

Trainer::Trainer(const TrainConfig& config, const Task& task, const fs::path& run_dir) {
  if (fs::exists(run_dir / run_files::kConfig))
    throw InputError({run_dir.string(), 0, 0}, "already holds a training run",
                     "expected a new folder (--out), or --resume to continue that run");
  fs::create_directories(run_dir / "checkpoints");
  write_file_atomic(run_dir / run_files::kConfig, to_yaml(config));
  write_file_atomic(run_dir / run_files::kTask, to_yaml(task));
  s_ = std::make_unique<State>(config, task, run_dir);
  s_->open_metrics(0, true);
}

void run_files::require_run(const fs::path& run_dir) {
  if (!fs::exists(run_dir / kConfig))
    throw InputError({run_dir.string(), 0, 0}, "is not a training run (it has no config.yaml)",
                     "expected the folder a `rarl train` wrote");
}

std::unique_ptr<Trainer> Trainer::resume(const fs::path& run_dir) {
  run_files::require_run(run_dir);
  const TrainConfig config = load_train_config((run_dir / run_files::kConfig).string(), {});
  const Task task = load_task_file((run_dir / run_files::kTask).string());
  auto state = std::make_unique<State>(config, task, run_dir);
  state->load_checkpoint();
  return std::unique_ptr<Trainer>(new Trainer(std::move(state)));
}

TrainOutcome Trainer::run(const std::function<bool(const TrainProgress&)>& on_progress) {
  State& s = *s_;
  const TrainConfig& c = s.config;
  const int64_t iterations = c.iterations();
  const auto start = Clock::now();
  const int64_t start_step = s.global_step;
  TrainOutcome outcome;
  while (s.iteration < iterations) {
    const auto t0 = Clock::now();
    const double lr = c.anneal_lr ? c.learning_rate * (1.0 - static_cast<double>(s.iteration) / iterations) : c.learning_rate;
    s.collect();
    const auto t1 = Clock::now();
    compute_gae(s.buffer, c.gamma, c.gae_lambda);
    const UpdateStats u = s.learner.update(s.buffer, lr);
    const auto t2 = Clock::now();
    if (!u.finite) {
      outcome.diverged = true;
      outcome.message = "training stopped at step " + std::to_string(s.global_step) +
                        ": a loss became NaN or infinite; the last good checkpoint is kept";
      break;
    }
    ++s.iteration;
    const double seconds = std::chrono::duration<double>(Clock::now() - t0).count();
    const double sps = static_cast<double>(c.batch_size()) / std::max(seconds, 1e-9);
    Json j;
    j["type"] = "update";
    j["iteration"] = s.iteration;
    j["step"] = s.global_step;
    j["losses/policy"] = u.policy_loss;
    j["losses/value"] = u.value_loss;
    j["losses/entropy"] = u.entropy;
    j["losses/approx_kl"] = u.approx_kl;
    j["losses/clip_fraction"] = u.clip_fraction;
    j["losses/explained_variance"] = u.explained_variance;
    j["charts/learning_rate"] = lr;
    j["charts/steps_per_second"] = sps;
    j["charts/rollout_seconds"] = std::chrono::duration<double>(t1 - t0).count();
    j["charts/update_seconds"] = std::chrono::duration<double>(t2 - t1).count();
    s.metrics << j.dump() << '\n';
    if (s.iteration % c.checkpoint_every == 0 || s.iteration == iterations) s.save_checkpoint();
    if (on_progress) {
      TrainProgress p;
      p.step = s.global_step;
      p.total_steps = iterations * c.batch_size();
      p.iteration = s.iteration;
      p.iterations = iterations;
      p.episodes = s.episodes;
      p.mean_return = s.recent_returns.empty()
                          ? 0.0
                          : std::accumulate(s.recent_returns.begin(), s.recent_returns.end(), 0.0) / s.recent_returns.size();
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
  if (!outcome.diverged && !outcome.stopped)
    write_checkpoint(s.run_dir / run_files::kPolicy, {{"policy", s.learner.save_policy()}});
  return outcome;
}

}  // namespace rarl
