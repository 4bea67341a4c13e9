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
run() {  # label, then graspsynth quality options
  local label=$1
  shift
  local start end
  start=$(date +%s.%N)
  "$BIN/graspsynth" quality "$@" "$TMP/grasps.jsonl" > "$TMP/out.jsonl"
  end=$(date +%s.%N)
  local lines
  lines=$(wc -l < "$TMP/out.jsonl")
  awk -v l="$label" -v n="$lines" -v s="$start" -v e="$end" \
    'BEGIN { t = e - s; printf "%-58s %6d grasps %8.2f s %9.0f grasps/s %8.1f us/grasp\n", l, n, t, n / t, 1e6 * t / n }'
}
run "fast, --metrics force_closure,epsilon_l1" --metrics force_closure,epsilon_l1
run "fast, every metric without a Qhull hull" --metrics "$FAST_ONLY"
run "fast, the same + volume_l1 (one Qhull hull per grasp)" --metrics "$FAST_ONLY,volume_l1"
run "qhull, --metrics force_closure,epsilon_l1" --method qhull --metrics force_closure,epsilon_l1
