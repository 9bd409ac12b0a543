"""The PettingZoo ParallelEnv API as its documentation states it, checked over thousands of
random steps on the grid and on an assembly, and the same actions giving the episode `rarl
rollout` plays."""

import unittest

import numpy as np

import rarl
from helpers import ACTION_LETTERS, GEARBOX, rollout


def random_episode(env, seed, check):
    """One episode of masked random actions; `check` sees every step."""
    observations, infos = env.reset(seed=seed)
    check.reset(env, observations, infos)
    steps = 0
    while env.agents:
        actions = {}
        for a in env.agents:
            obs = observations[a]
            mask = obs["action_mask"] if isinstance(obs, dict) else None
            actions[a] = env.action_space(a).sample(mask)
        before = list(env.agents)
        observations, rewards, terminations, truncations, infos = env.step(actions)
        check.step(env, before, actions, observations, rewards, terminations, truncations, infos)
        steps += 1
    return steps


class ApiProperties:
    """The properties every step must have (PettingZoo's parallel API)."""

    def __init__(self, test):
        self.t = test
        self.gone = set()
        self.history = []

    def reset(self, env, observations, infos):
        self.gone = set()
        self.t.assertEqual(env.agents, env.possible_agents)
        self.t.assertEqual(set(observations), set(env.agents))
        self.t.assertEqual(set(infos), set(env.agents))
        for a, o in observations.items():
            self.t.assertTrue(env.observation_space(a).contains(o), a)
        self.history = []

    def step(self, env, before, actions, observations, rewards, terminations, truncations, infos):
        t = self.t
        for d in (observations, rewards, terminations, truncations, infos):
            t.assertEqual(set(d), set(before), "every dict has the agents that were live at the step")
        for a in before:
            t.assertTrue(env.observation_space(a).contains(observations[a]), a)
            t.assertIsInstance(rewards[a], float)
            t.assertIsInstance(terminations[a], bool)
            t.assertIsInstance(truncations[a], bool)
            if terminations[a] or truncations[a]:
                t.assertNotIn(a, env.agents, "a done agent leaves agents")
                self.gone.add(a)
            else:
                t.assertIn(a, env.agents)
        t.assertFalse(self.gone & set(env.agents), "a done agent never comes back")
        t.assertTrue(set(env.agents) <= set(env.possible_agents))
        self.history.append((actions, observations, rewards, terminations, truncations))


def same_history(a, b):
    if len(a) != len(b):
        return False
    for (acts1, obs1, r1, te1, tr1), (acts2, obs2, r2, te2, tr2) in zip(a, b):
        if acts1 != acts2 or r1 != r2 or te1 != te2 or tr1 != tr2:
            return False
        for k in obs1:
            x, y = obs1[k], obs2[k]
            if isinstance(x, dict):
                if not all(np.array_equal(x[f], y[f]) for f in x):
                    return False
            elif not np.array_equal(x, y):
                return False
    return True


class ParallelEnvApi(unittest.TestCase):
    def check_many_episodes(self, env, episodes):
        check = ApiProperties(self)
        steps = 0
        for e in range(episodes):
            steps += random_episode(env, seed=e, check=check)
        self.assertEqual(env.agents, [])
        return steps

    def test_grid_over_thousands_of_random_steps(self):
        for task in (rarl.load_task(), rarl.load_task(rules__turns="simultaneous", rules__explored_by="any")):
            env = rarl.parallel_env(task)
            self.assertEqual(env.possible_agents, ["robot", "human"])
            self.assertEqual(env.observation_space("robot").shape, (4, 15, 7))
            self.assertEqual(env.action_space("human").n, 5)
            self.assertGreater(self.check_many_episodes(env, 40), 2000)

    def test_the_robot_alone(self):
        env = rarl.parallel_env(mode="single")
        self.assertEqual(env.possible_agents, ["robot"])
        self.check_many_episodes(env, 10)

    def test_assembly_over_thousands_of_random_steps_with_masks(self):
        for turns in ("alternating", "simultaneous"):
            env = rarl.parallel_env(rarl.load_task(GEARBOX, rules__turns=turns))
            check = ApiProperties(self)
            steps = 0
            for e in range(150):
                observations, _ = env.reset(seed=e)
                check.reset(env, observations, {a: {} for a in env.agents})
                while env.agents:
                    actions = {a: env.action_space(a).sample(observations[a]["action_mask"]) for a in env.agents}
                    for a, x in actions.items():
                        self.assertEqual(observations[a]["action_mask"][x], 1, "a sampled action respects its mask")
                    before = list(env.agents)
                    observations, rewards, terms, truncs, infos = env.step(actions)
                    check.step(env, before, actions, observations, rewards, terms, truncs, infos)
                    steps += 1
            self.assertGreater(steps, 2000)

    def test_a_masked_out_action_is_refused_when_strict(self):
        env = rarl.parallel_env(GEARBOX, strict=True)
        observations, _ = env.reset()
        mask = observations["human"]["action_mask"]
        illegal = int(np.flatnonzero(mask == 0)[0])
        with self.assertRaisesRegex(ValueError, "masked out"):
            env.step({"robot": 0, "human": illegal})
        with self.assertRaisesRegex(ValueError, "no action for the human"):
            env.step({"robot": 0})

    def test_a_masked_out_action_is_played_as_the_first_legal_one(self):
        lenient, strict = rarl.parallel_env(GEARBOX), rarl.parallel_env(GEARBOX, strict=True)
        observations, _ = lenient.reset()
        strict.reset()
        mask = observations["human"]["action_mask"]
        illegal, first = int(np.flatnonzero(mask == 0)[0]), int(np.flatnonzero(mask == 1)[0])
        got = lenient.step({"robot": 0, "human": illegal})
        want = strict.step({"robot": 0, "human": first})
        self.assertEqual(got[4]["human"]["masked_action"], illegal)
        self.assertNotIn("masked_action", got[4]["robot"], "the robot does not decide at t = 0: its action is ignored")
        for a in ("robot", "human"):
            self.assertTrue(np.array_equal(got[0][a]["observation"], want[0][a]["observation"]), a)
        self.assertTrue(np.array_equal(lenient.state(), strict.state()))

    def test_unmasked_samples_play_every_episode_to_its_end(self):
        """What the ecosystems' test suites and vectorising wrappers do: step with action-space
        samples that ignore the masks (PettingZoo's parallel_seed_test, Gymnasium's check_env)."""
        for task in (GEARBOX, None):
            env = rarl.parallel_env(task)
            for seed in range(20):
                env.reset(seed=seed)
                steps = 0
                while env.agents:
                    _, _, terms, truncs, _ = env.step({a: env.action_space(a).sample() for a in env.agents})
                    steps += 1
                self.assertTrue(all(terms.values()) or all(truncs.values()))

    def test_max_cycles_truncates_every_agent(self):
        env = rarl.parallel_env(GEARBOX, max_cycles=5)
        observations, _ = env.reset(seed=1)
        for step in range(5):
            self.assertEqual(env.agents, env.possible_agents)
            actions = {a: env.action_space(a).sample(observations[a]["action_mask"]) for a in env.agents}
            observations, _, terms, truncs, _ = env.step(actions)
        self.assertEqual(env.agents, [])
        self.assertTrue(all(truncs.values()))
        self.assertFalse(any(terms.values()))
        with self.assertRaisesRegex(ValueError, "after the episode ended"):
            env.step({"robot": 0, "human": 0})
        env.reset()
        self.assertEqual(env.agents, env.possible_agents, "reset starts the count again")
        for bad in (0, 2.5, True):
            with self.assertRaisesRegex(ValueError, "max_cycles"):
                rarl.parallel_env(GEARBOX, max_cycles=bad)

    def test_pickles_and_deep_copies_mid_episode(self):
        import copy
        import pickle

        for task in (GEARBOX, None):
            env = rarl.parallel_env(task, max_cycles=40)
            observations, _ = env.reset(seed=3)
            for _ in range(6):
                actions = {a: env.action_space(a).sample(mask=observations[a]["action_mask"]) if isinstance(observations[a], dict)
                           else env.action_space(a).sample() for a in env.agents}
                observations, *_ = env.step(actions)
            for twin in (pickle.loads(pickle.dumps(env)), copy.deepcopy(env)):
                self.assertEqual(twin.agents, env.agents)
                self.assertTrue(np.array_equal(twin.state(), env.state()))
                mine, theirs = env, twin
                if task is GEARBOX:  # the copy goes on as the original: the same samples, the same steps
                    mine, theirs = copy.deepcopy(env), twin
                    for _ in range(4):
                        if not mine.agents:
                            break
                        acts = {a: mine.action_space(a).sample() for a in mine.agents}
                        self.assertEqual(acts, {a: theirs.action_space(a).sample() for a in theirs.agents})
                        got, want = mine.step(acts), theirs.step(acts)
                        self.assertEqual(got[1], want[1])
                        self.assertEqual(got[4], want[4])
                    self.assertTrue(np.array_equal(mine.state(), theirs.state()))
        fresh = pickle.loads(pickle.dumps(rarl.parallel_env(GEARBOX)))
        self.assertEqual(fresh.agents, [])
        fresh.reset()

    def test_metadata_says_what_the_env_renders(self):
        self.assertNotIn("rgb_array", rarl.parallel_env(GEARBOX).metadata["render_modes"])
        self.assertIn("rgb_array", rarl.parallel_env().metadata["render_modes"])
        self.assertGreater(rarl.parallel_env().metadata["render_fps"], 0)
        for mode in rarl.parallel_env(GEARBOX).metadata["render_modes"]:
            rarl.parallel_env(GEARBOX, render_mode=mode)  # every mode it lists, it takes

    def test_reset_with_a_seed_is_reproducible(self):
        for task in (None, GEARBOX):
            env = rarl.parallel_env(task)
            runs = []
            for _ in range(2):
                check = ApiProperties(self)
                random_episode(env, seed=7, check=check)
                runs.append(check.history)
            self.assertTrue(same_history(runs[0], runs[1]))
            other = ApiProperties(self)
            random_episode(env, seed=8, check=other)
            self.assertFalse(same_history(runs[0], other.history), "another seed, another episode")

    def test_the_same_actions_give_the_episode_rarl_rollout_plays(self):
        env = rarl.parallel_env()
        check = ApiProperties(self)
        random_episode(env, seed=3, check=check)
        letters = {"robot": "", "human": ""}
        records = []
        for actions, _, rewards, _, _ in check.history:
            for a in ("human", "robot"):  # rollout prints the human's record first
                if a in actions:
                    letters[a] += ACTION_LETTERS[int(actions[a])]
                    records.append((a, rewards[a]))
        lines = rollout("--mode", "multi", "--robot", letters["robot"], "--human", letters["human"])
        self.assertEqual([(r["agent"], r["reward"]) for r in lines[:-1]], records)
        self.assertEqual(lines[-1]["steps"], len(check.history))

    def test_the_same_assembly_actions_give_the_rollout(self):
        env = rarl.parallel_env(GEARBOX)
        ops = env.task.operations
        n = len(ops)

        def token(i):
            if i < 2:
                return ("wait", "await")[i]
            return f"{('start', 'rework', 'hold')[(i - 2) // n]}:{ops[(i - 2) % n]}"

        for seed in range(5):
            observations, infos = env.reset(seed=seed)
            tokens = {"robot": [], "human": []}
            returns = {"robot": 0.0, "human": 0.0}
            while env.agents:
                actions = {a: env.action_space(a).sample(observations[a]["action_mask"]) for a in env.agents}
                for a in ("robot", "human"):
                    if infos[a]["deciding"]:
                        tokens[a].append(token(int(actions[a])))
                observations, rewards, _, _, infos = env.step(actions)
                for a in rewards:
                    returns[a] += rewards[a]
            lines = rollout("--task", GEARBOX, "--robot", ",".join(tokens["robot"]), "--human", ",".join(tokens["human"]))
            self.assertTrue(lines[-1]["terminated"])
            self.assertEqual(lines[-1]["makespan"], infos["robot"]["t"])
            self.assertAlmostEqual(lines[-1]["returns"]["robot"], returns["robot"])
            self.assertAlmostEqual(lines[-1]["returns"]["human"], returns["human"])

    def test_rgb_array_draws_the_grid_as_rarl_render_does(self):
        env = rarl.parallel_env(render_mode="rgb_array")
        env.reset()
        picture = env.render()
        self.assertEqual((picture.shape, picture.dtype), ((15 * 40, 7 * 40, 3), np.uint8))

        def centre(row, col):  # 0-based cell
            return tuple(int(v) for v in picture[row * 40 + 20, col * 40 + 20])

        self.assertEqual(centre(9, 2), (215, 30, 30), "the robot, red, on its start")
        self.assertEqual(centre(10, 2), (30, 165, 50), "the human, green, on its start")
        self.assertEqual(centre(0, 0), (0, 0, 0), "an obstacle, black")
        env.step({"robot": 1, "human": 4})  # the robot tries down: the human is there, it stays
        self.assertEqual(tuple(int(v) for v in env.render()[9 * 40 + 20, 2 * 40 + 20]), (215, 30, 30))
        with self.assertRaisesRegex(ValueError, "rgb_array"):
            rarl.parallel_env(GEARBOX, render_mode="rgb_array")

    def test_state_render_and_bad_arguments(self):
        env = rarl.parallel_env(render_mode="ansi")
        env.reset()
        self.assertTrue(env.state_space.contains(env.state()))
        self.assertIn("R", env.render())
        with self.assertRaises(ValueError):
            rarl.parallel_env(render_mode="rgb")
        with self.assertRaisesRegex(ValueError, "not an action"):
            env.step({"robot": 9, "human": 0})
        with self.assertRaisesRegex(ValueError, "unknown agent"):
            env.step({"robot": 0, "human": 0, "cat": 1})


if __name__ == "__main__":
    unittest.main()
