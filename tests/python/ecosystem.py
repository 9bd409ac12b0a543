"""Minimal, faithful versions of what the ecosystems' own checks assert, written for rarl because
neither PettingZoo nor Gymnasium can be installed here (no package registry; not on Debian):
PettingZoo 1.24+'s parallel_api_test, parallel_seed_test and the parallel half of
max_cycles_test, and Gymnasium 1.x's check_env (its reset, seeding, step and space checks).
Each asserts what the original asserts; warnings of the originals are assertions here. Not
covered: the AEC tests through parallel_to_aec (api_test, seed_test, state_test, render_test)."""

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
