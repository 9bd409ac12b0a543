"""rarl.load_policy: the trained agents of a run folder, deciding for batches of observations as
`rarl eval` does (greedy: the most probable legal action)."""

import numpy as np

from . import _core


class AgentPolicy:
    """One trained agent. act() takes a batch [n, ...] of observations (or one observation, and
    then returns one int); masks [n, actions] (nonzero = legal) restrict the choice. A
    PettingZoo-style observation {"observation": ..., "action_mask": ...} brings its own mask."""

    def __init__(self, core, agent):
        self._core = core
        self.agent = agent
        self._single_ndim = len(core.observation_shape)

    def act(self, observations, masks=None, greedy=True):
        if isinstance(observations, dict):
            masks = observations.get("action_mask") if masks is None else masks
            observations = observations["observation"]
        obs = np.asarray(observations, dtype=np.float32)
        one = obs.ndim == self._single_ndim
        if one:
            obs = obs[np.newaxis]
            masks = None if masks is None else np.asarray(masks)[np.newaxis]
        if masks is not None:
            masks = np.asarray(masks).astype(np.uint8, copy=False)
        actions = self._core.act(self.agent, obs, masks, greedy)
        return int(actions[0]) if one else actions


class Policy(AgentPolicy):
    """The run's robot (act() is the robot's), with `.robot`, `.human` (None unless the run was
    adversarial) and `.task`."""

    def __init__(self, run_dir):
        core = _core.PolicyCore(str(run_dir))
        super().__init__(core, "robot")
        self.task = core.task
        self.robot = AgentPolicy(core, "robot")
        self.human = AgentPolicy(core, "human") if core.has_human else None
