"""rarl.parallel_env: a game of both agents in the PettingZoo ParallelEnv API. reset and step run
in C++ (rarl._core), dictionaries included; this class adds the API's attributes and spaces."""

from . import _core, spaces

try:
    from pettingzoo import ParallelEnv as _Base
except ImportError:  # the same API without the base class
    _Base = object


def check_render_mode(render_mode, task, core):
    modes = (None, "ansi", "human", "rgb_array") if core.draws_pictures else (None, "ansi", "human")
    if render_mode not in modes:
        raise ValueError(f"render_mode: expected one of {modes} for a {task.kind} task, not {render_mode!r}")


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
    its mask and its action is ignored; an action its mask rules out is a ValueError.
    """

    metadata = {"render_modes": ["ansi", "human", "rgb_array"], "name": "rarl_v0", "is_parallelizable": True}

    def __init__(self, task, render_mode=None, mode="multi"):
        self._core = _core.EnvCore(task, mode)
        check_render_mode(render_mode, task, self._core)
        self.render_mode = render_mode
        self.task = task
        self.possible_agents = list(self._core.possible_agents)
        self._observation_spaces = {a: observation_space(self._core) for a in self.possible_agents}
        self._action_spaces = {a: spaces.discrete(self._core.num_actions) for a in self.possible_agents}
        self.state_space = observation_box(self._core)
        self.agents = []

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
        return observations, infos

    def step(self, actions):
        result = self._core.step(actions)
        self.agents = list(self._core.agents)
        return result

    def state(self):
        return self._core.state()

    def render(self):
        return render(self.render_mode, self._core)

    def close(self):
        pass
