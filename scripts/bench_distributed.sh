#!/usr/bin/env bash
# The distributed-training benchmark (README, "Distributed training"): `rarl train --nproc 1` and
# `--nproc 2` interleaved, REPEATS times each, on the grid's default config (the MLP) and on a
# graph policy across generated assemblies; prints, per case and world size, the medians of the
# whole command's steps/s, the steady state's steps/s per iteration (metrics.jsonl), and the
# seconds an iteration spends in c10d's collectives, then the 2-rank/1-rank ratios.
#   scripts/bench_distributed.sh BUILD_DIR [REPEATS]
set -euo pipefail
build=${1:?usage: scripts/bench_distributed.sh BUILD_DIR [REPEATS]}
repeats=${2:-3}
rarl=$build/src/cli/rarl
root=$(cd "$(dirname "$0")/.." && pwd)
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
declare -A args=(
  [grid]="--set train.total_steps=200000"
  [graph]="--task $root/tasks/gearbox_assembly.yaml --generate ops=5..15,order-strength=0.3..0.6 --set train.total_steps=32768"
)
for i in $(seq "$repeats"); do
  for case in grid graph; do
    for n in 1 2; do
      out=$work/$case-$n-$i
      start=$(date +%s.%N)
      # shellcheck disable=SC2086
      "$rarl" train --nproc "$n" ${args[$case]} --out "$out" >/dev/null 2>"$out.err" || { cat "$out.err" >&2; exit 1; }
      end=$(date +%s.%N)
      echo "$case $n $start $end $out" >>"$work/runs"
    done
  done
done
python3 - "$work/runs" <<'PY'
import json, statistics, sys
rows = {}
for line in open(sys.argv[1]):
    case, n, start, end, out = line.split()
    updates = [json.loads(l) for l in open(out + "/metrics.jsonl") if '"type":"update"' in l]
    steps = updates[-1]["step"]
    rows.setdefault((case, int(n)), []).append((
        steps / (float(end) - float(start)),
        statistics.median(u["charts/steps_per_second"] for u in updates),
        statistics.median(u.get("charts/collective_seconds", 0) for u in updates),
        statistics.median(1 / u["charts/steps_per_second"] * steps / len(updates) for u in updates)))
med = {k: [statistics.median(r[i] for r in v) for i in range(4)] for k, v in rows.items()}
print(f"{'case':6} {'ranks':>5} {'whole steps/s':>14} {'iteration steps/s':>18} {'s/iteration':>12} {'collectives s':>14}")
for (case, n), (whole, it, coll, secs) in sorted(med.items()):
    print(f"{case:6} {n:>5} {whole:>14.0f} {it:>18.0f} {secs:>12.4f} {coll:>14.4f}")
for case in ("grid", "graph"):
    a, b = med[(case, 1)], med[(case, 2)]
    print(f"{case}: 2 ranks / 1 rank = {b[0] / a[0]:.2f}x whole command, {b[1] / a[1]:.2f}x per iteration (medians of {len(rows[(case, 1)])})")
PY
