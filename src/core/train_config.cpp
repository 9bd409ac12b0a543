#include "core/train_config.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <variant>

#include "util/text_file.hpp"
#include "util/yaml_reader.hpp"

namespace rarl {
namespace {

using Member = std::variant<uint64_t TrainConfig::*, int TrainConfig::*, int64_t TrainConfig::*,
                            double TrainConfig::*, bool TrainConfig::*, std::string TrainConfig::*>;

struct Field {
  const char* key;
  Member member;
  double lo = 0, hi = 0;                // inclusive range for numbers
  std::vector<const char*> choices = {};  // the values a text field may take
};

// The one table of hyperparameters: names, members and valid ranges.
const std::vector<Field>& fields() {
  static const std::vector<Field> f = {
      {"mode", &TrainConfig::mode, 0, 0, {"single", "adversarial"}},
      {"human", &TrainConfig::human},
      {"products", &TrainConfig::products},
      {"generate", &TrainConfig::generate},
      {"teach", &TrainConfig::teach, 0, 1000},
      {"teacher", &TrainConfig::teacher, 0, 0, {"exact", "critical-path", "mixed", "guided", "lookahead", "lookahead2"}},
      {"teach_until", &TrainConfig::teach_until, 0, 1},
      {"teach_floor", &TrainConfig::teach_floor, 0, 1},
      {"teach_states", &TrainConfig::teach_states, 1, 1e10},
      {"curriculum", &TrainConfig::curriculum, 0, 1},
      {"oracle_every", &TrainConfig::oracle_every, 1, 1e9},
      {"oracle_states", &TrainConfig::oracle_states, 1, 1e12},
      {"oracle_noise", &TrainConfig::oracle_noise, 0, 1},
      {"schedule", &TrainConfig::schedule, 0, 0, {"simultaneous", "alternating"}},
      {"robot_iterations", &TrainConfig::robot_iterations, 1, 100000},
      {"human_iterations", &TrainConfig::human_iterations, 1, 100000},
      {"robot_init", &TrainConfig::robot_init},
      {"human_init", &TrainConfig::human_init},
      {"seed", &TrainConfig::seed, 0, 9.2e18},
      {"threads", &TrainConfig::threads, 1, 64},
      {"num_games", &TrainConfig::num_games, 1, 65536},
      {"rollout_steps", &TrainConfig::rollout_steps, 1, 100000},
      {"total_steps", &TrainConfig::total_steps, 1, 1e12},
      {"network", &TrainConfig::network, 0, 0, {"mlp", "cnn", "graph"}},
      {"hidden", &TrainConfig::hidden, 1, 4096},
      {"learning_rate", &TrainConfig::learning_rate, 1e-9, 1},
      {"anneal_lr", &TrainConfig::anneal_lr, 0, 0},
      {"gamma", &TrainConfig::gamma, 0, 1},
      {"gae_lambda", &TrainConfig::gae_lambda, 0, 1},
      {"epochs", &TrainConfig::epochs, 1, 1000},
      {"minibatches", &TrainConfig::minibatches, 1, 1e6},
      {"norm_adv", &TrainConfig::norm_adv, 0, 0},
      {"norm_obs", &TrainConfig::norm_obs, 0, 0},
      {"clip_coef", &TrainConfig::clip_coef, 1e-6, 10},
      {"clip_vloss", &TrainConfig::clip_vloss, 0, 0},
      {"vf_coef", &TrainConfig::vf_coef, 0, 100},
      {"ent_coef", &TrainConfig::ent_coef, 0, 100},
      {"max_grad_norm", &TrainConfig::max_grad_norm, 1e-9, 1e9},
      {"reward_scale", &TrainConfig::reward_scale, 1e-9, 1e6},
      {"exploring_starts", &TrainConfig::exploring_starts, 0, 1},
      {"checkpoint_every", &TrainConfig::checkpoint_every, 1, 1e9},
  };
  return f;
}

const std::vector<std::string>& all_keys() {
  static const std::vector<std::string> keys = [] {
    std::vector<std::string> k = {"train"};
    for (const auto& f : fields()) k.push_back(std::string("train.") + f.key);
    return k;
  }();
  return keys;
}

const YamlSchema& schema() {
  static const YamlSchema s{"config", all_keys(), "train.learning_rate, train.num_games or train.total_steps"};
  return s;
}

std::string range_text(const Field& f, bool integral) {
  return fmt::format("{} from {} to {}", integral ? "an integer" : "a number", f.lo, f.hi);
}

void read_field(const YamlReader& r, const YAML::Node& n, const Field& f, TrainConfig& c) {
  const std::string path = std::string("train.") + f.key;
  std::visit(
      [&](auto member) {
        using T = std::remove_reference_t<decltype(c.*member)>;
        if constexpr (std::is_same_v<T, bool>) {
          c.*member = r.boolean(n, path);
        } else if constexpr (std::is_same_v<T, std::string>) {
          const std::string v = n.IsNull() ? std::string() : r.text(n, path);
          std::vector<std::string> names(f.choices.begin(), f.choices.end());
          if (!names.empty() && std::find(names.begin(), names.end(), v) == names.end())
            r.fail(n, path, path + " is '" + v + "'", "expected " + join_alternatives(names));
          c.*member = v;
        } else if constexpr (std::is_same_v<T, double>) {
          const double v = r.number(n, path);
          if (v < f.lo || v > f.hi) r.fail(n, path, path + " is " + n.Scalar() + ", out of range", "expected " + range_text(f, false));
          c.*member = v;
        } else {
          c.*member = static_cast<T>(r.integer(n, path, static_cast<long long>(f.lo), static_cast<long long>(f.hi),
                                               range_text(f, true)));
        }
      },
      f.member);
}

}  // namespace

TrainConfig train_config_from_text(std::string_view text, const std::string& source, std::span<const Override> overrides) {
  TrainConfig c;
  YAML::Node root(YAML::NodeType::Map);
  if (!text.empty()) {
    check_text(text, source);
    root = parse_yaml_mapping(text, source, schema());
  }
  apply_overrides(root, overrides, schema());
  const YamlReader r(source, overrides, schema());
  r.check_keys(root, "");
  const YAML::Node train = root["train"];
  if (!train.IsDefined()) return c;
  r.expect_map(train, "train");
  for (const auto& f : fields())
    if (const YAML::Node n = train[f.key]; n.IsDefined()) read_field(r, n, f, c);
  if (c.minibatches > c.batch_size())
    r.fail(train["minibatches"], "train.minibatches",
           fmt::format("train.minibatches is {}, more than the {} samples of a rollout", c.minibatches, c.batch_size()),
           "expected at most num_games * rollout_steps");
  if (c.total_steps < c.batch_size())
    r.fail(train["total_steps"], "train.total_steps",
           fmt::format("train.total_steps is {}, less than one rollout of {} steps", c.total_steps, c.batch_size()),
           "expected at least num_games * rollout_steps");
  return c;
}

TrainConfig load_train_config(const std::string& path, std::span<const Override> overrides) {
  if (path.empty()) return train_config_from_text("", "<defaults>", overrides);
  const std::string text = read_text_file(path, "config");
  if (text.empty()) check_text(text, path);  // an empty file is an error, not "defaults"
  return train_config_from_text(text, path, overrides);
}

std::string to_yaml(const TrainConfig& c) {
  std::string out = "train:\n";
  for (const auto& f : fields()) {
    std::visit(
        [&](auto member) {
          using T = std::remove_reference_t<decltype(c.*member)>;
          if constexpr (std::is_same_v<T, bool>)
            out += fmt::format("  {}: {}\n", f.key, (c.*member) ? "true" : "false");
          else if constexpr (std::is_same_v<T, std::string>)
            out += fmt::format("  {}: \"{}\"\n", f.key, c.*member);
          else
            out += fmt::format("  {}: {}\n", f.key, c.*member);
        },
        f.member);
  }
  return out;
}


}  // namespace rarl
