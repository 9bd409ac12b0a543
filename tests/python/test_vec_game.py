"""rarl.VecGame: the arrays are views of the C++ buffers (no copy per step, read-only), and N
batched games equal N single games (the PettingZoo env's Game) across their auto-resets."""

import gc
import unittest

import numpy as np

import rarl
from helpers import GEARBOX


def masked_random(rng, masks):
    """One legal action per [game, agent] from boolean masks [games, agents, actions]."""
    g = rng.random(masks.shape) * masks
    return np.argmax(g, axis=-1).astype(np.int32)


class VecGameArrays(unittest.TestCase):
    def test_the_arrays_share_the_games_memory(self):
        vg = rarl.VecGame(None, num_games=64)
        obs, rewards, done = vg.observations, vg.rewards, vg.terminated
        self.assertEqual(obs.shape, (64, 2, 4, 15, 7))
        self.assertEqual(obs.dtype, np.float32)
        self.assertEqual(vg.action_masks.dtype, np.bool_)
        self.assertFalse(obs.flags.writeable)
        before = obs.copy()
        address = obs.__array_interface__["data"][0]
        rng = np.random.default_rng(1)
        vg.step(rng.integers(0, 5, size=(64, 2), dtype=np.int32))
        self.assertEqual(vg.observations.__array_interface__["data"][0], address, "the same buffer after a step")
        self.assertTrue(np.shares_memory(obs, vg.observations))
        self.assertFalse(np.array_equal(before, obs), "the array taken before the step shows the step")
        self.assertTrue(np.array_equal(obs, vg.observations))
        self.assertTrue(np.shares_memory(rewards, vg.rewards) and np.shares_memory(done, vg.terminated))
        with self.assertRaises(ValueError):
            obs[0, 0, 0, 0, 0] = 1.0
        kept = obs.copy()
        del vg  # the views keep the game alive: its buffers are neither freed nor reused
        gc.collect()
        junk = [np.full(obs.shape, 7.0, dtype=np.float32) for _ in range(8)]
        self.assertTrue(np.array_equal(obs, kept))
        del junk

    def test_bad_actions_are_refused(self):
        vg = rarl.VecGame(GEARBOX, num_games=4)
        with self.assertRaisesRegex(ValueError, "expected 4 x 2"):
            vg.step(np.zeros((4, 3), dtype=np.int32))
        with self.assertRaisesRegex(ValueError, "not an action"):
            vg.step(np.full((4, 2), 99, dtype=np.int32))
        bad = np.zeros((4, 2), dtype=np.int32)
        bad[0, 1] = int(np.flatnonzero(~vg.action_masks[0, 1])[0])  # the human decides first
        with self.assertRaisesRegex(ValueError, r"actions\[0, 1\]"):
            vg.step(bad)


class VecGameEqualsSingleGames(unittest.TestCase):
    def compare(self, task, num_games, steps, assembly):
        vg = rarl.VecGame(task, num_games=num_games)
        envs = [rarl.parallel_env(task) for _ in range(num_games)]
        singles = [e.reset()[0] for e in envs]
        agents = ["robot", "human"]
        rng = np.random.default_rng(5)
        ended = 0

        def obs_of(o):
            return o["observation"] if assembly else o

        for step in range(steps):
            for g in range(num_games):
                for s, a in enumerate(agents):
                    if a in singles[g]:
                        self.assertTrue(np.array_equal(vg.observations[g, s], obs_of(singles[g][a])), (step, g, a))
            actions = masked_random(rng, vg.action_masks)
            vg.step(actions)
            for g, env in enumerate(envs):
                live = list(env.agents)
                o, r, te, tr, _ = env.step({a: int(actions[g, agents.index(a)]) for a in live})
                for a in live:
                    self.assertAlmostEqual(float(vg.rewards[g, agents.index(a)]), r[a], places=5)
                if not env.agents:  # the episode ended: the batch shows its last observation apart
                    ended += 1
                    self.assertTrue(vg.terminated[g] or vg.truncated[g])
                    for a in live:
                        self.assertTrue(np.array_equal(vg.final_observations[g, agents.index(a)], obs_of(o[a])))
                    o = env.reset()[0]
                else:
                    self.assertFalse(vg.terminated[g] or vg.truncated[g])
                singles[g] = {a: o[a] for a in env.agents}
        self.assertGreater(ended, 0)

    def test_grid(self):
        self.compare(rarl.load_task(rules__max_steps=30), num_games=8, steps=200, assembly=False)

    def test_assembly(self):
        self.compare(rarl.load_task(GEARBOX), num_games=8, steps=300, assembly=True)


if __name__ == "__main__":
    unittest.main()
