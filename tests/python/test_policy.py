"""rarl.load_policy: a trained robot loaded from Python picks the greedy actions `rarl eval`
picks — the same episode, returns and makespan — and decides a batch as it decides each row."""

import json
import unittest

import numpy as np

import rarl
from helpers import ACTION_LETTERS, GEARBOX, run_rarl, scratch_dir, train


class TrainedPolicies(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        small = ["--set", "train.total_steps=8192", "--set", "train.num_games=16", "--set", "train.rollout_steps=32"]
        cls.grid_run = train(scratch_dir("grid") + "/workcell", *small)
        cls.assembly_run = train(scratch_dir("gearbox") + "/gearbox", "--task", GEARBOX, *small)

    def test_the_grid_robot_plays_the_episode_rarl_eval_plays(self):
        policy = rarl.load_policy(self.grid_run)
        self.assertIsNone(policy.human)
        self.assertEqual(policy.task.kind, "grid")
        script = "DRRDDDLLUWRR"
        env = rarl.parallel_env(policy.task)
        obs, _ = env.reset()
        returns, steps, played = {"robot": 0.0, "human": 0.0}, 0, 0
        while env.agents:
            actions = {}
            if "robot" in env.agents:
                actions["robot"] = policy.act(obs["robot"])
            if "human" in env.agents:
                actions["human"] = ACTION_LETTERS.index(script[played]) if played < len(script) else 4
                played += 1
            obs, rewards, _, _, _ = env.step(actions)
            for a, r in rewards.items():
                returns[a] += r
            steps += 1
        code, out, err = run_rarl("eval", self.grid_run, "--greedy", "--human", "scripted:" + script, "--episodes", "1", "--json")
        self.assertEqual(code, 0, err)
        e = json.loads(out)
        self.assertAlmostEqual(e["robot"]["mean_return"], returns["robot"])
        self.assertAlmostEqual(e["human"]["mean_return"], returns["human"])
        self.assertEqual(e["robot"]["mean_length"], steps)

    def test_the_assembly_robot_reaches_the_makespan_rarl_eval_reports(self):
        policy = rarl.load_policy(self.assembly_run)
        env = rarl.env(policy.task, human="cooperative")
        obs, _ = env.reset(seed=1)
        while True:
            action = policy.act(obs)  # the observation dict brings its mask
            self.assertEqual(obs["action_mask"][action], 1)
            obs, _, terminated, truncated, info = env.step(action)
            if terminated or truncated:
                break
        code, out, err = run_rarl("eval", self.assembly_run, "--greedy", "--episodes", "1", "--json")
        self.assertEqual(code, 0, err)
        self.assertEqual(json.loads(out)["mean_makespan"], info["t"])

    def test_a_batch_is_decided_as_each_of_its_rows(self):
        policy = rarl.load_policy(self.assembly_run)
        vg = rarl.VecGame(policy.task, num_games=32)
        rng = np.random.default_rng(2)
        for _ in range(20):
            masks = vg.action_masks[:, 0]
            batch = policy.act(vg.observations[:, 0], masks)
            self.assertEqual(batch.dtype, np.int32)
            for g in range(32):
                self.assertEqual(batch[g], policy.act(vg.observations[g, 0], masks[g]))
                self.assertTrue(masks[g, batch[g]])
            actions = np.argmax(rng.random(vg.action_masks.shape) * vg.action_masks, axis=-1).astype(np.int32)
            actions[:, 0] = batch
            vg.step(actions)
        sampled = policy.act(vg.observations[:, 0], vg.action_masks[:, 0], greedy=False)
        self.assertTrue(all(vg.action_masks[g, 0, sampled[g]] for g in range(32)))

    def test_bad_runs_and_observations(self):
        with self.assertRaises(ValueError):
            rarl.load_policy(scratch_dir("empty"))
        policy = rarl.load_policy(self.grid_run)
        with self.assertRaisesRegex(ValueError, "observations"):
            policy.act(np.zeros((3, 7)))
        with self.assertRaisesRegex(ValueError, "no trained human"):
            rarl.AgentPolicy(policy._core, "human").act(np.zeros((4, 15, 7)))


if __name__ == "__main__":
    unittest.main()
