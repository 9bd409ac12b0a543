"""rarl.env: one agent in the Gymnasium API. On the grid the agent is alone (the robot, or the
human); on an assembly the robot plays against a scripted human (cooperative, random,
sloppy[:P] or slow[:P]) that acts by itself between the robot's decisions."""

import itertools

from . import _core, spaces
from .parallel import check_render_mode, render

try:
    import gymnasium as _gym

    _Base = _gym.Env
except ImportError:  # the same API without the base class
    _gym = None
    _Base = object


class Env(_Base):
    metadata = {"render_modes": ["ansi", "human", "rgb_array"]}

    def __init__(self, task, agent="robot", human="cooperative", render_mode=None):
        if agent not in ("robot", "human"):
            raise ValueError(f"agent: expected 'robot' or 'human', not {agent!r}")
        check_render_mode(render_mode, task)
        self.render_mode = render_mode
        self.task = task
        self.agent = agent
        self._seeds = itertools.count(1)
        if task.kind == "grid":
            self._core = _core.GridCore(task, "single" if agent == "robot" else "single-human")
            self.observation_space = spaces.box(0.0, 1.0, tuple(self._core.observation_shape))
            self.action_space = spaces.discrete(5)
        else:
            if agent != "robot":
                raise ValueError("agent: on an assembly the learning agent is the robot (the human is scripted: human=...)")
            self._core = _core.AssemblyWithHuman(task, human)
            n, a = self._core.observation_size, self._core.num_actions
            self.observation_space = spaces.dictionary(
                {"observation": spaces.box(0.0, float("inf"), (n,)), "action_mask": spaces.box(0, 1, (a,), dtype="int8")}
            )
            self.action_space = spaces.discrete(a)

    def reset(self, seed=None, options=None):
        """`seed` seeds the scripted human of an assembly and the action space's sampler."""
        if _gym is not None:
            super().reset(seed=seed)
        if seed is not None:
            self.action_space.seed(seed)
        if self.task.kind == "grid":
            observations, infos = self._core.reset()
            return observations[self.agent], infos[self.agent]
        return self._core.reset(next(self._seeds) if seed is None else seed)

    def step(self, action):
        if self.task.kind == "grid":
            obs, rewards, terms, truncs, infos = self._core.step({self.agent: action})
            a = self.agent
            return obs[a], rewards[a], terms[a], truncs[a], infos[a]
        return self._core.step(int(action))

    def render(self):
        return render(self.render_mode, self._core)

    def close(self):
        pass
