"""Python-side steps per second of the rarl module (README, "Python benchmark"):
  VecGame, 256 games of the case study, both agents, uniformly random actions from NumPy (drawn
  in advance, as bench_game does in C++, and drawn every step);
  the PettingZoo env, one game at a time, random actions (from an array drawn in advance, and
  from action_space.sample()).
Each figure is the median of 5 runs. Run with PYTHONPATH=build/release/python."""

import statistics
import time

import numpy as np

import rarl


def median_rate(run, repeats=5):
    rates = []
    for _ in range(repeats):
        t0 = time.perf_counter()
        n = run()
        rates.append(n / (time.perf_counter() - t0))
    return statistics.median(rates), min(rates), max(rates)


def vec_game(num_games, steps, in_advance):
    vg = rarl.VecGame(None, num_games=num_games)
    agents = len(vg.agents)
    rng = np.random.default_rng(1)
    block = rng.integers(0, 5, size=(steps, num_games, agents), dtype=np.int32) if in_advance else None

    def run():
        vg.reset()
        if in_advance:
            for k in range(steps):
                vg.step(block[k])
        else:
            for _ in range(steps):
                vg.step(rng.integers(0, 5, size=(num_games, agents), dtype=np.int32))
        return steps * num_games * agents

    return median_rate(run)


def parallel_env(steps, sample):
    env = rarl.parallel_env()
    rng = np.random.default_rng(2)
    block = rng.integers(0, 5, size=(steps, 2)).tolist()

    def run():
        env.reset(seed=1)
        for k in range(steps):
            if not env.agents:
                env.reset()
            if sample:
                actions = {a: env.action_space(a).sample() for a in env.agents}
            else:
                row = block[k]
                actions = {a: row[i] for i, a in enumerate(env.agents)}
            env.step(actions)
        return steps

    return median_rate(run)


def show(label, figures, unit):
    med, lo, hi = figures
    print(f"{label:<70} {med:>14,.0f} {unit} (min {lo:,.0f}, max {hi:,.0f})")


if __name__ == "__main__":
    show("VecGame, 256 games, both agents, actions drawn in advance", vec_game(256, 2000, True), "agent-steps/s")
    show("VecGame, 256 games, both agents, actions drawn every step", vec_game(256, 2000, False), "agent-steps/s")
    show("parallel_env, one game, actions from an array", parallel_env(100000, False), "steps/s")
    show("parallel_env, one game, actions from action_space(a).sample()", parallel_env(30000, True), "steps/s")
