#!/usr/bin/env bash
# The service benchmark (README, "Service benchmark"): trains a small gearbox run unless one is
# given, starts `rarl serve` on a free loopback port, runs bench_serve against it (with --abuse:
# bench_serve_abuse, misbehaving clients), stops it.
#   scripts/bench_serve.sh BUILD_DIR [RUN] [--abuse] [bench_serve options...]
# RARL_SERVE_PREFIX, when set, is put before the server's command (e.g. "nice -n -10", "taskset -c 1").
set -euo pipefail
build=${1:?usage: scripts/bench_serve.sh BUILD_DIR [RUN] [options]}
shift
rarl=$build/src/cli/rarl
work=$(mktemp -d)
trap 'kill "$server" 2>/dev/null || true; rm -rf "$work"' EXIT
if [ $# -gt 0 ] && [ -d "$1" ]; then
  run=$1
  shift
else
  run=$work/gearbox
  # Trained against the exact worst-case human, so that the robot has a certified bound and
  # every `next` looks it up.
  echo "bench_serve: training a gearbox robot (100,000 steps against the worst-case human) in $run" >&2
  "$rarl" train --task "$(dirname "$0")/../tasks/gearbox_assembly.yaml" --set train.total_steps=100000 \
    --set train.human=worst-case --out "$run" >/dev/null 2>&1
fi
abuse=
if [ "${1:-}" = --abuse ]; then
  abuse=1
  shift
fi
${RARL_SERVE_PREFIX:-} "$rarl" serve "$run" --port 0 >"$work/url" 2>"$work/serve.log" &
server=$!
for _ in $(seq 100); do [ -s "$work/url" ] && break; sleep 0.1; done
url=$(head -1 "$work/url")
[ -n "$url" ] || { cat "$work/serve.log" >&2; exit 1; }
grep '^policy' "$work/serve.log" >&2
if [ -n "$abuse" ]; then
  "$build/bench/bench_serve_abuse" "$url" "$(basename "$run")" --pid "$server" "$@"
else
  "$build/bench/bench_serve" "$url" "$(basename "$run")" "$@"
fi
