"""rarl.env: one agent in the Gymnasium API. On the grid the agent is alone (the robot, or the
human); on an assembly the robot plays against a scripted human (cooperative, random,
sloppy[:P] or slow[:P]) that acts by itself between the robot's decisions."""

import numpy as np

from . import _core, spaces
from .parallel import check_render_mode, instance_metadata, observation_space, playable, render

try:
    import gymnasium as _gym

    _Base = _gym.Env
except ImportError:  # the same API without the base class
    _gym = None
    _Base = object


class Env(_Base):
    """One agent. An action its mask rules out is played as the first action the mask allows,
    and that step's info says so (`masked_action`: the action given); with strict=True it is a
    ValueError instead. Environments pickle and deep-copy (the copy replays the episode)."""

    metadata = {"render_modes": ["ansi", "human", "rgb_array"], "render_fps": 4}

    def __init__(self, task, agent="robot", human="cooperative", render_mode=None, strict=False):
        if agent not in ("robot", "human"):
            raise ValueError(f"agent: expected 'robot' or 'human', not {agent!r}")
        self._core = _core.EnvCore(task, human=human, alone=agent)
        check_render_mode(render_mode, task, self._core)
        self.metadata = instance_metadata(Env, self._core)
        self.render_mode = render_mode
        self.task = task
        self.agent = agent
        self._human, self._strict = human, bool(strict)
        self._rng = None     # the env's own np_random where gymnasium is not there to keep one
        self._last = None    # the last observation: the mask an action is judged by
        self._episode = None  # (the game's seed, the actions played since reset)
        self.observation_space = observation_space(self._core)
        self.action_space = spaces.discrete(self._core.num_actions)

    def _np_random(self):
        if _gym is not None:
            return self.np_random
        if self._rng is None:
            self._rng = np.random.default_rng()
        return self._rng

    def reset(self, seed=None, options=None):
        """`seed` seeds the env's np_random, whatever plays by chance in the game (a scripted
        human: `seed` itself, or unseeded a number drawn from np_random) and the action space's
        sampler, so that reset(seed=s) then reset() is the same sequence every time."""
        if _gym is not None:
            super().reset(seed=seed)
        elif seed is not None:
            self._rng = np.random.default_rng(seed)
        if seed is not None:
            self.action_space.seed(seed)
        game_seed = int(seed) if seed is not None else int(self._np_random().integers(1, 2**62))
        observations, infos = self._core.reset(game_seed)
        self._last, self._episode = observations[self.agent], (game_seed, [])
        return observations[self.agent], infos[self.agent]

    def step(self, action):
        played, was = playable(action, self._last, self._strict)
        result = self._play(played)
        if was is not None:
            result[4]["masked_action"] = was
        return result

    def _play(self, action):
        obs, rewards, terms, truncs, infos = self._core.step({self.agent: action})
        a = self.agent
        self._episode[1].append(action)
        self._last = obs[a]
        return obs[a], rewards[a], terms[a], truncs[a], infos[a]

    def __getstate__(self):
        return {"task": self.task, "agent": self.agent, "human": self._human, "render_mode": self.render_mode,
                "strict": self._strict, "np_random": self._np_random(), "action_space": self.action_space,
                "episode": self._episode}

    def __setstate__(self, state):
        self.__init__(state["task"], state["agent"], state["human"], state["render_mode"], state["strict"])
        if _gym is not None:
            self.np_random = state["np_random"]
        else:
            self._rng = state["np_random"]
        self.action_space = state["action_space"]
        if state["episode"] is not None:  # the same episode, step for step
            game_seed, actions = state["episode"]
            observations, _ = self._core.reset(game_seed)
            self._last, self._episode = observations[self.agent], (game_seed, [])
            for action in actions:
                self._play(action)

    def render(self):
        return render(self.render_mode, self._core)

    def close(self):
        pass
