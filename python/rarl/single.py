"""rarl.env: one agent in the Gymnasium API. On the grid the agent is alone (the robot, or the
human); on an assembly the robot plays against a scripted human (cooperative, random,
sloppy[:P] or slow[:P]) that acts by itself between the robot's decisions."""

import itertools

from . import _core, spaces
from .parallel import check_render_mode, observation_space, render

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
        self._core = _core.EnvCore(task, human=human, alone=agent)
        check_render_mode(render_mode, task, self._core)
        self.render_mode = render_mode
        self.task = task
        self.agent = agent
        self._seeds = itertools.count(1)
        self.observation_space = observation_space(self._core)
        self.action_space = spaces.discrete(self._core.num_actions)

    def reset(self, seed=None, options=None):
        """`seed` seeds whatever plays by chance in the game (a scripted human) and the action
        space's sampler."""
        if _gym is not None:
            super().reset(seed=seed)
        if seed is not None:
            self.action_space.seed(seed)
        observations, infos = self._core.reset(next(self._seeds) if seed is None else seed)
        return observations[self.agent], infos[self.agent]

    def step(self, action):
        obs, rewards, terms, truncs, infos = self._core.step({self.agent: action})
        a = self.agent
        return obs[a], rewards[a], terms[a], truncs[a], infos[a]

    def render(self):
        return render(self.render_mode, self._core)

    def close(self):
        pass
