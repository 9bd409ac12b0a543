// The learner's network and maths: the only translation unit that includes libtorch, built into
// the plugin librarl_torch.so (learner.hpp says why).
#include "rl/learner.hpp"
#include "util/fnv1a.hpp"

#include <malloc.h>

#include <algorithm>
#include <cmath>
#include <mutex>
#include <sstream>
#include <stdexcept>

#include "rl/input_moments.hpp"
#include "rl/ppo_loss.hpp"

namespace rarl {

// An illegal action's logit becomes so low that its probability is exactly 0: a finite value,
// so that 0 * log p in the entropy stays 0 rather than NaN.
constexpr double kIllegalLogit = -1e8;

torch::Tensor masked_log_softmax(const torch::Tensor& logits, const torch::Tensor& legal) {
  return torch::log_softmax(legal.defined() ? logits.masked_fill(legal.logical_not(), kIllegalLogit) : logits, -1);
}

torch::Tensor entropy_of(const torch::Tensor& log_probs) { return -(log_probs.exp() * log_probs).sum(-1); }

PpoLoss ppo_loss(const torch::Tensor& new_log_probs, const torch::Tensor& old_log_probs,
                 const torch::Tensor& advantages, const torch::Tensor& new_values,
                 const torch::Tensor& old_values, const torch::Tensor& returns,
                 const torch::Tensor& entropy, const TrainConfig& c, const torch::Tensor& decided) {
  const auto average = [&](const torch::Tensor& x) {
    return decided.defined() ? (x * decided).sum() / decided.sum().clamp_min(1) : x.mean();
  };
  PpoLoss l;
  const torch::Tensor log_ratio = new_log_probs - old_log_probs;
  const torch::Tensor ratio = log_ratio.exp();
  const torch::Tensor surrogate = -advantages * ratio;
  const torch::Tensor clipped = -advantages * torch::clamp(ratio, 1 - c.clip_coef, 1 + c.clip_coef);
  l.policy = average(torch::max(surrogate, clipped));
  const torch::Tensor error = (new_values - returns).pow(2);
  if (c.clip_vloss) {
    const torch::Tensor v_clipped = old_values + torch::clamp(new_values - old_values, -c.clip_coef, c.clip_coef);
    l.value = 0.5 * torch::max(error, (v_clipped - returns).pow(2)).mean();
  } else {
    l.value = 0.5 * error.mean();
  }
  l.entropy = average(entropy);
  l.total = l.policy - c.ent_coef * l.entropy + c.vf_coef * l.value;
  {
    torch::NoGradGuard no_grad;
    l.approx_kl = average((ratio - 1) - log_ratio);
    l.clip_fraction = average(((ratio - 1).abs() > c.clip_coef).to(torch::kFloat));
  }
  return l;
}

namespace {

// Orthogonal weights with the given gain (a layer without bias).
template <class Module>
Module init_weight(Module m, double gain) {
  torch::NoGradGuard no_grad;
  torch::nn::init::orthogonal_(m->weight, gain);
  return m;
}

// Orthogonal weights with the given gain and zero biases, as CleanRL's layer_init.
template <class Module>
Module init(Module m, double gain) {
  torch::NoGradGuard no_grad;
  torch::nn::init::orthogonal_(m->weight, gain);
  torch::nn::init::zeros_(m->bias);
  return m;
}

torch::nn::Sequential mlp_body(int in, int hidden) {
  const double g = std::sqrt(2.0);
  return torch::nn::Sequential(init(torch::nn::Linear(in, hidden), g), torch::nn::Tanh(),
                               init(torch::nn::Linear(hidden, hidden), g), torch::nn::Tanh());
}

torch::nn::Sequential cnn_body(ObservationShape s, int hidden) {
  const double g = std::sqrt(2.0);
  using torch::nn::Conv2dOptions;
  return torch::nn::Sequential(
      init(torch::nn::Conv2d(Conv2dOptions(s.channels, 16, 3).padding(1)), g), torch::nn::ReLU(),
      init(torch::nn::Conv2d(Conv2dOptions(16, 32, 3).padding(1)), g), torch::nn::ReLU(), torch::nn::Flatten(),
      init(torch::nn::Linear(32 * s.rows * s.cols, hidden), g), torch::nn::ReLU());
}

// What the learner asks of its network, whichever it is: logits and values together, apart,
// and the running input statistics (a network that normalises its input keeps them).
struct PolicyNet : torch::nn::Module {
  virtual std::pair<torch::Tensor, torch::Tensor> forward(const torch::Tensor& flat) = 0;
  virtual torch::Tensor logits(const torch::Tensor& flat) { return forward(flat).first; }
  virtual torch::Tensor values(const torch::Tensor& flat) { return forward(flat).second; }
  // The running input statistics updated with n observations of these means and variances.
  virtual void merge_moments(double, std::span<const double>, std::span<const double>) {}
  // Whether it keeps running input statistics (merge_moments does something).
  virtual bool normalises() const { return false; }
};

// Actor and critic. The MLP keeps them apart, as CleanRL's ppo.py; the CNN shares its
// convolutional body, as CleanRL's Atari agent.
struct ActorCriticImpl : PolicyNet {
  ActorCriticImpl(const TrainConfig& c, ObservationShape s, int num_actions)
      : shape(s), cnn(c.network == "cnn"), norm_obs(c.norm_obs) {
    obs_mean = register_buffer("obs_mean", torch::zeros({s.size()}));
    obs_var = register_buffer("obs_var", torch::ones({s.size()}));
    obs_count = register_buffer("obs_count", torch::zeros({1}, torch::kDouble));
    if (cnn) {
      actor_body = register_module("body", cnn_body(s, c.hidden));
      critic_body = actor_body;
    } else {
      actor_body = register_module("actor_body", mlp_body(s.size(), c.hidden));
      critic_body = register_module("critic_body", mlp_body(s.size(), c.hidden));
    }
    actor_head = register_module("actor_head", init(torch::nn::Linear(c.hidden, num_actions), 0.01));
    critic_head = register_module("critic_head", init(torch::nn::Linear(c.hidden, 1), 1.0));
    if (!cnn && norm_obs && !s.varying.empty() && static_cast<int>(s.varying.size()) < s.size())
      varying = torch::tensor(std::vector<int64_t>(s.varying.begin(), s.varying.end()), torch::kLong);
  }

  // Running observation normalisation: constant inputs (the obstacle and terminal channels)
  // fall to zero and the few cells that tell states apart stand out (rl/input_moments.hpp).
  bool normalises() const override { return norm_obs; }

  void merge_moments(double n, std::span<const double> batch_mean, std::span<const double> batch_var) override {
    rarl::merge_moments(*obs_count.data_ptr<double>(), {obs_mean.data_ptr<float>(), static_cast<size_t>(obs_mean.numel())},
                        {obs_var.data_ptr<float>(), static_cast<size_t>(obs_var.numel())}, n, batch_mean, batch_var);
  }

  torch::Tensor shaped(const torch::Tensor& flat) const {
    // An input that never varied in training carries nothing the network learned: it maps to 0
    // (rather than to +-10, which an unseen value would otherwise become).
    const torch::Tensor scale = torch::where(obs_var > 1e-6, torch::rsqrt(obs_var + 1e-8), torch::zeros_like(obs_var));
    const torch::Tensor x = norm_obs ? torch::clamp((flat - obs_mean) * scale, -10, 10) : flat;
    return cnn ? x.view({x.size(0), shape.channels, shape.rows, shape.cols}) : x;
  }

  // Once the statistics have seen a batch, an entry that never varies has variance 0 and reaches
  // the network as exactly 0: the first layer then reads the varying entries alone.
  bool reads_varying_only() const { return varying.defined() && obs_count.item<double>() > 0; }

  torch::Tensor shaped_varying(const torch::Tensor& flat) const {
    const torch::Tensor var = obs_var.index_select(0, varying);
    const torch::Tensor scale = torch::where(var > 1e-6, torch::rsqrt(var + 1e-8), torch::zeros_like(var));
    return torch::clamp((flat.index_select(1, varying) - obs_mean.index_select(0, varying)) * scale, -10, 10);
  }

  // The MLP body (Linear, Tanh, Linear, Tanh) on the varying entries: the first layer's weight
  // keeps every column, so checkpoints and the optimiser's state are those of the full network.
  torch::Tensor mlp_varying(const torch::nn::Sequential& body, const torch::Tensor& x) const {
    const auto& first = body->at<torch::nn::LinearImpl>(0);
    const torch::Tensor h = torch::tanh(torch::addmm(first.bias, x, first.weight.index_select(1, varying).t()));
    const auto& second = body->at<torch::nn::LinearImpl>(2);
    return torch::tanh(torch::addmm(second.bias, h, second.weight.t()));
  }

  // Logits and values together (the CNN computes its body once).
  std::pair<torch::Tensor, torch::Tensor> forward(const torch::Tensor& flat) override {
    if (reads_varying_only()) {
      const torch::Tensor x = shaped_varying(flat);
      return {actor_head->forward(mlp_varying(actor_body, x)), critic_head->forward(mlp_varying(critic_body, x)).squeeze(-1)};
    }
    const torch::Tensor x = shaped(flat);
    const torch::Tensor a = actor_body->forward(x);
    const torch::Tensor v = cnn ? a : critic_body->forward(x);
    return {actor_head->forward(a), critic_head->forward(v).squeeze(-1)};
  }

  torch::Tensor logits(const torch::Tensor& flat) override {
    if (reads_varying_only()) return actor_head->forward(mlp_varying(actor_body, shaped_varying(flat)));
    return actor_head->forward(actor_body->forward(shaped(flat)));
  }
  torch::Tensor values(const torch::Tensor& flat) override {
    if (reads_varying_only()) return critic_head->forward(mlp_varying(critic_body, shaped_varying(flat))).squeeze(-1);
    return critic_head->forward(critic_body->forward(shaped(flat))).squeeze(-1);
  }

  ObservationShape shape;
  bool cnn, norm_obs;
  torch::Tensor obs_mean, obs_var, obs_count;
  torch::Tensor varying;  // int64 indices; undefined: the network reads every entry
  torch::nn::Sequential actor_body{nullptr}, critic_body{nullptr};
  torch::nn::Linear actor_head{nullptr}, critic_head{nullptr};
};

// The graph policy (train.network: graph; L2D's shape, for assemblies): each operation's
// features (its observation row, what the task says of it, the globals) encoded by one layer
// shared by every operation, then rounds of messages along the precedence arcs, both ways
// (the mean over predecessors and over successors, and the mean over all operations), each
// round's weights shared by every operation. Per operation, the logits of its start, rework and
// hold; from the pooled embedding (mean and max over operations, with the globals) the logits
// of the actions of no operation (the assembly's wait and await) and the critic. No weight
// depends on the number of operations, so one network runs on a product of any size, and
// renumbering the operations permutes its logits and nothing else.
struct GraphNetImpl : PolicyNet {
  static constexpr int kRounds = 3;

  GraphNetImpl(const TrainConfig& c, const GraphInput& g) : graph(g) {
    const double gain = std::sqrt(2.0);
    const int H = c.hidden, in = g.node_features + g.static_features + g.global_features;
    const int64_t P = static_cast<int64_t>(g.products.size()), N = g.nodes;
    statics = torch::zeros({P, N, g.static_features});
    valid = torch::zeros({P, N, 1});
    inv_out = torch::ones({P, N, 1});
    inv_in = torch::ones({P, N, 1});
    for (int64_t p = 0; p < P; ++p) {
      const GraphProduct& q = g.products[p];
      statics[p].copy_(torch::from_blob(const_cast<float*>(q.statics.data()), {N, g.static_features}, torch::kFloat));
      valid[p].slice(0, 0, q.nodes).fill_(1);
      std::vector<float> out(N, 0), in_(N, 0);
      for (size_t e = 0; e < q.from.size(); ++e) ++out[q.from[e]], ++in_[q.to[e]];
      for (int64_t x = 0; x < N; ++x) {
        inv_out[p][x][0] = 1.0f / std::max(1.0f, out[x]);
        inv_in[p][x][0] = 1.0f / std::max(1.0f, in_[x]);
      }
    }
    encoder = register_module("encoder", init(torch::nn::Linear(in, H), gain));
    // Each round: one layer over (self, predecessors, successors) per operation, plus one over the
    // mean of all operations computed once per product and added to each (a quarter of the
    // arithmetic of concatenating it to every operation's input).
    for (int r = 0; r < kRounds; ++r) {
      rounds.push_back(register_module("round" + std::to_string(r), init(torch::nn::Linear(3 * H, H), gain)));
      overall.push_back(register_module("overall" + std::to_string(r),
                                        init_weight(torch::nn::Linear(torch::nn::LinearOptions(H, H).bias(false)), gain)));
    }
    node_head = register_module("node_head", init(torch::nn::Linear(H, g.actions_per_node), 0.01));
    actor_pool = register_module("actor_pool", init(torch::nn::Linear(2 * H + g.global_features, H), gain));
    wait_head = register_module("wait_head", init(torch::nn::Linear(H, g.global_actions), 0.01));
    critic_pool = register_module("critic_pool", init(torch::nn::Linear(2 * H + g.global_features, H), gain));
    critic_head = register_module("critic_head", init(torch::nn::Linear(H, 1), 1.0));
  }

  // The arcs of B rows' products as indices into their [B * N] stacked operations.
  std::pair<torch::Tensor, torch::Tensor> arcs_of(const std::vector<int64_t>& product) const {
    std::vector<int64_t> from, to;
    const int64_t N = graph.nodes;
    for (size_t b = 0; b < product.size(); ++b) {
      const GraphProduct& q = graph.products[product[b]];
      for (size_t e = 0; e < q.from.size(); ++e) {
        from.push_back(static_cast<int64_t>(b) * N + q.from[e]);
        to.push_back(static_cast<int64_t>(b) * N + q.to[e]);
      }
    }
    return {torch::tensor(from, torch::kLong), torch::tensor(to, torch::kLong)};
  }

  std::pair<torch::Tensor, torch::Tensor> forward(const torch::Tensor& flat) override {
    const int64_t B = flat.size(0), N = graph.nodes, F = graph.node_features, G = graph.global_features;
    // Each row's product: its index after the globals when the batch mixes several.
    std::vector<int64_t> product(B, 0);
    if (graph.indexed()) {
      const torch::Tensor ids = flat.select(1, N * F + G).contiguous();
      const float* id = ids.data_ptr<float>();
      for (int64_t b = 0; b < B; ++b)
        product[b] = std::clamp<int64_t>(std::lround(id[b]), 0, static_cast<int64_t>(graph.products.size()) - 1);
    }
    const torch::Tensor rows = torch::tensor(product, torch::kLong);
    const auto per_row = [&](const torch::Tensor& t) { return t.index_select(0, rows); };
    const torch::Tensor nodes = flat.slice(1, 0, N * F).view({B, N, F});
    const torch::Tensor globals = flat.slice(1, N * F, N * F + G);
    const torch::Tensor is_node = per_row(valid), count = is_node.sum(1).clamp_min(1);  // [B, N, 1], [B, 1]
    const torch::Tensor x = torch::cat({nodes, per_row(statics), globals.unsqueeze(1).expand({B, N, G})}, 2);
    torch::Tensor h = torch::tanh(encoder->forward(x)) * is_node;
    const auto [from, to] = arcs_of(product);
    const torch::Tensor in_succ = per_row(inv_out), in_pred = per_row(inv_in);
    for (size_t r = 0; r < rounds.size(); ++r) {
      const int64_t H = h.size(2);
      const torch::Tensor stacked = h.reshape({B * N, H});
      torch::Tensor from_succ = torch::zeros_like(stacked), from_pred = torch::zeros_like(stacked);
      if (from.size(0) > 0) {
        from_succ = from_succ.index_add(0, from, stacked.index_select(0, to));
        from_pred = from_pred.index_add(0, to, stacked.index_select(0, from));
      }
      const torch::Tensor everyone = overall[r]->forward(h.sum(1) / count).unsqueeze(1);  // [B, 1, H]
      const torch::Tensor m = torch::cat({h, from_pred.view({B, N, H}) * in_pred, from_succ.view({B, N, H}) * in_succ}, 2);
      h = (h + torch::tanh(rounds[r]->forward(m) + everyone)) * is_node;
    }
    // [B, N, verbs] -> [B, verbs * N]: the action space lays out every start, then every rework, then every hold.
    const torch::Tensor per_node = node_head->forward(h).permute({0, 2, 1}).reshape({B, N * graph.actions_per_node});
    // Padding rows out of the max: every real row is above -(1 + kRounds) (sums of tanh).
    const torch::Tensor largest = std::get<0>(h.masked_fill(is_node.logical_not(), -1e9).max(1));
    const torch::Tensor pooled = torch::cat({h.sum(1) / count, largest, globals}, 1);
    const torch::Tensor wait = wait_head->forward(torch::tanh(actor_pool->forward(pooled)));
    const torch::Tensor value = critic_head->forward(torch::tanh(critic_pool->forward(pooled))).squeeze(-1);
    return {torch::cat({wait, per_node}, 1), value};
  }

  GraphInput graph;
  torch::Tensor statics, valid, inv_out, inv_in;  // [products, N, ...]
  torch::nn::Linear encoder{nullptr}, node_head{nullptr}, actor_pool{nullptr}, wait_head{nullptr}, critic_pool{nullptr},
      critic_head{nullptr};
  std::vector<torch::nn::Linear> rounds, overall;
};

// A torch-owned copy: torch's kernels split reductions by the alignment of their data, so
// computing on views of our own buffers would make equal runs differ in the last bits.
torch::Tensor copy_floats(std::span<const float> data, std::vector<int64_t> shape) {
  return torch::from_blob(const_cast<float*>(data.data()), shape, torch::kFloat).clone();
}

// The masks as a bool tensor; undefined where every action is legal (the grid's agents), which
// skips the masking altogether.
torch::Tensor legal_of(std::span<const uint8_t> masks, int64_t n, int64_t actions) {
  if (std::all_of(masks.begin(), masks.end(), [](uint8_t m) { return m != 0; })) return {};
  return torch::from_blob(const_cast<uint8_t*>(masks.data()), {n, actions}, torch::kUInt8).to(torch::kBool);
}

}  // namespace

// torch's weight initialisation draws from its global generator: seeding it and building the
// network must not interleave with another learner being built on another thread.
static std::mutex global_generator_mutex;

static std::shared_ptr<PolicyNet> seeded_network(const TrainConfig& c, ObservationShape s, int num_actions) {
  std::lock_guard lock(global_generator_mutex);
  torch::manual_seed(c.seed);
  if (c.network == "graph") {
    if (!s.graph) throw std::runtime_error("a graph network needs the task's graph (train.network: graph is for assemblies)");
    if (s.graph->global_actions + s.graph->nodes * s.graph->actions_per_node != num_actions || s.graph->products.empty())
      throw std::runtime_error("the graph's actions do not make the task's action space");
    return std::make_shared<GraphNetImpl>(c, *s.graph);
  }
  return std::make_shared<ActorCriticImpl>(c, s, num_actions);
}

class TorchLearner final : public Learner {
 public:
  TorchLearner(const TrainConfig& config, ObservationShape shape, int num_actions);
  ~TorchLearner() override;

  void act(std::span<const float> observations, std::span<const uint8_t> masks, int n, bool greedy,
           std::span<int32_t> actions, std::span<float> log_probs, std::span<float> values) override;
  void value(std::span<const float> observations, int n, std::span<float> values) override;
  void observe(std::span<const float> observations, int n) override;
  int32_t greedy_action(std::span<const float> observation, std::span<const uint8_t> mask) override;
  Decision decide(std::span<const float> observation, std::span<const uint8_t> mask) override;
  std::vector<float> probabilities(std::span<const float> observation, std::span<const uint8_t> mask) override;
  int num_actions() const override;
  int observation_size() const override;
  UpdateStats update(const RolloutBuffer& buffer, double learning_rate, double teach) override;
  void join(Collective& ranks, uint64_t stream) override;
  std::string save() const override;
  void load(std::string_view bytes) override;
  std::string save_policy() const override;
  void load_policy(std::string_view bytes) override;
  std::unique_ptr<Policy> copy() const override;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

struct TorchLearner::Impl {
  Impl(const TrainConfig& c, ObservationShape s, int actions)
      : config(c),
        shape(s),
        num_actions(actions),
        generator(at::detail::createCPUGenerator(c.seed)),
        net(seeded_network(c, s, actions)),
        optimizer(net->parameters(), torch::optim::AdamOptions(c.learning_rate).eps(1e-5)) {}

  TrainConfig config;
  ObservationShape shape;
  int num_actions;
  at::Generator generator;
  std::shared_ptr<PolicyNet> net;
  torch::optim::Adam optimizer;

  // The gradient clipping and Adam's step of torch::optim::Adam (whose state it keeps, so a
  // checkpoint is the same), in plain loops over each parameter's floats, skipping the entries
  // with no gradient and no moments, which Adam leaves as they are: most of the grid MLP's
  // first-layer weights, those of inputs that never vary. libtorch's own walk every entry of the
  // dozen tensors one operation at a time: 267 us of a 1.75 ms minibatch step on the grid's MLP
  // (clipping 72, Adam 195); measured beside it, an update took 23.2 ms against 26.3.
  void clip_and_step(double max_norm) {
    auto& group = optimizer.param_groups().at(0);
    const auto& o = static_cast<const torch::optim::AdamOptions&>(group.options());
    double squares = 0;
    for (const auto& p : group.params()) {
      if (!p.grad().defined()) continue;
      const torch::Tensor g = p.grad().contiguous();
      const float* v = g.data_ptr<float>();
      float lanes[8] = {0, 0, 0, 0, 0, 0, 0, 0};  // independent sums, so the loop vectorises
      const int64_t n = g.numel();
      int64_t i = 0;
      for (; i + 8 <= n; i += 8)
        for (int k = 0; k < 8; ++k) lanes[k] += v[i + k] * v[i + k];
      for (; i < n; ++i) lanes[0] += v[i] * v[i];
      for (float l : lanes) squares += l;
    }
    const double clip = max_norm / (std::sqrt(squares) + 1e-6);
    const float scale = clip < 1 ? static_cast<float>(clip) : 1.0f;
    const double beta1 = std::get<0>(o.betas()), beta2 = std::get<1>(o.betas());
    const float b1 = static_cast<float>(beta1), b2 = static_cast<float>(beta2), eps = static_cast<float>(o.eps());
    for (auto& p : group.params()) {
      if (!p.grad().defined()) continue;
      auto& slot = optimizer.state()[c10::guts::to_string(p.unsafeGetTensorImpl())];
      if (!slot) {
        auto fresh = std::make_unique<torch::optim::AdamParamState>();
        fresh->exp_avg(torch::zeros_like(p, torch::MemoryFormat::Preserve));
        fresh->exp_avg_sq(torch::zeros_like(p, torch::MemoryFormat::Preserve));
        slot = std::move(fresh);
      }
      auto& state = static_cast<torch::optim::AdamParamState&>(*slot);
      // The loops index raw floats (the network's parameters are dense; its Adam has no weight
      // decay or AMSGrad, which they leave out).
      if (!p.is_contiguous() || !state.exp_avg().is_contiguous() || !state.exp_avg_sq().is_contiguous())
        throw std::logic_error("a parameter or its Adam state is not contiguous");
      state.step(state.step() + 1);
      const double step = static_cast<double>(state.step());
      const float step_size = static_cast<float>(o.lr() / (1 - std::pow(beta1, step)));
      const float root_correction2 = static_cast<float>(std::sqrt(1 - std::pow(beta2, step)));
      const torch::Tensor g = p.grad().contiguous();
      const float* grad = g.data_ptr<float>();
      float* w = p.data_ptr<float>();
      float* m = state.exp_avg().data_ptr<float>();
      float* v = state.exp_avg_sq().data_ptr<float>();
      for (int64_t i = 0, n = p.numel(); i < n; ++i) {
        const float gi = grad[i] * scale;
        // No gradient and no moments (a weight of an input that never varies): Adam leaves it.
        if (gi == 0 && m[i] == 0 && v[i] == 0) continue;
        m[i] = m[i] * b1 + gi * (1 - b1);
        v[i] = v[i] * b2 + gi * gi * (1 - b2);
        w[i] -= step_size * m[i] / (std::sqrt(v[i]) / root_correction2 + eps);
      }
    }
  }

  // Data-parallel training (join): the other ranks, this rank's observations since the last
  // update (their count, sums and sums of squares), and the buffer gradients are reduced in.
  Collective* ranks = nullptr;
  std::vector<double> pooled;  // count, sums, sums of squares: what merge_pooled reduces
  std::vector<float> reduced;

  void pool(std::span<const float> observations, int n) {
    const size_t size = static_cast<size_t>(shape.size());
    if (pooled.empty()) pooled.assign(1 + 2 * size, 0.0);
    pooled[0] += n;
    add_moments(observations, n, std::span(pooled).subspan(1, size), std::span(pooled).subspan(1 + size));
  }

  // The input statistics updated with one batch of observations (one rank, every rollout step).
  void observe(std::span<const float> observations, int n) {
    const size_t size = static_cast<size_t>(shape.size());
    batch_moments.assign(2 * size, 0.0);
    const std::span<double> sums = std::span(batch_moments).first(size), squares = std::span(batch_moments).subspan(size);
    add_moments(observations, n, sums, squares);
    moments_of(n, sums, squares);
    net->merge_moments(n, sums, squares);
  }
  std::vector<double> batch_moments;

  // Every rank's observations since the last update into the input statistics, as one batch.
  void merge_pooled() {
    // (A network without statistics pools nothing: across products the ranks' observations are
    // not even of one size, each laid out as its own largest product.)
    if (!net->normalises()) return;
    const size_t size = static_cast<size_t>(shape.size());
    std::vector<double> moments(1 + 2 * size, 0.0);
    if (!pooled.empty()) moments.swap(pooled);
    pooled.clear();
    ranks->sum(moments, "pooling the input statistics");
    const double n = moments[0];
    if (n == 0) return;
    const std::span<double> sums = std::span(moments).subspan(1, size), squares = std::span(moments).subspan(1 + size);
    moments_of(n, sums, squares);
    net->merge_moments(n, sums, squares);
  }

  // One optimiser step from this minibatch's gradients (`has_samples`: it had any; `finite`: its
  // loss was), with ranks averaged over those that had samples. False when a rank's loss was NaN
  // or infinite: nothing is applied. With ranks, none with samples: nothing to apply.
  bool optimiser_step(bool has_samples, bool finite, double max_norm) {
    if (ranks) {
      const Step s = average_gradients(has_samples, finite);
      if (s == Step::diverged) return false;
      if (s == Step::skip) return true;
    } else if (!finite) {
      return false;
    }
    clip_and_step(max_norm);
    return true;
  }

  enum class Step { apply, skip, diverged };
  // The gradients of this minibatch step averaged over the ranks that had samples for it;
  // skip when none had, diverged when a rank's loss was NaN or infinite.
  Step average_gradients(bool has_samples, bool finite) {
    const std::vector<torch::Tensor> params = net->parameters();
    size_t total = 0;
    for (const auto& p : params) total += static_cast<size_t>(p.numel());
    reduced.assign(total + 2, 0.0f);
    size_t at = 0;
    for (const auto& p : params) {
      if (has_samples && finite && p.grad().defined()) {
        const torch::Tensor g = p.grad().contiguous();
        std::copy_n(g.data_ptr<float>(), g.numel(), reduced.begin() + static_cast<ptrdiff_t>(at));
      }
      at += static_cast<size_t>(p.numel());
    }
    reduced[total] = has_samples && finite ? 1.0f : 0.0f;
    reduced[total + 1] = finite ? 0.0f : 1.0f;
    ranks->sum(reduced, "averaging the gradients");
    if (reduced[total + 1] > 0) return Step::diverged;
    const float contributors = reduced[total];
    if (contributors == 0) return Step::skip;
    at = 0;
    for (auto p : params) {
      if (!p.grad().defined()) p.mutable_grad() = torch::zeros_like(p);
      p.mutable_grad().copy_(torch::from_blob(reduced.data() + at, p.sizes(), torch::kFloat)).div_(contributors);
      at += static_cast<size_t>(p.numel());
    }
    return Step::apply;
  }

  // Every rank holds the same parameters and input statistics, bit for bit: a fingerprint of
  // them compared over the ranks (its largest and its negated largest give its range).
  void check_same_parameters() {
    uint64_t h = fnv1a({});
    auto add = [&h](const torch::Tensor& t) {
      const torch::Tensor c = t.contiguous();
      h = fnv1a({static_cast<const char*>(c.data_ptr()), static_cast<size_t>(c.nbytes())}, h);
    };
    for (const auto& p : net->parameters()) add(p);
    for (const auto& b : net->buffers()) add(b);
    const int64_t mine = static_cast<int64_t>(h >> 2);
    std::vector<int64_t> range = {mine, -mine};
    ranks->max(range, "comparing the parameters");
    if (range[0] != -range[1])
      throw std::logic_error("rank " + std::to_string(ranks->rank()) +
                             ": the ranks' parameters differ after an update (fingerprints " + std::to_string(-range[1]) +
                             " to " + std::to_string(range[0]) + ")");
  }
};

// OpenBLAS keeps its own thread pool; a weak reference finds it when it is the BLAS in use.
extern "C" void openblas_set_num_threads(int) __attribute__((weak));

// Before any maths, the network's initialisation included, so a run does not depend on
// what ran before it in the process. OpenBLAS stays on one thread: at these matrix sizes its
// pool only costs (measured: 2 threads ran training 3.5x slower on the 2-core machine); torch's
// own intra-op threads follow train.threads.
// glibc serves blocks past 128 KiB with mmap and gives them back on free, so each of the graph
// network's large temporaries (a minibatch's [rows, operations, hidden] tensors) came from fresh,
// zeroed pages: measured on the gearbox, 32,768 steps took 13.6 s (4.0 s of it in the kernel);
// kept in the heap, 6.1 s (0.3 s). The MLP's run is the same either way (1.25 s).
static void keep_large_blocks() {
  static std::once_flag once;
  std::call_once(once, [] {
    mallopt(M_MMAP_THRESHOLD, 64 << 20);
    mallopt(M_TRIM_THRESHOLD, 128 << 20);
  });
}

static int use_threads(int threads) {
  keep_large_blocks();
  torch::set_num_threads(threads);
  if (openblas_set_num_threads) openblas_set_num_threads(1);
  return threads;
}

TorchLearner::TorchLearner(const TrainConfig& config, ObservationShape shape, int num_actions)
    : impl_((use_threads(config.threads), std::make_unique<Impl>(config, shape, num_actions))) {}

int TorchLearner::num_actions() const { return impl_->num_actions; }

int TorchLearner::observation_size() const { return impl_->shape.size(); }

TorchLearner::~TorchLearner() = default;

void TorchLearner::act(std::span<const float> observations, std::span<const uint8_t> masks, int n, bool greedy,
                  std::span<int32_t> actions, std::span<float> log_probs, std::span<float> values) {
  torch::NoGradGuard no_grad;
  const auto [logits, v] = impl_->net->forward(copy_floats(observations, {n, impl_->shape.size()}));
  const torch::Tensor logp = masked_log_softmax(logits, legal_of(masks, n, impl_->num_actions));
  const torch::Tensor chosen =
      greedy ? logp.argmax(-1) : torch::multinomial(logp.exp(), 1, true, impl_->generator).squeeze(-1);
  const torch::Tensor chosen_logp = logp.gather(-1, chosen.unsqueeze(-1)).squeeze(-1).contiguous();
  const auto* a = chosen.data_ptr<int64_t>();
  const auto* lp = chosen_logp.data_ptr<float>();
  const torch::Tensor vc = v.contiguous();
  const auto* vv = vc.data_ptr<float>();
  for (int i = 0; i < n; ++i) {
    actions[i] = static_cast<int32_t>(a[i]);
    if (!log_probs.empty()) log_probs[i] = lp[i];
    if (!values.empty()) values[i] = vv[i];
  }
}

void TorchLearner::observe(std::span<const float> observations, int n) {
  if (!impl_->net->normalises()) return;
  if (impl_->ranks) impl_->pool(observations, n);  // merged with the other ranks' at the next update
  else impl_->observe(observations, n);
}

void TorchLearner::join(Collective& ranks, uint64_t stream) {
  std::string state = ranks.rank() == 0 ? save() : std::string();
  ranks.broadcast(state, "taking rank 0's learner");
  if (ranks.rank() != 0) {
    load(state);
    // Rank 0 keeps its stream (a one-rank run samples as a run without ranks); the others
    // draw their own.
    const uint64_t seed = impl_->config.seed + 0x9E3779B97F4A7C15ull * static_cast<uint64_t>(ranks.rank()) + 0xD1B54A32D192ED03ull * stream;
    impl_->generator = at::detail::createCPUGenerator(seed);
  }
  impl_->ranks = &ranks;
  impl_->check_same_parameters();
}

void TorchLearner::value(std::span<const float> observations, int n, std::span<float> values) {
  torch::NoGradGuard no_grad;
  const torch::Tensor v = impl_->net->values(copy_floats(observations, {n, impl_->shape.size()})).contiguous();
  std::copy_n(v.data_ptr<float>(), n, values.begin());
}

// The first of the largest legal logits, as argmax over the masked softmax picks it.
static int32_t first_best(const float* logits, int n, std::span<const uint8_t> mask) {
  int32_t best = -1;
  for (int32_t a = 0; a < n; ++a)
    if ((mask.empty() || mask[a]) && (best < 0 || logits[a] > logits[best])) best = a;
  return best < 0 ? 0 : best;
}

int32_t TorchLearner::greedy_action(std::span<const float> observation, std::span<const uint8_t> mask) {
  torch::NoGradGuard no_grad;
  const torch::Tensor logits = impl_->net->logits(copy_floats(observation, {1, impl_->shape.size()})).contiguous();
  return first_best(logits.data_ptr<float>(), impl_->num_actions, mask);
}

Policy::Decision TorchLearner::decide(std::span<const float> observation, std::span<const uint8_t> mask) {
  torch::NoGradGuard no_grad;
  const auto [raw, v] = impl_->net->forward(copy_floats(observation, {1, impl_->shape.size()}));
  const torch::Tensor logits = raw.contiguous();
  const torch::Tensor p = masked_log_softmax(logits, legal_of(mask, 1, impl_->num_actions)).exp().contiguous();
  Decision d;
  d.action = first_best(logits.data_ptr<float>(), impl_->num_actions, mask);
  d.probabilities.assign(p.data_ptr<float>(), p.data_ptr<float>() + impl_->num_actions);
  d.value = v.item<float>();
  return d;
}

std::vector<float> TorchLearner::probabilities(std::span<const float> observation, std::span<const uint8_t> mask) {
  torch::NoGradGuard no_grad;
  const torch::Tensor logits = impl_->net->logits(copy_floats(observation, {1, impl_->shape.size()}));
  const torch::Tensor p = masked_log_softmax(logits, legal_of(mask, 1, impl_->num_actions)).exp().contiguous();
  return std::vector<float>(p.data_ptr<float>(), p.data_ptr<float>() + impl_->num_actions);
}

UpdateStats TorchLearner::update(const RolloutBuffer& b, double learning_rate, double teach) {
  const TrainConfig& c = impl_->config;
  auto& net = impl_->net;
  for (auto& group : impl_->optimizer.param_groups())
    static_cast<torch::optim::AdamOptions&>(group.options()).lr(learning_rate);

  if (impl_->ranks) impl_->merge_pooled();
  const int64_t n = static_cast<int64_t>(b.steps) * b.games;
  const torch::Tensor obs = copy_floats(b.observations, {n, impl_->shape.size()});
  const torch::Tensor actions = torch::from_blob(const_cast<int64_t*>(b.actions.data()), {n}, torch::kLong).clone();
  const torch::Tensor old_logp = copy_floats(b.log_probs, {n});
  const torch::Tensor old_values = copy_floats(b.values, {n});
  const torch::Tensor advantages = copy_floats(b.advantages, {n});
  const torch::Tensor returns = copy_floats(b.returns, {n});
  // Only the steps of a live episode are samples; where the agent did not choose its action at
  // some of them (the other agent's turn), those teach the critic but not the policy.
  std::vector<int64_t> valid;
  valid.reserve(n);
  bool forced = false, masked = false;
  const int64_t A = impl_->num_actions;
  for (int64_t k = 0; k < n; ++k) {
    if (!b.valid[k]) continue;
    valid.push_back(k), forced |= !b.decided[k];
    masked |= !std::all_of(&b.masks[k * A], &b.masks[k * A] + A, [](uint8_t m) { return m != 0; });
  }
  const torch::Tensor legal = masked ? legal_of(b.masks, n, A) : torch::Tensor();
  const torch::Tensor decided_all =
      forced ? torch::from_blob(const_cast<uint8_t*>(b.decided.data()), {n}, torch::kUInt8).to(torch::kFloat) : torch::Tensor();
  UpdateStats stats;
  const int64_t n_valid = static_cast<int64_t>(valid.size());
  const bool ranked = impl_->ranks != nullptr;
  if (n_valid < 2 && !ranked) return stats;
  // The teacher's labels (DAgger): where it named a move, how often the sampled one was it.
  int64_t labelled = 0, agreed = 0;
  for (int64_t k : valid)
    if (b.expert[k] >= 0) ++labelled, agreed += b.actions[k] == b.expert[k];
  if (labelled > 0) stats.expert_agreement = static_cast<double>(agreed) / static_cast<double>(labelled);
  const bool teaching = teach > 0 && labelled > 0;
  const torch::Tensor expert =
      teaching ? torch::from_blob(const_cast<int32_t*>(b.expert.data()), {n}, torch::kInt).to(torch::kLong) : torch::Tensor();
  const torch::Tensor valid_index = torch::tensor(valid, torch::kLong);
  // With ranks, every rank takes exactly `minibatches` steps an epoch (each one a reduction),
  // however many samples it has: a rank short of them sits a step out.
  const int64_t mb = std::max<int64_t>(ranked ? 1 : 2, n_valid / c.minibatches);
  const int64_t steps = ranked ? c.minibatches : n_valid / mb;

  int count = 0;
  for (int epoch = 0; epoch < c.epochs; ++epoch) {
    const torch::Tensor order = valid_index.index_select(0, torch::randperm(n_valid, impl_->generator, torch::kLong));
    for (int64_t step = 0; step < steps; ++step) {
      const int64_t start = step * mb;
      if (start + mb > n_valid) {  // ranked only: nothing of this rank's in this step
        if (!impl_->optimiser_step(false, true, c.max_grad_norm)) return stats.finite = false, stats;
        continue;
      }
      const torch::Tensor idx = order.slice(0, start, start + mb);
      const auto [logits, values] = net->forward(obs.index_select(0, idx));
      const torch::Tensor logp_all = masked_log_softmax(logits, legal.defined() ? legal.index_select(0, idx) : legal);
      const torch::Tensor logp = logp_all.gather(-1, actions.index_select(0, idx).unsqueeze(-1)).squeeze(-1);
      const torch::Tensor entropy = entropy_of(logp_all);
      torch::Tensor adv = advantages.index_select(0, idx);
      const torch::Tensor decided = forced ? decided_all.index_select(0, idx) : torch::Tensor();
      if (c.norm_adv && mb > 1) {
        if (!forced) {
          adv = (adv - adv.mean()) / (adv.std() + 1e-8);
        } else {  // over the decisions only
          const torch::Tensor count = decided.sum().clamp_min(2);
          const torch::Tensor mean = (adv * decided).sum() / count;
          const torch::Tensor var = ((adv - mean).pow(2) * decided).sum() / (count - 1);
          adv = (adv - mean) / (var.sqrt() + 1e-8);
        }
      }
      PpoLoss loss = ppo_loss(logp, old_logp.index_select(0, idx), adv, values, old_values.index_select(0, idx),
                              returns.index_select(0, idx), entropy, c, decided);
      if (teaching) {
        const torch::Tensor e = expert.index_select(0, idx), has = e.ge(0).to(torch::kFloat);
        const torch::Tensor ce = -(logp_all.gather(-1, e.clamp_min(0).unsqueeze(-1)).squeeze(-1) * has).sum() / has.sum().clamp_min(1);
        loss.total = loss.total + teach * ce;
        stats.imitation += ce.item<double>();
      }
      const bool finite = std::isfinite(loss.total.item<double>());
      impl_->optimizer.zero_grad();
      if (finite) loss.total.backward();
      if (!impl_->optimiser_step(true, finite, c.max_grad_norm)) return stats.finite = false, stats;
      stats.policy_loss += loss.policy.item<double>();
      stats.value_loss += loss.value.item<double>();
      stats.entropy += loss.entropy.item<double>();
      stats.approx_kl += loss.approx_kl.item<double>();
      stats.clip_fraction += loss.clip_fraction.item<double>();
      ++count;
    }
  }
  if (count > 0) {
    stats.policy_loss /= count;
    stats.value_loss /= count;
    stats.entropy /= count;
    stats.approx_kl /= count;
    stats.clip_fraction /= count;
    stats.imitation /= count;
  }
  if (ranked) impl_->check_same_parameters();
  if (n_valid < 2) return stats;
  const torch::Tensor r = returns.index_select(0, valid_index), v = old_values.index_select(0, valid_index);
  const double var_returns = r.var().item<double>();
  stats.explained_variance = var_returns == 0 ? 0.0 : 1.0 - (r - v).var().item<double>() / var_returns;
  return stats;
}

namespace {

std::string archive_bytes(torch::serialize::OutputArchive& archive) {
  std::ostringstream out;
  archive.save_to(out);
  return out.str();
}

void read_archive(torch::serialize::InputArchive& archive, std::string_view bytes) {
  std::istringstream in{std::string(bytes)};
  archive.load_from(in);
}

}  // namespace

std::string TorchLearner::save_policy() const {
  torch::serialize::OutputArchive archive;
  impl_->net->save(archive);
  return archive_bytes(archive);
}

namespace {

std::string shape_text(c10::IntArrayRef sizes) {
  std::string s = "[";
  for (size_t i = 0; i < sizes.size(); ++i) s += (i ? ", " : "") + std::to_string(sizes[i]);
  return s + "]";
}

// torch's Module::load puts each tensor read in place of the network's, whatever its shape: a
// policy trained on a task of another size loads without complaint and fails at the first
// forward pass ("internal error"). So the shapes are compared with the network's own first.
template <class Net>
void load_checked(Net& net, torch::serialize::InputArchive& archive) {
  std::vector<std::pair<std::string, std::vector<int64_t>>> expected;
  for (const auto& p : net->named_parameters()) expected.emplace_back(p.key(), p.value().sizes().vec());
  for (const auto& b : net->named_buffers()) expected.emplace_back(b.key(), b.value().sizes().vec());
  net->load(archive);
  const auto params = net->named_parameters();
  const auto buffers = net->named_buffers();
  for (const auto& [key, sizes] : expected) {
    const torch::Tensor* now = params.find(key);
    if (!now) now = buffers.find(key);
    if (now && now->sizes().vec() != sizes)
      throw std::runtime_error("its '" + key + "' has shape " + shape_text(now->sizes()) + ", this network's " + shape_text(sizes) +
                               " (it was trained on a task of another size or kind, or by an older rarl: an assembly policy from before the "
                               "robot's await action or from before the critical-path rule's choice was an input (2026-12-25) must be trained again)");
  }
}

}  // namespace

void TorchLearner::load_policy(std::string_view bytes) {
  try {
    torch::serialize::InputArchive archive;
    read_archive(archive, bytes);
    load_checked(impl_->net, archive);
  } catch (const c10::Error& e) {
    throw std::runtime_error(std::string("the policy does not fit this network: ") + e.what_without_backtrace());
  } catch (const std::runtime_error& e) {
    throw std::runtime_error(std::string("the policy does not fit this network: ") + e.what());
  }
}

std::unique_ptr<Policy> TorchLearner::copy() const {
  auto c = std::make_unique<TorchLearner>(impl_->config, impl_->shape, impl_->num_actions);
  c->load_policy(save_policy());
  return c;
}

std::string TorchLearner::save() const {
  torch::serialize::OutputArchive archive, net, optimizer;
  impl_->net->save(net);
  impl_->optimizer.save(optimizer);
  archive.write("net", net);
  archive.write("optimizer", optimizer);
  archive.write("generator", impl_->generator.get_state());
  return archive_bytes(archive);
}

void TorchLearner::load(std::string_view bytes) {
  try {
    torch::serialize::InputArchive archive, net, optimizer;
    read_archive(archive, bytes);
    archive.read("net", net);
    archive.read("optimizer", optimizer);
    torch::Tensor state;
    archive.read("generator", state);
    load_checked(impl_->net, net);
    impl_->optimizer.load(optimizer);
    impl_->generator.set_state(state);
  } catch (const c10::Error& e) {
    throw std::runtime_error(std::string("the learner state does not fit this network: ") + e.what_without_backtrace());
  } catch (const std::runtime_error& e) {
    throw std::runtime_error(std::string("the learner state does not fit this network: ") + e.what());
  }
}

}  // namespace rarl

// The plugin's one entry point, which make_learner looks up (learner_plugin.cpp).
extern "C" __attribute__((visibility("default"))) rarl::Learner* rarl_make_torch_learner(const rarl::TrainConfig* config,
                                                                                        const rarl::ObservationShape* shape,
                                                                                        int num_actions) {
  return new rarl::TorchLearner(*config, *shape, num_actions);
}
