"""PPO in the style of CleanRL's ppo.py, written over rarl.vector_env with NumPy alone (no deep
learning library: this machine's Python has none), on the paper's case study, the robot alone.
The settings are rarl train's defaults, the two aids included that a plain PPO lacks: exploring
starts (half the episodes begin on a random open cell) and observation normalisation.

    PYTHONPATH=build/release/python python3 examples/ppo_numpy.py [--seed 1] [--total-steps 200000] [--exploring-starts 0.5]

It ends by playing the greedy robot from the start and saying whether it walks the red path
(return -2: from state 1 to terminal 20 in 7 moves)."""

import argparse
import time

import numpy as np

import rarl


def orthogonal(rng, rows, cols, gain):
    a = rng.normal(size=(max(rows, cols), min(rows, cols)))
    q, r = np.linalg.qr(a)
    q = q * np.sign(np.diag(r))
    return gain * (q if rows >= cols else q.T)[:rows, :cols]


class Mlp:
    """obs -> tanh 64 -> tanh 64 -> out, with the activations kept for backward()."""

    def __init__(self, rng, sizes, last_gain):
        gains = [np.sqrt(2)] * (len(sizes) - 2) + [last_gain]
        self.params = []
        for (n_in, n_out), g in zip(zip(sizes[:-1], sizes[1:]), gains):
            self.params += [orthogonal(rng, n_in, n_out, g), np.zeros(n_out)]

    def forward(self, x):
        self.acts = [x]
        for i in range(0, len(self.params), 2):
            x = x @ self.params[i] + self.params[i + 1]
            if i + 2 < len(self.params):
                x = np.tanh(x)
            self.acts.append(x)
        return x

    def backward(self, grad):
        grads = [None] * len(self.params)
        for i in range(len(self.params) - 2, -1, -2):
            inp = self.acts[i // 2]
            grads[i], grads[i + 1] = inp.T @ grad, grad.sum(axis=0)
            if i > 0:
                grad = (grad @ self.params[i].T) * (1 - inp**2)  # through the tanh that made inp
        return grads


class Adam:
    def __init__(self, params, lr, eps=1e-5):
        self.params, self.lr, self.eps, self.t = params, lr, eps, 0
        self.m = [np.zeros_like(p) for p in params]
        self.v = [np.zeros_like(p) for p in params]

    def step(self, grads):
        self.t += 1
        for p, g, m, v in zip(self.params, grads, self.m, self.v):
            m *= 0.9
            m += 0.1 * g
            v *= 0.999
            v += 0.001 * g * g
            p -= self.lr * (m / (1 - 0.9**self.t)) / (np.sqrt(v / (1 - 0.999**self.t)) + self.eps)


class RunningNorm:
    """Running mean and variance of the observations (as gymnasium's NormalizeObservation)."""

    def __init__(self, shape):
        self.mean, self.var, self.count = np.zeros(shape), np.ones(shape), 1e-4

    def update(self, x):
        mean, var, n = x.mean(axis=0), x.var(axis=0), x.shape[0]
        delta, total = mean - self.mean, self.count + n
        self.mean = self.mean + delta * n / total
        self.var = (self.var * self.count + var * n + delta**2 * self.count * n / total) / total
        self.count = total

    def __call__(self, x):
        return np.clip((x - self.mean) / np.sqrt(self.var + 1e-8), -10, 10)


def log_softmax(z):
    z = z - z.max(axis=1, keepdims=True)
    return z - np.log(np.exp(z).sum(axis=1, keepdims=True))


def main():
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--seed", type=int, default=1)
    p.add_argument("--total-steps", type=int, default=200_000)
    p.add_argument("--exploring-starts", type=float, default=0.5, help="share of episodes begun on a random cell; 0: none")
    a = p.parse_args()
    num_envs, num_steps, epochs, minibatches = 32, 64, 4, 4
    gamma, lam, clip, ent_coef, vf_coef, max_grad, lr0, reward_scale = 0.99, 0.95, 0.2, 0.02, 0.5, 0.5, 1e-3, 0.1
    rng = np.random.default_rng(a.seed)
    envs = rarl.vector_env(None, num_envs=num_envs, seed=a.seed, exploring_starts=a.exploring_starts)
    n_obs, n_act = int(np.prod(envs.single_observation_space.shape)), envs.single_action_space.n
    actor, critic = Mlp(rng, [n_obs, 64, 64, n_act], 0.01), Mlp(rng, [n_obs, 64, 64, 1], 1.0)
    params = actor.params + critic.params
    opt = Adam(params, lr0)
    norm = RunningNorm(n_obs)

    obs_buf = np.zeros((num_steps, num_envs, n_obs))
    act_buf = np.zeros((num_steps, num_envs), dtype=np.int64)
    logp_buf, rew_buf, done_buf, val_buf = (np.zeros((num_steps, num_envs)) for _ in range(4))
    raw, _ = envs.reset(seed=a.seed)
    next_obs, next_done = raw.reshape(num_envs, -1), np.zeros(num_envs)
    iterations, begin = a.total_steps // (num_envs * num_steps), time.time()
    for it in range(iterations):
        opt.lr = lr0 * (1 - it / iterations)
        for t in range(num_steps):
            norm.update(next_obs)
            x = norm(next_obs)
            obs_buf[t], done_buf[t] = x, next_done
            logits, value = actor.forward(x), critic.forward(x)[:, 0]
            lp = log_softmax(logits)
            u = rng.random((num_envs, 1))
            action = (np.exp(lp).cumsum(axis=1) < u).sum(axis=1).clip(0, n_act - 1)
            act_buf[t], logp_buf[t], val_buf[t] = action, lp[np.arange(num_envs), action], value
            raw, reward, term, trunc, _ = envs.step(action)
            next_obs, next_done = raw.reshape(num_envs, -1), (term | trunc).astype(float)
            rew_buf[t] = reward * reward_scale
        # GAE over the rollout, bootstrapped from the critic at the last observation.
        next_value = critic.forward(norm(next_obs))[:, 0]
        adv, last = np.zeros_like(rew_buf), 0
        for t in reversed(range(num_steps)):
            not_done = 1 - (next_done if t == num_steps - 1 else done_buf[t + 1])
            nv = next_value if t == num_steps - 1 else val_buf[t + 1]
            delta = rew_buf[t] + gamma * nv * not_done - val_buf[t]
            adv[t] = last = delta + gamma * lam * not_done * last
        ret = adv + val_buf
        b_obs, b_act, b_logp = obs_buf.reshape(-1, n_obs), act_buf.reshape(-1), logp_buf.reshape(-1)
        b_adv, b_ret, b_val = adv.reshape(-1), ret.reshape(-1), val_buf.reshape(-1)
        size = len(b_act)
        for _ in range(epochs):
            order = rng.permutation(size)
            for mb in np.array_split(order, minibatches):
                n = len(mb)
                lp = log_softmax(actor.forward(b_obs[mb]))
                prob = np.exp(lp)
                ratio = np.exp(lp[np.arange(n), b_act[mb]] - b_logp[mb])
                A = b_adv[mb]
                A = (A - A.mean()) / (A.std() + 1e-8)
                unclipped = -A * ratio >= -A * np.clip(ratio, 1 - clip, 1 + clip)  # where the gradient flows
                g_logp = np.where(unclipped, -A * ratio, 0.0) / n
                onehot = np.zeros_like(prob)
                onehot[np.arange(n), b_act[mb]] = 1
                entropy = -(prob * lp).sum(axis=1)
                g_logits = g_logp[:, None] * (onehot - prob) + ent_coef / n * prob * (lp + entropy[:, None])
                v = critic.forward(b_obs[mb])[:, 0]
                v_clipped = b_val[mb] + np.clip(v - b_val[mb], -clip, clip)
                use_unclipped = (v - b_ret[mb]) ** 2 >= (v_clipped - b_ret[mb]) ** 2
                inside = np.abs(v - b_val[mb]) <= clip
                g_v = vf_coef * np.where(use_unclipped | inside, v - b_ret[mb], 0.0) / n
                grads = actor.backward(g_logits) + critic.backward(g_v[:, None])
                norm_all = np.sqrt(sum((g * g).sum() for g in grads))
                if norm_all > max_grad:
                    grads = [g * (max_grad / norm_all) for g in grads]
                opt.step(grads)
    seconds = time.time() - begin
    # The greedy robot from the start, without exploring starts.
    env = rarl.env(None, agent="robot")
    raw, _ = env.reset(seed=a.seed)
    total, done = 0.0, False
    while not done:
        action = int(actor.forward(norm(raw.reshape(1, -1))).argmax())
        raw, reward, term, trunc, _ = env.step(action)
        total, done = total + reward, term or trunc
    red = total == -2.0
    print(f"{iterations * num_envs * num_steps} steps in {seconds:.0f} s ({iterations * num_envs * num_steps / seconds:.0f} steps/s); "
          f"greedy return {total:g}: {'the red path' if red else 'not the red path'}")


if __name__ == "__main__":
    main()
