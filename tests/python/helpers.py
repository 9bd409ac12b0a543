"""What the Python tests share: the rarl binary (RARL_BIN), the source tree (RARL_SOURCE_DIR)
and running the command line as a user would."""

import atexit
import json
import os
import shutil
import subprocess
import tempfile

RARL_BIN = os.environ["RARL_BIN"]
SOURCE_DIR = os.environ["RARL_SOURCE_DIR"]
GEARBOX = os.path.join(SOURCE_DIR, "tasks", "gearbox_assembly.yaml")

ACTION_LETTERS = "UDLRW"


def run_rarl(*args):
    """(exit code, stdout, stderr) of `rarl ARGS`."""
    p = subprocess.run([RARL_BIN, *args], capture_output=True, text=True)
    return p.returncode, p.stdout, p.stderr


def rollout(*args):
    """The JSON lines `rarl rollout ARGS` prints (records, then the summary)."""
    code, out, err = run_rarl("rollout", *args)
    if code != 0:
        raise AssertionError(f"rarl rollout {' '.join(args)} exited {code}: {err}")
    return [json.loads(line) for line in out.splitlines() if line.strip()]


def train(out_dir, *args):
    code, _, err = run_rarl("train", "--out", out_dir, *args)
    if code != 0:
        raise AssertionError(f"rarl train exited {code}: {err}")
    return out_dir


def scratch_dir(name):
    """A new folder for a test's files, removed when the test process ends."""
    d = tempfile.mkdtemp(prefix=f"rarl_py_{name}_")
    atexit.register(shutil.rmtree, d, ignore_errors=True)
    return d
