"""The spaces of rarl's environments: gymnasium.spaces objects when gymnasium can be imported,
else small stand-ins that behave the same for what the environments use (shape, dtype, n, seed,
sample(mask=None), contains). Neither gymnasium nor pettingzoo is needed to use rarl."""

import numpy as np

try:
    from gymnasium import spaces as _gym
except ImportError:  # the stand-ins below
    _gym = None


class Discrete:
    """Actions 0 .. n-1; sample(mask) draws among the entries of an int8 mask that are 1."""

    def __init__(self, n, seed=None):
        self.n = int(n)
        self.shape = ()
        self.dtype = np.dtype(np.int64)
        self.start = 0
        self._rng = np.random.default_rng(seed)

    def seed(self, seed=None):
        self._rng = np.random.default_rng(seed)
        return [seed]

    def sample(self, mask=None):
        if mask is None:
            return np.int64(self._rng.integers(self.n))
        legal = np.flatnonzero(np.asarray(mask, dtype=np.int8) == 1)
        return np.int64(self._rng.choice(legal)) if legal.size else np.int64(self.start)

    def contains(self, x):
        if isinstance(x, (int, np.integer)) or (isinstance(x, np.ndarray) and x.shape == () and x.dtype.kind in "iu"):
            return 0 <= int(x) < self.n
        return False

    __contains__ = contains

    def __repr__(self):
        return f"Discrete({self.n})"


class Box:
    """An array of `shape` and `dtype` with every entry in [low, high]."""

    def __init__(self, low, high, shape, dtype=np.float32, seed=None):
        self.shape = tuple(shape)
        self.dtype = np.dtype(dtype)
        self.low = np.full(self.shape, low, dtype=self.dtype)
        self.high = np.full(self.shape, high, dtype=self.dtype)
        self._rng = np.random.default_rng(seed)

    def seed(self, seed=None):
        self._rng = np.random.default_rng(seed)
        return [seed]

    def sample(self, mask=None):
        if self.dtype.kind in "iu":
            return self._rng.integers(self.low, self.high, endpoint=True, size=self.shape).astype(self.dtype)
        high = np.where(np.isfinite(self.high), self.high, self.low + 1.0)
        return self._rng.uniform(self.low, high, size=self.shape).astype(self.dtype)

    def contains(self, x):
        x = np.asarray(x)
        return x.shape == self.shape and np.can_cast(x.dtype, self.dtype) and bool(np.all(x >= self.low) and np.all(x <= self.high))

    __contains__ = contains

    def __repr__(self):
        return f"Box({self.low.min()}, {self.high.max()}, {self.shape}, {self.dtype})"


class Dict:
    """A dictionary of spaces."""

    def __init__(self, spaces, seed=None):
        self.spaces = dict(spaces)
        self.shape = None
        self.dtype = None
        self.seed(seed)

    def seed(self, seed=None):
        return [s.seed(None if seed is None else seed + i) for i, s in enumerate(self.spaces.values())]

    def sample(self, mask=None):
        return {k: s.sample() for k, s in self.spaces.items()}

    def contains(self, x):
        return isinstance(x, dict) and x.keys() == self.spaces.keys() and all(s.contains(x[k]) for k, s in self.spaces.items())

    __contains__ = contains

    def __getitem__(self, key):
        return self.spaces[key]

    def __repr__(self):
        return "Dict(" + ", ".join(f"{k!r}: {s}" for k, s in self.spaces.items()) + ")"


def discrete(n):
    return _gym.Discrete(n) if _gym else Discrete(n)


def box(low, high, shape, dtype=np.float32):
    return _gym.Box(low=low, high=high, shape=tuple(shape), dtype=dtype) if _gym else Box(low, high, shape, dtype)


def dictionary(spaces):
    return _gym.Dict(spaces) if _gym else Dict(spaces)
