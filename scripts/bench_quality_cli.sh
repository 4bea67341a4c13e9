#!/usr/bin/env bash
# Batch throughput of `graspsynth quality`: N (default 10000) seeded force-closure grasps
# (3 contacts x 8 edges at random on the unit sphere, mu 0.5, with a task wrench) as JSON Lines,
# timed end to end (read, parse, validate, evaluate, print) for a few metric sets.
# Usage: bash scripts/bench_quality_cli.sh [N] [BUILD_DIR]   (needs BUILD_DIR/bin/bench_quality)
set -euo pipefail
cd "$(dirname "$0")/.."
N=${1:-10000}
BIN=${2:-build}/bin
TMP=$(mktemp -d)
trap 'rm -rf "$TMP"' EXIT
"$BIN/bench_quality" --emit-jsonl "$N" 3 8 > "$TMP/grasps.jsonl"

FAST_ONLY=force_closure,epsilon_l1,epsilon_linf,task_resistance,isotropy,sigma_min,det_ggt,epsilon_sampled
# Prints wall time and CPU time (user + sys; the command is single-threaded, and CPU time stays
# honest on a loaded machine), and throughput per CPU second.
run() {  # label, then graspsynth quality options
  local label=$1
  shift
  local TIMEFORMAT='%R %U %S' times
  times=$( { time "$BIN/graspsynth" quality "$@" "$TMP/grasps.jsonl" > "$TMP/out.jsonl"; } 2>&1 )
  local lines
  lines=$(wc -l < "$TMP/out.jsonl")
  echo "$times" | awk -v l="$label" -v n="$lines" '{ cpu = $2 + $3;
    printf "%-56s %6d grasps  wall %7.2f s  cpu %7.2f s  %7.0f grasps/cpu-s  %7.1f us/grasp\n",
           l, n, $1, cpu, n / cpu, 1e6 * cpu / n }'
}
run "fast, --metrics force_closure,epsilon_l1" --metrics force_closure,epsilon_l1
run "fast, every metric without a Qhull hull" --metrics "$FAST_ONLY"
run "fast, the same + volume_l1 (one Qhull hull per grasp)" --metrics "$FAST_ONLY,volume_l1"
run "qhull, --metrics force_closure,epsilon_l1" --method qhull --metrics force_closure,epsilon_l1
