"""rarl.vector_env: N games of the robot alone in the Gymnasium vector API (a
gymnasium.vector.VectorEnv when gymnasium can be imported), over VecGame's C++ batch."""

import numpy as np

from . import _core, spaces
from .parallel import observation_space

try:
    import gymnasium as _gym
    from gymnasium.vector import VectorEnv as _Base
    from gymnasium.vector.utils import batch_space as _batch_space
except ImportError:  # the same API without the base class
    _gym, _Base, _batch_space = None, object, None


def _batched(space, n):
    """The space of n of `space`'s values stacked (gymnasium's batch_space where it is there)."""
    if _batch_space is not None:
        return _batch_space(space, n)
    if isinstance(space, spaces.Dict):
        return spaces.Dict({k: _batched(s, n) for k, s in space.spaces.items()})
    if isinstance(space, spaces.Discrete):
        return spaces.Box(0, space.n - 1, (n,), dtype=np.int64)
    return spaces.Box(space.low.flat[0], space.high.flat[0], (n, *space.shape), dtype=space.dtype)


class VectorEnv(_Base):
    """num_envs games of the robot alone: the grid's robot (mode "single") or an assembly's robot
    against a scripted human that plays inside the batch. reset(seed=None, options=None) ->
    (observations, infos); step(actions [num_envs]) -> (observations, rewards, terminations,
    truncations, infos), every array a copy (VecGame's own arrays are views of the C++ buffers).

    Same-step autoreset (metadata["autoreset_mode"]): a game that ends starts its next episode in
    the same step; the ended one's last observation is infos["final_obs"][i], where
    infos["_final_obs"][i] is True. On an assembly each observation is {"observation",
    "action_mask"}; an action the mask rules out is played as the first one it allows
    (infos["masked_action"][i], where infos["_masked_action"][i]), or with strict=True a
    ValueError. reset(seed) starts every game again with the scripted human (or the grid's
    exploring starts: exploring_starts, the share of episodes begun on a random open cell, as
    rarl's trainer uses them) seeded from it."""

    def __init__(self, task, num_envs=1, human="cooperative", seed=0, strict=False, exploring_starts=0.0):
        self.task, self.num_envs, self._human, self._strict = task, int(num_envs), human, bool(strict)
        self._exploring_starts = float(exploring_starts)
        self._core = self._make(seed)
        probe = _core.EnvCore(task, human=human, alone="robot")  # one game: its spaces, as rarl.env has them
        self.single_observation_space = observation_space(probe)
        self.single_action_space = spaces.discrete(probe.num_actions)
        self.observation_space = _batched(self.single_observation_space, self.num_envs)
        self.action_space = _batched(self.single_action_space, self.num_envs)
        self._masked = probe.masked
        mode = _gym.vector.AutoresetMode.SAME_STEP if _gym is not None and hasattr(_gym.vector, "AutoresetMode") else "SameStep"
        self.metadata = {"autoreset_mode": mode, "render_modes": []}
        self.render_mode = None
        self.closed = False

    def _make(self, seed):
        if self.task.kind == "assembly":
            return _core.VecGameCore(self.task, self.num_envs, int(seed), "multi", self._human, self._exploring_starts)
        return _core.VecGameCore(self.task, self.num_envs, int(seed), "single", "", self._exploring_starts)

    def _observations(self, rows):
        if not self._masked:
            return np.array(rows[:, 0])
        return {"observation": np.array(rows[:, 0]), "action_mask": self._core.action_masks[:, 0].astype(np.int8)}

    def reset(self, seed=None, options=None):
        if seed is not None:
            seed = seed if isinstance(seed, int) else seed[0]  # gymnasium also passes a seed per env
            self._core = self._make(seed)
            self.action_space.seed(seed)
        else:
            self._core.reset()
        return self._observations(self._core.observations), {}

    def step(self, actions):
        actions = np.asarray(actions)
        if actions.shape != (self.num_envs,):
            raise ValueError(f"actions: expected {self.num_envs} action indices, got shape {actions.shape}")
        if actions.dtype.kind not in "iu":
            raise ValueError(f"actions: expected integer action indices, got an array of {actions.dtype}")
        infos = {}
        if self._masked and not self._strict:
            masks = self._core.action_masks[:, 0]
            inside = (actions >= 0) & (actions < masks.shape[1])
            ruled_out = inside & ~masks[np.arange(self.num_envs), np.where(inside, actions, 0)]
            if ruled_out.any():
                infos["masked_action"] = np.where(ruled_out, actions, -1)
                infos["_masked_action"] = ruled_out
                actions = np.where(ruled_out, masks.argmax(axis=1), actions)
        self._core.step(actions.astype(np.int32).reshape(self.num_envs, 1))
        terminations = np.array(self._core.terminated)
        truncations = np.array(self._core.truncated)
        ended = terminations | truncations
        if ended.any():
            infos["final_obs"] = self._final(ended)
            infos["_final_obs"] = ended
        rewards = np.array(self._core.rewards[:, 0], dtype=np.float64)
        return self._observations(self._core.observations), rewards, terminations, truncations, infos

    def _final(self, ended):
        out = np.empty(self.num_envs, dtype=object)
        rows = self._core.final_observations[:, 0]
        for i in np.flatnonzero(ended):
            out[i] = np.array(rows[i])
        return out

    def close(self, **kwargs):
        self.closed = True
