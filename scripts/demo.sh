#!/usr/bin/env bash
# `make demo`: the main job on the built-in case study: check and draw the task, play the
# paper's outcomes as scripts, then train the robot alone with PPO and evaluate it.
set -euo pipefail
rarl=${1:-build/release/src/cli/rarl}

say() { printf '\n\033[1m== %s\033[0m\n' "$*"; }

say "The built-in case study (tasks/workcell.yaml)"
"$rarl" task validate tasks/workcell.yaml
"$rarl" task show

say "The robot alone on the red path 1 -> 2 -> 12 -> 13 -> 14 -> 18 -> 19 -> 20"
"$rarl" rollout --robot DDRRDDD --format text

say "Both agents: the human heads for the wrong product 10 and runs into the robot"
"$rarl" rollout --human UUU --robot DDD --format text

say "Both agents: the paper's converged outcome, the human reaches 20 ahead of the robot"
"$rarl" rollout --human DRRDDD --robot DDRRDDD --format text

say "PPO: the robot alone learns the red path (about ten seconds)"
run=runs/demo-single
rm -rf "$run"
"$rarl" train --out "$run"
"$rarl" eval "$run" --greedy --episodes 20

printf '\nThe run folder is %s (config.yaml, task.yaml, metrics.jsonl, checkpoints/, policy.ckpt).\n' "$run"
printf 'Records as JSON Lines, for scripts:  %s rollout --human DRRDDD --robot DDRRDDD\n' "$rarl"
