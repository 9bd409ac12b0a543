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
    """The first start or rework the mask allows (actions 2 .. 2n + 1, after wait and await), else wait."""
    mask = obs["action_mask"]
    n = (len(mask) - 2) // 3
    legal = np.flatnonzero(mask[2 : 2 * n + 2])
    return int(legal[0]) + 2 if legal.size else 0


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
            env = rarl.env(GEARBOX, strict=True)
            obs, _ = env.reset()
            env.step(int(np.flatnonzero(obs["action_mask"] == 0)[0]))
        with self.assertRaises(ValueError):
            rarl.env(GEARBOX, human="telepathic")

    def test_a_masked_out_action_is_played_as_the_first_legal_one(self):
        lenient, strict = rarl.env(GEARBOX, human="random"), rarl.env(GEARBOX, human="random", strict=True)
        obs, _ = lenient.reset(seed=4)
        strict.reset(seed=4)
        illegal, first = (int(np.flatnonzero(obs["action_mask"] == v)[0]) for v in (0, 1))
        got, want = lenient.step(illegal), strict.step(first)
        self.assertEqual(got[4]["masked_action"], illegal)
        self.assertNotIn("masked_action", want[4])
        self.assertTrue(np.array_equal(got[0]["observation"], want[0]["observation"]))
        self.assertEqual(got[1:4], want[1:4])

    def test_an_unseeded_reset_follows_the_seeded_one(self):
        """reset(seed=123) then reset(): the same episodes every time (the scripted human's
        choices drawn from the env's np_random, not from a counter of its own)."""
        def episodes(env):
            out = []
            for seed in (123, None, None):
                obs, _ = env.reset(seed=seed)
                trace = [obs["observation"].tobytes()]
                done = False
                while not done:
                    obs, _, term, trunc, _ = env.step(first_work(obs))
                    trace.append(obs["observation"].tobytes())
                    done = term or trunc
                out.append(trace)
            return out

        env = rarl.env(GEARBOX, human="random")
        one, two = episodes(env), episodes(env)
        self.assertEqual(one, two, "the same calls on the same env, the same episodes")
        self.assertEqual(one, episodes(rarl.env(GEARBOX, human="random")))
        self.assertNotEqual(one[1], one[2], "each unseeded reset draws a new game")

    def test_unmasked_samples_play_every_episode_to_its_end(self):
        env = rarl.env(GEARBOX, human="sloppy")
        for seed in range(20):
            env.reset(seed=seed)
            done = False
            while not done:
                _, _, term, trunc, _ = env.step(env.action_space.sample())
                done = term or trunc

    def test_pickles_and_deep_copies_mid_episode(self):
        import copy
        import pickle

        env = rarl.env(GEARBOX, human="random")
        obs, _ = env.reset(seed=9)
        for _ in range(3):
            obs, *_ = env.step(first_work(obs))
        for twin in (pickle.loads(pickle.dumps(env)), copy.deepcopy(env)):
            mine = copy.deepcopy(env)
            for _ in range(30):
                a = mine.action_space.sample()
                self.assertEqual(a, twin.action_space.sample())
                got, want = mine.step(a), twin.step(a)
                self.assertTrue(np.array_equal(got[0]["observation"], want[0]["observation"]))
                self.assertEqual(got[1:], want[1:])
                if got[2] or got[3]:
                    break
            self.assertEqual([mine.reset()[0]["observation"].tobytes() for _ in range(2)],
                             [twin.reset()[0]["observation"].tobytes() for _ in range(2)], "np_random travels too")

    def test_metadata_says_what_the_env_renders(self):
        self.assertNotIn("rgb_array", rarl.env(GEARBOX).metadata["render_modes"])
        self.assertIn("rgb_array", rarl.env().metadata["render_modes"])


if __name__ == "__main__":
    unittest.main()
