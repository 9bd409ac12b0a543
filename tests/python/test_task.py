"""rarl.load_task: the built-in case study, files of both kinds, --set style overrides, and bad
input raising ValueError with the command line's located message."""

import os
import tempfile
import unittest

import rarl
from helpers import GEARBOX, SOURCE_DIR, run_rarl


class LoadTask(unittest.TestCase):
    def test_the_builtin_case_study_and_files(self):
        t = rarl.load_task()
        self.assertEqual((t.kind, t.name, t.rows, t.cols), ("grid", "workcell", 15, 7))
        g = rarl.load_task(GEARBOX)
        self.assertEqual(g.kind, "assembly")
        self.assertEqual(g.operations, ["housing", "bearing", "shaft", "gear", "cover"])
        self.assertIsNone(g.rows)
        self.assertEqual(rarl.load_task(os.path.join(SOURCE_DIR, "tasks", "workcell.yaml")).to_yaml(), t.to_yaml())

    def test_overrides_as_keywords_or_dotted_keys(self):
        a = rarl.load_task(rules__turns="simultaneous", rules__max_steps=50)
        b = rarl.load_task(overrides={"rules.turns": "simultaneous", "rules.max_steps": 50})
        self.assertEqual(a.to_yaml(), b.to_yaml())
        self.assertIn("turns: simultaneous", a.to_yaml())
        self.assertIn("max_steps: 50", a.to_yaml())
        self.assertIn("robot_hold: false", rarl.load_task(GEARBOX, rules__robot_hold=False).to_yaml())

    def test_bad_input_is_a_value_error_with_the_located_message(self):
        with tempfile.TemporaryDirectory() as d:
            path = os.path.join(d, "bad.yaml")
            with open(path, "w") as f:
                f.write("name: x\nrewrds: {}\n")
            with self.assertRaises(ValueError) as e:
                rarl.load_task(path)
            code, _, err = run_rarl("task", "validate", path)
            self.assertEqual(code, 2)
            self.assertEqual("error: " + str(e.exception) + "\n", err)
            self.assertIn(path + ":2:1", str(e.exception))
        with self.assertRaisesRegex(ValueError, "--set rules.turns=sideways"):
            rarl.load_task(rules__turns="sideways")
        with self.assertRaisesRegex(ValueError, "cannot open"):
            rarl.load_task("/no/such/task.yaml")
        with self.assertRaises(TypeError):
            rarl.parallel_env(42)


if __name__ == "__main__":
    unittest.main()
