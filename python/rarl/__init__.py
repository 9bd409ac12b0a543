"""rarl from Python: the grid world and the shared-state assembly game of rarl, at C++ speed,
in the PettingZoo parallel API (parallel_env), the Gymnasium API (env), as a batched game with
NumPy arrays over the C++ buffers (VecGame), and the trained policies of run folders
(load_policy). Bad input is a ValueError with the command line's located message.

    import rarl
    env = rarl.parallel_env()                      # the built-in workcell case study
    observations, infos = env.reset(seed=1)
    while env.agents:
        actions = {a: env.action_space(a).sample() for a in env.agents}
        observations, rewards, terminations, truncations, infos = env.step(actions)
"""

import json as _json
import os as _os

from . import _core
from .parallel import ParallelEnv
from .policy import AgentPolicy, Policy
from .single import Env
from .vector import VectorEnv

Task = _core.Task

__all__ = ["load_task", "parallel_env", "env", "vector_env", "VecGame", "load_policy", "Task", "ParallelEnv", "Env", "VectorEnv",
           "Policy", "AgentPolicy"]


def _yaml_value(v):
    if isinstance(v, bool):
        return "true" if v else "false"
    if isinstance(v, str):
        return v
    return _json.dumps(v)  # numbers, lists and mappings: JSON is YAML


def load_task(path=None, overrides=None, **sets):
    """A task file (the built-in workcell case study when `path` is None), with overrides as the
    command line's --set KEY=VALUE: a dict {"rules.turns": "simultaneous"} or keywords, in which
    a double underscore stands for the dot (rules__turns="simultaneous")."""
    pairs = [(k, _yaml_value(v)) for k, v in (overrides or {}).items()]
    pairs += [(k.replace("__", "."), _yaml_value(v)) for k, v in sets.items()]
    return _core.load_task(None if path is None else _os.fspath(path), pairs)


def _task(task):
    if task is None or isinstance(task, (str, _os.PathLike)):
        return load_task(task)
    if isinstance(task, _core.Task):
        return task
    raise TypeError(f"task: expected a rarl.Task, a path or None, not {type(task).__name__}")


def parallel_env(task=None, render_mode=None, mode="multi", max_cycles=None, strict=False):
    """Both agents in the PettingZoo ParallelEnv API (grid mode "single": the robot alone).
    An action a mask rules out is played as the first one it allows (info: `masked_action`), or
    with strict=True a ValueError; max_cycles truncates every agent after that many steps."""
    return ParallelEnv(_task(task), render_mode=render_mode, mode=mode, max_cycles=max_cycles, strict=strict)


def env(task=None, agent="robot", human="cooperative", render_mode=None, strict=False):
    """One agent in the Gymnasium API: on the grid alone, on an assembly against a scripted human.
    An action its mask rules out is played as the first one it allows, or with strict=True a
    ValueError."""
    return Env(_task(task), agent=agent, human=human, render_mode=render_mode, strict=strict)


def vector_env(task=None, num_envs=1, human="cooperative", seed=0, strict=False, exploring_starts=0.0):
    """num_envs games of the robot alone in the Gymnasium vector API: on the grid alone (with
    exploring starts if asked), on an assembly against a scripted human; same-step autoreset
    (infos["final_obs"])."""
    return VectorEnv(_task(task), num_envs=num_envs, human=human, seed=seed, strict=strict, exploring_starts=exploring_starts)


class VecGame(_core.VecGameCore):
    """num_games games stepped together (the learner's batched game). Arrays — observations,
    action_masks, deciding, rewards, shaped_rewards, terminated, truncated, final_observations,
    episode_returns, episode_lengths — are read-only views of the C++ buffers, [game][agent]...;
    step(actions) takes int32 [num_games, len(agents)]. A game that ends resets itself in the same
    step; its last observation is in final_observations. Grid modes: "multi" (both agents),
    "single" (the robot alone), "single-human"; on an assembly `human` names a scripted human that
    plays inside the batch (then only the robot has a slot). exploring_starts (the grid): the
    share of episodes begun on a random open cell, drawn from `seed`, as rarl's trainer does."""

    def __init__(self, task=None, num_games=1, seed=0, mode="multi", human=None, exploring_starts=0.0):
        super().__init__(_task(task), int(num_games), int(seed), mode, human or "", float(exploring_starts))


def load_policy(run_dir):
    """The trained agents of a run folder written by `rarl train`."""
    return Policy(run_dir)
