"""rarl.env: the Gymnasium single-agent API — reset(seed, options) -> (obs, info), step(action) ->
(obs, reward, terminated, truncated, info), observations inside the space, reproducible seeds —
for the robot alone on the grid and against a scripted human on an assembly."""

import unittest

import numpy as np

import rarl
from helpers import ACTION_LETTERS, GEARBOX, rollout


def play(env, seed, policy):
    obs, info = env.reset(seed=seed)
    trace = [obs]
    total, steps = 0.0, 0
    while True:
        obs, reward, terminated, truncated, info = env.step(policy(obs))
        trace.append(obs)
        total += reward
        steps += 1
        if terminated or truncated:
            return trace, total, steps, terminated, info


def first_work(obs):
    """The first start or rework the mask allows (actions 1 .. 2n), else wait."""
    mask = obs["action_mask"]
    n = (len(mask) - 1) // 3
    legal = np.flatnonzero(mask[1 : 2 * n + 1])
    return int(legal[0]) + 1 if legal.size else 0


class GymnasiumApi(unittest.TestCase):
    def check_types(self, env, obs_space_check):
        obs, info = env.reset(seed=0, options=None)
        self.assertIsInstance(info, dict)
        obs_space_check(obs)
        a = env.action_space.sample(obs["action_mask"] if isinstance(obs, dict) else None)
        obs, reward, terminated, truncated, info = env.step(a)
        obs_space_check(obs)
        self.assertIsInstance(reward, float)
        self.assertIsInstance(terminated, bool)
        self.assertIsInstance(truncated, bool)
        self.assertIsInstance(info, dict)

    def test_the_robot_alone_on_the_grid(self):
        env = rarl.env()
        self.check_types(env, lambda o: self.assertTrue(env.observation_space.contains(o)))
        # The red path of the case study, as `rarl rollout` plays it alone.
        path = "DDRRDDD"
        env.reset()
        total = 0.0
        for i, letter in enumerate(path):
            obs, reward, terminated, truncated, _ = env.step(ACTION_LETTERS.index(letter))
            total += reward
        lines = rollout("--robot", path)
        self.assertAlmostEqual(lines[-1]["returns"]["robot"], total)
        self.assertEqual(lines[-1]["terminated"], terminated)
        rng = np.random.default_rng(0)
        for seed in range(20):
            trace, _, steps, _, _ = play(env, seed, lambda o: int(rng.integers(5)))
            self.assertTrue(all(env.observation_space.contains(o) for o in trace))
            self.assertLessEqual(steps, 200)

    def test_the_robot_against_scripted_humans_on_an_assembly(self):
        for human in ("cooperative", "random", "sloppy", "slow:0.5"):
            env = rarl.env(GEARBOX, human=human)
            self.check_types(env, lambda o: self.assertTrue(env.observation_space.contains(o)))
            runs = [play(env, 5, first_work) for _ in range(2)]
            self.assertEqual(runs[0][1:4], runs[1][1:4], "the same seed, the same episode")
            self.assertTrue(all(np.array_equal(a["observation"], b["observation"]) for a, b in zip(runs[0][0], runs[1][0])))
            trace, total, steps, terminated, info = runs[0]
            self.assertTrue(terminated, human)
            self.assertEqual(total, -info["t"], "the robot's return is minus the makespan")
            for o in trace:
                self.assertTrue(env.observation_space.contains(o))
                self.assertGreater(o["action_mask"].sum(), 0, "the robot decides at every step it is given")
        with self.assertRaisesRegex(ValueError, "masked out"):
            env = rarl.env(GEARBOX)
            obs, _ = env.reset()
            env.step(int(np.flatnonzero(obs["action_mask"] == 0)[0]))
        with self.assertRaises(ValueError):
            rarl.env(GEARBOX, human="telepathic")


if __name__ == "__main__":
    unittest.main()
