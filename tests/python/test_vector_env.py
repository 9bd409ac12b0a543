"""rarl.vector_env: the Gymnasium vector API over VecGame — batched spaces, same-step autoreset
with the final observations, each game equal to a single rarl.env game, masks handled as the
single envs handle them, integer actions only."""

import unittest

import numpy as np

import rarl
from helpers import GEARBOX


def first_work(mask):
    """Per row: the first start or rework the mask allows (after wait and await), else wait."""
    n = (mask.shape[1] - 2) // 3
    work = mask[:, 2 : 2 * n + 2]
    return np.where(work.any(axis=1), work.argmax(axis=1) + 2, 0)


class VectorEnvApi(unittest.TestCase):
    def test_spaces_and_shapes(self):
        env = rarl.vector_env(GEARBOX, num_envs=6)
        obs, infos = env.reset(seed=3)
        self.assertEqual(env.num_envs, 6)
        self.assertEqual(obs["observation"].shape, (6, *env.single_observation_space["observation"].shape))
        self.assertEqual(obs["action_mask"].shape, (6, env.single_action_space.n))
        self.assertTrue(env.observation_space.contains(obs))
        self.assertTrue(env.single_observation_space.contains({k: v[0] for k, v in obs.items()}))
        self.assertIsInstance(infos, dict)
        actions = env.action_space.sample()
        self.assertEqual(actions.shape, (6,))
        obs, rewards, terms, truncs, infos = env.step(actions)
        self.assertEqual((rewards.shape, terms.shape, truncs.shape), ((6,), (6,), (6,)))
        self.assertEqual(rewards.dtype, np.float64)
        obs["observation"][0, 0] = 99.0  # a copy: the game's own buffers are untouched
        self.assertNotEqual(float(env._core.observations[0, 0, 0]), 99.0)
        grid = rarl.vector_env(None, num_envs=3)
        o, _ = grid.reset()
        self.assertEqual(o.shape, (3, 4, 15, 7))
        env.close()
        self.assertTrue(env.closed)

    def test_each_game_is_a_single_game_with_same_step_autoreset(self):
        """Four games of the robot (first work it may) against the cooperative human end at the
        makespan one rarl.env game ends at; the ended game's last observation is in final_obs and
        the game starts again in the same step."""
        single = rarl.env(GEARBOX, human="cooperative")
        obs, _ = single.reset(seed=1)
        trace, done = [obs["observation"]], False
        while not done:
            obs, reward, term, trunc, info = single.step(int(first_work(obs["action_mask"][None])[0]))
            trace.append(obs["observation"])
            done = term or trunc
        env = rarl.vector_env(GEARBOX, num_envs=4, human="cooperative")
        obs, _ = env.reset(seed=1)
        self.assertTrue(np.array_equal(obs["observation"][2], trace[0]))
        for step in range(1, len(trace)):
            obs, rewards, terms, truncs, infos = env.step(first_work(obs["action_mask"]))
            if step < len(trace) - 1:
                self.assertFalse(terms.any())
                self.assertTrue(np.array_equal(obs["observation"][1], trace[step]))
        self.assertTrue(terms.all())
        self.assertTrue(infos["_final_obs"].all())
        self.assertTrue(np.array_equal(infos["final_obs"][3], trace[-1]), "the ended episode's last observation")
        self.assertTrue(np.array_equal(obs["observation"][3], trace[0]), "the next episode started in the same step")

    def test_exploring_starts_begin_episodes_on_random_cells(self):
        plain = rarl.vector_env(None, num_envs=16)
        obs, _ = plain.reset()
        self.assertTrue(all(np.array_equal(obs[0], o) for o in obs), "without them every game starts on the start cell")
        exploring = rarl.vector_env(None, num_envs=16, exploring_starts=1.0, seed=5)
        obs, _ = exploring.reset(seed=5)
        self.assertGreater(len({o.tobytes() for o in obs}), 4, "with them the games start on cells of their own")
        again, _ = rarl.vector_env(None, num_envs=16, exploring_starts=1.0, seed=5).reset(seed=5)
        self.assertTrue(np.array_equal(obs, again), "drawn from the seed")
        with self.assertRaisesRegex(ValueError, "exploring_starts"):
            rarl.vector_env(None, exploring_starts=1.5)
        with self.assertRaisesRegex(ValueError, "exploring"):
            rarl.vector_env(GEARBOX, exploring_starts=0.5)

    def test_masked_actions_and_bad_actions(self):
        env = rarl.vector_env(GEARBOX, num_envs=3)
        obs, _ = env.reset(seed=2)
        illegal = np.array([int(np.flatnonzero(m == 0)[0]) for m in obs["action_mask"]])
        _, _, _, _, infos = env.step(illegal)
        self.assertTrue(infos["_masked_action"].all())
        self.assertTrue(np.array_equal(infos["masked_action"], illegal))
        strict = rarl.vector_env(GEARBOX, num_envs=3, strict=True)
        obs, _ = strict.reset(seed=2)
        with self.assertRaisesRegex(ValueError, "masked out"):
            strict.step(np.array([int(np.flatnonzero(m == 0)[0]) for m in obs["action_mask"]]))
        with self.assertRaisesRegex(ValueError, "integer"):
            env.step(np.full(3, 2.7))
        with self.assertRaisesRegex(ValueError, "expected 3"):
            env.step(np.zeros(4, dtype=np.int64))
        with self.assertRaisesRegex(ValueError, "integer"):
            rarl.VecGame(GEARBOX, num_games=1).step(np.full((1, 2), 2.7))


if __name__ == "__main__":
    unittest.main()
