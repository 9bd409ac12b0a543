"""rarl's spaces and base classes: gymnasium's and pettingzoo's when they can be imported (here
faked by minimal packages on the path, since neither is on Debian), else the stand-ins, which
behave as documented (shape, dtype, n, seed, sample(mask), contains)."""

import os
import subprocess
import sys
import tempfile
import textwrap
import unittest

import numpy as np

from rarl import spaces

FAKES = {
    "gymnasium/__init__.py": "class Env:\n    def reset(self, seed=None, options=None):\n        self.seeded = seed\n",
    "gymnasium/spaces.py": textwrap.dedent(
        """
        class _Space:
            def __init__(self, *args, **kwargs):
                self.args, self.kwargs = args, kwargs
            def seed(self, seed=None):
                return [seed]
        class Discrete(_Space): pass
        class Box(_Space): pass
        class Dict(_Space): pass
        """
    ),
    "pettingzoo/__init__.py": "class ParallelEnv:\n    pass\n",
}


class WithTheRealPackages(unittest.TestCase):
    def test_gymnasium_spaces_and_the_pettingzoo_base_when_importable(self):
        with tempfile.TemporaryDirectory() as d:
            for name, text in FAKES.items():
                os.makedirs(os.path.join(d, os.path.dirname(name)), exist_ok=True)
                with open(os.path.join(d, name), "w") as f:
                    f.write(text)
            probe = textwrap.dedent(
                """
                import gymnasium, pettingzoo, rarl
                env = rarl.parallel_env()
                assert isinstance(env, pettingzoo.ParallelEnv)
                assert type(env.action_space("robot")).__module__ == "gymnasium.spaces"
                assert env.action_space("robot").args == (5,)
                single = rarl.env()
                assert isinstance(single, gymnasium.Env)
                single.reset(seed=3)
                assert single.seeded == 3
                print("ok")
                """
            )
            env = dict(os.environ, PYTHONPATH=d + os.pathsep + os.environ.get("PYTHONPATH", ""))
            p = subprocess.run([sys.executable, "-c", probe], capture_output=True, text=True, env=env)
            self.assertEqual(p.stdout.strip(), "ok", p.stderr)


class StandIns(unittest.TestCase):
    def test_discrete(self):
        d = spaces.Discrete(6)
        d.seed(1)
        a = [int(d.sample()) for _ in range(200)]
        d.seed(1)
        self.assertEqual(a, [int(d.sample()) for _ in range(200)], "seeded: reproducible")
        self.assertEqual(set(a), set(range(6)))
        mask = np.array([0, 1, 0, 0, 1, 0], dtype=np.int8)
        self.assertEqual({int(d.sample(mask)) for _ in range(100)}, {1, 4})
        self.assertEqual(int(d.sample(np.zeros(6, dtype=np.int8))), 0)
        self.assertTrue(d.contains(5) and d.contains(np.int64(0)))
        self.assertFalse(d.contains(6) or d.contains(-1) or d.contains(1.5))
        self.assertEqual((d.n, d.shape, d.dtype), (6, (), np.dtype(np.int64)))

    def test_box_and_dict(self):
        b = spaces.Box(0.0, 1.0, (2, 3))
        x = b.sample()
        self.assertEqual((x.shape, x.dtype), ((2, 3), np.float32))
        self.assertTrue(b.contains(x))
        self.assertFalse(b.contains(np.full((2, 3), 2.0, dtype=np.float32)))
        self.assertFalse(b.contains(np.zeros((3, 2), dtype=np.float32)))
        m = spaces.Box(0, 1, (4,), dtype="int8")
        self.assertTrue(m.contains(np.array([0, 1, 1, 0], dtype=np.int8)))
        d = spaces.Dict({"observation": spaces.Box(0.0, float("inf"), (3,)), "action_mask": m})
        self.assertTrue(d.contains(d.sample()))
        self.assertFalse(d.contains({"observation": np.zeros(3, dtype=np.float32)}))


if __name__ == "__main__":
    unittest.main()
