"""Every env through the minimal versions of the ecosystems' checks (ecosystem.py): the grid,
the robot alone, and each assembly example with each scripted human."""

import os
import unittest

import rarl
from ecosystem import (ParallelToAec, aec_api_check, aec_seed_check, check_env, max_cycles_check, parallel_api_check,
                       parallel_seed_check, render_check)
from helpers import SOURCE_DIR

ASSEMBLIES = [os.path.join(SOURCE_DIR, "tasks", f) for f in ("gearbox_assembly.yaml", "pump.yaml", "drive_unit.yaml")]
HUMANS = ("cooperative", "random", "sloppy", "slow")


class PettingZooChecks(unittest.TestCase):
    def parallel_envs(self):
        yield "grid", lambda **k: rarl.parallel_env(**k)
        yield "grid robot alone", lambda **k: rarl.parallel_env(mode="single", **k)
        for path in ASSEMBLIES:
            yield os.path.basename(path), lambda path=path, **k: rarl.parallel_env(path, **k)

    def test_parallel_api_test(self):
        for name, make in self.parallel_envs():
            with self.subTest(name):
                parallel_api_check(make())

    def test_parallel_seed_test(self):
        for name, make in self.parallel_envs():
            with self.subTest(name):
                parallel_seed_check(make)

    def test_aec_api_seed_and_state_tests_through_parallel_to_aec(self):
        for name, make in self.parallel_envs():
            with self.subTest(name):
                self.assertGreater(aec_api_check(ParallelToAec(make())), 2)
                aec_seed_check(lambda: ParallelToAec(make()))

    def test_render_test(self):
        for name, make in self.parallel_envs():
            with self.subTest(name):
                render_check(make())

    def test_max_cycles_test(self):
        for name, make in self.parallel_envs():
            with self.subTest(name):
                max_cycles_check(lambda cycles: make(max_cycles=cycles))


class GymnasiumChecks(unittest.TestCase):
    def test_check_env(self):
        for agent in ("robot", "human"):
            with self.subTest(f"grid {agent} alone"):
                check_env(rarl.env(agent=agent))
        for path in ASSEMBLIES:
            for human in HUMANS:
                with self.subTest(f"{os.path.basename(path)} with the {human} human"):
                    check_env(rarl.env(path, human=human))


if __name__ == "__main__":
    unittest.main()
