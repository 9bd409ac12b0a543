"""rarl.parallel_env: a game of both agents in the PettingZoo ParallelEnv API. reset and step run
in C++ (rarl._core), dictionaries included; this class adds the API's attributes and spaces."""

import numpy as np

from . import _core, spaces

try:
    from pettingzoo import ParallelEnv as _Base
except ImportError:  # the same API without the base class
    _Base = object


def render_modes(core):
    """The render modes the game's kind has: pictures ("rgb_array") on the grid only."""
    return ["ansi", "human", "rgb_array"] if core.draws_pictures else ["ansi", "human"]


def check_render_mode(render_mode, task, core):
    modes = (None, *render_modes(core))
    if render_mode not in modes:
        raise ValueError(f"render_mode: expected one of {modes} for a {task.kind} task, not {render_mode!r}")


def instance_metadata(cls, core):
    """The class's metadata with the render modes this game has (and a frame rate for them)."""
    return {**cls.metadata, "render_modes": render_modes(core), "render_fps": 4}


def playable(action, observation, strict):
    """The action as it is played, and the action it replaced (None when it is played as given).
    One its mask rules out is, unless `strict`, replaced by the first action the mask allows, so
    that generic code stepping with unmasked samples (the ecosystems' test suites, vectorising
    wrappers) goes on; strict leaves it to the rules, which raise ValueError. An action outside
    the action space is always a ValueError."""
    if strict or not isinstance(observation, dict):
        return action, None
    mask = observation["action_mask"]
    try:
        index = int(action)
    except (TypeError, ValueError):
        return action, None
    if 0 <= index < len(mask) and mask[index] == 0:
        legal = np.flatnonzero(mask)
        return (int(legal[0]) if legal.size else 0), index
    return action, None


def check_max_cycles(max_cycles):
    if max_cycles is not None and (isinstance(max_cycles, bool) or not isinstance(max_cycles, int) or max_cycles < 1):
        raise ValueError(f"max_cycles: expected a whole number of steps, at least 1, or None, not {max_cycles!r}")


def observation_box(core):
    """The Box of one observation, as the game's kind bounds it (also the global state's)."""
    return spaces.box(core.observation_low, core.observation_high, tuple(core.observation_shape))


def observation_space(core):
    """The space of one agent's observation: a Box, or with an action mask a Dict of the Box and
    the mask ({"observation", "action_mask"})."""
    box = observation_box(core)
    if not core.masked:
        return box
    return spaces.dictionary({"observation": box, "action_mask": spaces.box(0, 1, (core.num_actions,), dtype="int8")})


def render(render_mode, core):
    """The game as a picture ("rgb_array": uint8 [height, width, 3], where the kind draws them) or as
    text: returned ("ansi"), printed ("human"); nothing without a render mode."""
    if render_mode is None:
        return None
    if render_mode == "rgb_array":
        return core.render_rgb()
    text = core.render()
    if render_mode == "human":
        print(text)
        return None
    return text


class ParallelEnv(_Base):
    """Both agents of a task in the PettingZoo parallel API.

    Grid: every live agent gives a move (0 up, 1 down, 2 left, 3 right, 4 wait) each step; an agent
    that is done leaves `agents` (and its last step still reports it, terminated). Observations
    are float32 images [4, rows, cols] (obstacles, self, other, terminals).

    Assembly: both agents stay in `agents` until the product is assembled (terminated) or
    max_time is reached (truncated); each observation is {"observation": float32 [n],
    "action_mask": int8 [actions]}. An agent that does not decide this step has only 0 (wait) in
    its mask and its action is ignored. An action the mask of a deciding agent rules out is
    played as the first action the mask allows, and that step's info says so
    (`masked_action`: the action given); with strict=True it is a ValueError instead.

    max_cycles: after that many steps every live agent is truncated (PettingZoo's convention).
    Environments pickle and deep-copy: the copy replays the episode's steps from its reset.
    """

    metadata = {"render_modes": ["ansi", "human", "rgb_array"], "name": "rarl_v0", "is_parallelizable": True,
                "render_fps": 4}

    def __init__(self, task, render_mode=None, mode="multi", max_cycles=None, strict=False):
        self._core = _core.EnvCore(task, mode)
        check_render_mode(render_mode, task, self._core)
        check_max_cycles(max_cycles)
        self.metadata = instance_metadata(ParallelEnv, self._core)
        self.render_mode = render_mode
        self.task = task
        self._mode, self._max_cycles, self._strict = mode, max_cycles, bool(strict)
        self.possible_agents = list(self._core.possible_agents)
        self._observation_spaces = {a: observation_space(self._core) for a in self.possible_agents}
        self._action_spaces = {a: spaces.discrete(self._core.num_actions) for a in self.possible_agents}
        self.state_space = observation_box(self._core)
        self.agents = []
        self._last = ({}, {})  # the last observations and infos: the masks an action is judged by
        self._steps = None     # the actions played since reset (None before the first)

    @property
    def max_cycles(self):
        """Steps after which every live agent is truncated (None: max_time or max_steps alone);
        settable, as PettingZoo's parallel_api_test sets it."""
        return self._max_cycles

    @max_cycles.setter
    def max_cycles(self, value):
        check_max_cycles(value)
        self._max_cycles = value

    @property
    def num_agents(self):
        return len(self.agents)

    @property
    def max_num_agents(self):
        return len(self.possible_agents)

    def observation_space(self, agent):
        return self._observation_spaces[agent]

    def action_space(self, agent):
        return self._action_spaces[agent]

    def reset(self, seed=None, options=None):
        """The rules are deterministic; `seed` seeds the action spaces' samplers."""
        if seed is not None:
            for i, agent in enumerate(self.possible_agents):
                self._action_spaces[agent].seed(seed + i)
        observations, infos = self._core.reset()
        self.agents = list(self._core.agents)
        self._last, self._steps = (observations, infos), []
        return observations, infos

    def step(self, actions):
        if not self.agents:
            raise ValueError("step() after the episode ended: call reset()")
        played, replaced = {}, {}
        observations, infos = self._last
        for a, action in actions.items():
            deciding = infos.get(a, {}).get("deciding", True)  # the others' actions are ignored
            played[a], was = playable(action, observations.get(a), self._strict or not deciding)
            if was is not None:
                replaced[a] = was
        return self._play(played, replaced)

    def _play(self, played, replaced=None):
        observations, rewards, terminations, truncations, infos = self._core.step(played)
        for a, was in (replaced or {}).items():
            infos[a]["masked_action"] = was
        self._steps.append(played)
        self.agents = list(self._core.agents)
        if self._max_cycles is not None and len(self._steps) >= self._max_cycles and self.agents:
            for a in self.agents:
                truncations[a] = True
            self.agents = []
        self._last = (observations, infos)
        return observations, rewards, terminations, truncations, infos

    def __getstate__(self):
        return {"task": self.task, "render_mode": self.render_mode, "mode": self._mode, "max_cycles": self._max_cycles,
                "strict": self._strict, "action_spaces": self._action_spaces, "steps": self._steps}

    def __setstate__(self, state):
        self.__init__(state["task"], state["render_mode"], state["mode"], state["max_cycles"], state["strict"])
        self._action_spaces = state["action_spaces"]
        if state["steps"] is not None:  # the same episode, step for step
            self._last, self._steps = self._core.reset(), []
            self.agents = list(self._core.agents)
            for played in state["steps"]:
                self._play(played)

    def state(self):
        return self._core.state()

    def render(self):
        return render(self.render_mode, self._core)

    def close(self):
        pass
