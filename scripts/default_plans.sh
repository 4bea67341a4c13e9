#!/bin/bash
# The plan default (5000 candidates, 30 s cap, 25 robust trials, 1 thread) with each hand on each
# shared YCB scan (../shared/meshes/ycb-like/*/textured_simple_reoriented.obj): one line per run
# with the stop reason, candidates, search / robust / total time [s] and grasps returned.
# Usage: scripts/default_plans.sh [HAND ...]   (default: the four hands of README "Planner benchmarks")
set -u
cd "$(dirname "$0")/.."
bin=build/bin/graspsynth
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
hands=("$@")
[ ${#hands[@]} -gt 0 ] || hands=(parallel-jaw three-finger tests/hands/franka_hand.json tests/hands/allegro_hand.json)
printf '%-22s %-14s %-15s %6s %8s %8s %8s %6s\n' object hand stop cands search_s robust_s time_s grasps
for mesh in ../shared/meshes/ycb-like/*/textured_simple_reoriented.obj; do
  object=$(basename "$(dirname "$mesh")")
  for hand in "${hands[@]}"; do
    name=$(basename "$hand" .json)
    "$bin" plan "$mesh" --hand "$hand" --out "$out/plan.json" --no-progress 2>/dev/null
    python3 - "$object" "$name" "$out/plan.json" <<'PY'
import json, sys
obj, hand, path = sys.argv[1:]
try:
    d = json.load(open(path))
except (OSError, ValueError):
    print(f"{obj:22s} {hand:14s} no output")
    sys.exit()
r = d["run"]
print(f"{obj:22s} {hand:14s} {r['stop_reason']:15s} {r['candidates_evaluated']:6d} {r['search_time_s']:8.2f} "
      f"{r['robust_time_s']:8.2f} {r['time_s']:8.2f} {len(d['grasps']):6d}")
PY
    rm -f "$out/plan.json"
  done
done
