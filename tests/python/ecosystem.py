"""Minimal, faithful versions of what the ecosystems' own checks assert, written for rarl because
neither PettingZoo nor Gymnasium can be installed here (no package registry; not on Debian):
PettingZoo 1.24+'s parallel_api_test, parallel_seed_test and the parallel half of
max_cycles_test, the AEC tests through a brief parallel_to_aec (api_test, seed_test,
state_test) and render_test, and Gymnasium 1.x's check_env (its reset, seeding, step and space
checks). Each asserts what the original asserts; warnings of the originals are assertions here."""

import numpy as np


def equivalent(a, b):
    """Gymnasium's data_equivalence: the same structure, dtypes and values."""
    if type(a) is not type(b):
        return False
    if isinstance(a, dict):
        return a.keys() == b.keys() and all(equivalent(a[k], b[k]) for k in a)
    if isinstance(a, (tuple, list)):
        return len(a) == len(b) and all(equivalent(x, y) for x, y in zip(a, b))
    if isinstance(a, np.ndarray):
        return a.shape == b.shape and a.dtype == b.dtype and bool(np.all(a == b))
    return a == b


def sample_action(env, observations, agent):
    o = observations[agent]
    if isinstance(o, dict) and "action_mask" in o:
        return env.action_space(agent).sample(mask=o["action_mask"])
    return env.action_space(agent).sample()


def parallel_api_check(env, num_cycles=1000):
    """parallel_api_test: reset(seed, options); observations in their spaces; every dict keyed by
    the agents live at the step; no agent revived; agents = live agents; the same space objects."""
    env.max_cycles = num_cycles
    observations, _ = env.reset(seed=0, options={"options": 1})
    for a in env.agents:
        assert env.observation_space(a).contains(observations[a]), f"{a}: observation after reset(seed)"
    for _ in range(2):
        observations, infos = env.reset()
        assert isinstance(observations, dict) and isinstance(infos, dict)
        assert set(env.agents) <= set(observations) and set(env.agents) <= set(infos)
        for a in env.agents:
            assert env.observation_space(a).contains(observations[a]), f"{a}: observation after reset()"
        live, finished = set(env.agents), set()
        for _ in range(num_cycles):
            actions = {a: sample_action(env, observations, a) for a in env.agents}
            observations, rewards, terminated, truncated, infos = env.step(actions)
            for d in (observations, rewards, terminated, truncated, infos):
                assert isinstance(d, dict)
                assert set(d) == live, f"keys {set(d)} for the live agents {live}"
            for a in env.agents:
                assert a not in finished, "an agent cannot be revived once done"
                assert a in env.possible_agents
                assert env.observation_space(a).contains(observations[a]), f"{a}: observation after step()"
                assert env.observation_space(a) is env.observation_space(a)
                assert env.action_space(a) is env.action_space(a)
            done = {a for a in live if terminated[a] or truncated[a]}
            finished |= done
            live -= done
            assert set(env.agents) == live, f"{env.agents} != {live}"
            if not env.agents:
                assert finished == set(env.possible_agents), "no agents left, yet not all of them done"
                break


def parallel_seed_check(make_env, num_cycles=500):
    """parallel_seed_test: two envs reset with seed 42, their action spaces seeded alike, stepped
    with unmasked samples, give equal observations, rewards, ends and infos."""
    one, two = make_env(), make_env()
    for env in (one, two):
        env.reset(seed=42)
        for i, a in enumerate(env.agents):
            env.action_space(a).seed(42 + i)
            env.observation_space(a).seed(42 + i)
        env.reset(seed=42)
        for i, a in enumerate(env.agents):
            env.action_space(a).seed(42 + i)
    steps = 0
    while one.agents:
        a1 = {a: one.action_space(a).sample() for a in one.agents}
        a2 = {a: two.action_space(a).sample() for a in two.agents}
        assert equivalent(a1, a2), "the action spaces' seeds"
        r1, r2 = one.step(a1), two.step(a2)
        for x, y, what in zip(r1, r2, ("observations", "rewards", "terminations", "truncations", "infos")):
            assert equivalent(x, y), what
        steps += 1
        if steps >= num_cycles * len(one.possible_agents):
            break
    one.close()
    two.close()


def max_cycles_check(make_env, max_cycles=5):
    """max_cycles_test, parallel half: with max_cycles = 5, an episode of unmasked samples ends
    after exactly 5 steps (the game itself is longer)."""
    env = make_env(max_cycles)
    env.reset()
    for step in range(max_cycles + 10):
        _, _, terminated, truncated, _ = env.step({a: env.action_space(a).sample() for a in env.agents})
        if all(terminated.values()) or all(truncated.values()):
            break
    assert step + 1 == max_cycles, f"ended after {step + 1} steps"


def check_env(env):
    """Gymnasium's check_env: spaces, reset(seed) deterministic and giving observations in the
    space and a dict info, reset() after it still in the space, step's 5-tuple of the right types
    with unmasked samples, the seeded action space deterministic, render modes in metadata."""
    assert "render_modes" in env.metadata
    for mode in env.metadata["render_modes"]:
        assert mode in ("human", "ansi", "rgb_array", "rgb_array_list", "ansi_list"), mode
    first, info = env.reset(seed=123)
    assert env.observation_space.contains(first), "the observation of reset(seed) is in the space"
    assert isinstance(info, dict)
    again, _ = env.reset(seed=123)
    assert equivalent(first, again), "reset(seed=123) twice: the same observation"
    seq = []
    for seed in (123, None):
        obs, _ = env.reset(seed=seed)
        assert env.observation_space.contains(obs)
        env.action_space.seed(123)
        trace = []
        for _ in range(30):
            result = env.step(env.action_space.sample())
            assert isinstance(result, tuple) and len(result) == 5
            obs, reward, terminated, truncated, info = result
            assert env.observation_space.contains(obs), "the observation of step is in the space"
            assert isinstance(reward, (int, float, np.floating)) and not isinstance(reward, bool)
            assert isinstance(terminated, (bool, np.bool_)) and isinstance(truncated, (bool, np.bool_))
            assert isinstance(info, dict)
            trace.append((obs, reward, terminated, truncated))
            if terminated or truncated:
                break
        seq.append(trace)
    obs, _ = env.reset(seed=123)
    env.action_space.seed(123)
    replay = []
    for _ in range(len(seq[0])):
        o, r, te, tr, _ = env.step(env.action_space.sample())
        replay.append((o, r, te, tr))
    assert equivalent(replay, seq[0]), "the same seed, the same steps"
    env.close()


class ParallelToAec:
    """What PettingZoo's parallel_to_aec makes of a parallel env, in brief: the live agents act in
    turn (agent_iter, last, step); the last one's action steps the parallel env with everyone's;
    an agent that is done is stepped once more with None, which removes it."""

    def __init__(self, env):
        self.env = env
        self.metadata = {**env.metadata, "is_parallelizable": True}
        self.render_mode = env.render_mode
        self.possible_agents = env.possible_agents
        self.state_space = env.state_space

    def observation_space(self, agent):
        return self.env.observation_space(agent)

    def action_space(self, agent):
        return self.env.action_space(agent)

    def reset(self, seed=None, options=None):
        self._observations, self.infos = self.env.reset(seed=seed, options=options)
        self.agents = list(self.env.agents)
        self._order, self._actions = list(self.agents), {}
        self.agent_selection = self._order[0]
        self.terminations = {a: False for a in self.agents}
        self.truncations = {a: False for a in self.agents}
        self.rewards = {a: 0 for a in self.agents}
        self._cumulative_rewards = {a: 0 for a in self.agents}

    def observe(self, agent):
        return self._observations[agent]

    def last(self):
        a = self.agent_selection
        return self._observations[a], self._cumulative_rewards[a], self.terminations[a], self.truncations[a], self.infos[a]

    def agent_iter(self, max_iter=2**63):
        for _ in range(max_iter):
            if not self.agents:
                return
            yield self.agent_selection

    def step(self, action):
        a = self.agent_selection
        if self.terminations[a] or self.truncations[a]:
            assert action is None, "a done agent steps with None"
            self.agents.remove(a)
            for d in (self.terminations, self.truncations, self.rewards, self._cumulative_rewards, self.infos):
                del d[a]
            self._select_next_dead_or_first()
            return
        self._actions[a] = action
        position = self._order.index(a)
        if position + 1 < len(self._order):
            self.agent_selection = self._order[position + 1]
            return
        observations, rewards, terminations, truncations, infos = self.env.step(self._actions)
        self._observations.update(observations)
        self.terminations, self.truncations = dict(terminations), dict(truncations)
        self.rewards, self._cumulative_rewards, self.infos = dict(rewards), dict(rewards), dict(infos)
        self.agents = list(observations)  # the agents of the step: the done ones leave after their None
        self._order, self._actions = list(self.env.agents), {}
        self._select_next_dead_or_first()

    def _select_next_dead_or_first(self):
        dead = [a for a in self.agents if self.terminations[a] or self.truncations[a]]
        if dead:
            self.agent_selection = dead[0]
        elif self._order:
            self.agent_selection = self._order[0]

    def state(self):
        return self.env.state()

    def render(self):
        return self.env.render()

    def close(self):
        self.env.close()


def aec_api_check(env, num_cycles=1000):
    """api_test through parallel_to_aec: every agent_iter step's last() gives an observation in
    its space, a float reward, bool ends and a dict info; the agent selected is live; done agents
    step with None and leave; the episode ends with no agents; state() is in state_space
    (state_test) throughout."""
    env.reset(seed=0)
    assert env.agents == env.possible_agents
    assert env.state_space.contains(env.state())
    steps = 0
    for agent in env.agent_iter(num_cycles * len(env.possible_agents)):
        assert agent in env.agents
        observation, reward, terminated, truncated, info = env.last()
        assert env.observation_space(agent).contains(observation), agent
        assert isinstance(reward, (int, float)) and not isinstance(reward, bool)
        assert isinstance(terminated, bool) and isinstance(truncated, bool)
        assert isinstance(info, dict)
        if terminated or truncated:
            action = None
        elif isinstance(observation, dict) and "action_mask" in observation:
            action = env.action_space(agent).sample(observation["action_mask"])
        else:
            action = env.action_space(agent).sample()
        env.step(action)
        assert env.state_space.contains(env.state())
        steps += 1
    return steps


def aec_seed_check(make_env, num_cycles=500):
    """seed_test through parallel_to_aec: two envs reset with seed 42, action spaces seeded alike,
    give the same agents, observations, rewards, ends, infos and masks at every turn."""
    one, two = make_env(), make_env()
    for env in (one, two):
        env.reset(seed=42)
        for i, a in enumerate(env.agents):
            env.action_space(a).seed(42 + i)
    turns = 0
    for a1, a2 in zip(one.agent_iter(), two.agent_iter()):
        assert a1 == a2
        l1, l2 = one.last(), two.last()
        assert equivalent(l1, l2), "the same turn, the same last()"
        if l1[2] or l1[3]:
            break
        mask = l1[0].get("action_mask") if isinstance(l1[0], dict) else None
        x1, x2 = one.action_space(a1).sample(mask), two.action_space(a2).sample(mask)
        assert equivalent(x1, x2)
        one.step(x1)
        two.step(x2)
        turns += 1
        if turns >= num_cycles * len(one.possible_agents):
            break


def render_check(env):
    """render_test: every render mode the metadata lists renders (text for ansi, an RGB image for
    rgb_array)."""
    for mode in env.metadata["render_modes"]:
        if mode == "human":
            continue
        e = env.__class__(env.task, render_mode=mode)
        e.reset(seed=1)
        picture = e.render()
        if mode == "ansi":
            assert isinstance(picture, str) and picture
        else:
            assert picture.ndim == 3 and picture.shape[2] == 3 and picture.dtype == np.uint8
