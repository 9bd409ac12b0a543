#!/usr/bin/env bash
# `make demo`: the main job on the built-in case study: check and draw the task, play the
# paper's outcomes as scripts, then reproduce the paper (rarl reproduce) and say where the
# report is.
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

say "A shared-state assembly (tasks/gearbox_assembly.yaml): its exact nominal and robust makespans"
"$rarl" task show tasks/gearbox_assembly.yaml
"$rarl" assembly solve tasks/gearbox_assembly.yaml --plan
mkdir -p reports/demo
"$rarl" assembly gantt tasks/gearbox_assembly.yaml --out reports/demo/gearbox-robust
"$rarl" assembly graph tasks/gearbox_assembly.yaml --out reports/demo/gearbox-graph

say "A robot trained against the exact worst-case human on the gearbox, then certified (about 10 s)"
rm -rf reports/demo/gearbox-run
"$rarl" train --task tasks/gearbox_assembly.yaml --set train.human=worst-case --set train.total_steps=60000 --out reports/demo/gearbox-run
"$rarl" eval reports/demo/gearbox-run --certify

say "The reproduction: 3 seeds x (robot alone, robot with a learning human), every human model (about half a minute)"
"$rarl" reproduce --seeds 3 --out reports/demo
sed -n '3p' reports/demo/results.md

printf '\nThe report: %s/reports/demo/index.html (figures, the GIF, the tables; also results.md and results.json)\n' "$PWD"
printf 'The assembly pictures: reports/demo/gearbox-robust.png (Gantt chart), reports/demo/gearbox-graph.png\n'
printf 'Its run folders: reports/demo/runs/ (try: %s eval reports/demo/runs/adversarial-seed1 --greedy)\n' "$rarl"
