// The training config: defaults, a file, overrides, located errors, and the saved form.
#include <gtest/gtest.h>

#include "core/train_config.hpp"
#include "kinds/grid/grid_loader.hpp"
#include "test_tasks.hpp"
#include "util/input_error.hpp"

namespace rarl {
namespace {

TEST(TrainConfig, FileAndOverrides) {
  const TrainConfig c = train_config_from_text("train:\n  num_games: 8\n  anneal_lr: false\n  network: cnn\n", "c.yaml",
                                               std::vector<Override>{{"train.learning_rate", "0.01"}});
  EXPECT_EQ(c.num_games, 8);
  EXPECT_FALSE(c.anneal_lr);
  EXPECT_EQ(c.network, "cnn");
  EXPECT_DOUBLE_EQ(c.learning_rate, 0.01);
  EXPECT_EQ(c.epochs, TrainConfig{}.epochs);
}

TEST(TrainConfig, SavedFormReadsBackEqual) {
  TrainConfig c;
  c.seed = 42;
  c.gamma = 0.975;
  c.clip_vloss = false;
  c.total_steps = 123456;
  EXPECT_EQ(train_config_from_text(to_yaml(c), "saved", {}), c);
}

TEST(TrainConfig, ErrorsAreLocated) {
  auto error = [](const std::string& text, std::vector<Override> o = {}) -> std::string {
    try {
      train_config_from_text(text, "c.yaml", o);
    } catch (const InputError& e) {
      return e.what();
    }
    return "no error";
  };
  EXPECT_EQ(error("train:\n  lerning_rate: 0.1\n"),
            "c.yaml:2:3: unknown key 'lerning_rate' in train; did you mean 'learning_rate'? (expected one of "
            "mode, human, products, generate, teach, teacher, teach_until, teach_floor, teach_states, curriculum, oracle_every, oracle_states, oracle_noise, schedule, robot_iterations, human_iterations, robot_init, human_init, seed, threads, num_games, rollout_steps, total_steps, network, hidden, learning_rate, anneal_lr, "
            "gamma, gae_lambda, epochs, minibatches, norm_adv, norm_obs, clip_coef, clip_vloss, vf_coef, ent_coef, "
            "max_grad_norm, reward_scale, exploring_starts or checkpoint_every)");
  EXPECT_NE(error("train:\n  gamma: 1.5\n").find("c.yaml:2:10: train.gamma is 1.5, out of range"), std::string::npos);
  EXPECT_NE(error("train:\n  network: rnn\n").find("expected mlp, cnn or graph"), std::string::npos);
  EXPECT_NE(error("train:\n  anneal_lr: maybe\n").find("expected true or false"), std::string::npos);
  EXPECT_NE(error("", {{"train.num_games", "0"}}).find("--set train.num_games=0"), std::string::npos);
  EXPECT_NE(error("", {{"train.epoch", "3"}}).find("did you mean 'train.epochs'"), std::string::npos);
  EXPECT_NE(error("train:\n  total_steps: 10\n").find("less than one rollout"), std::string::npos);
}

TEST(TaskWriter, EveryTaskReadsBackEqual) {
  for (const GridTask& t : {builtin_grid_task(), testing::task_from(testing::kRoom), testing::task_from(testing::kCorridor),
                        load_grid_file(RARL_TEST_SOURCE_DIR "/tasks/gearbox.yaml")})
    EXPECT_EQ(load_grid_text(to_yaml(t), "written"), t) << to_yaml(t);
}

}  // namespace
}  // namespace rarl
