#!/usr/bin/env python3
"""Force-closure candidates per standoff window of a hand config, over a folder of meshes.

A hand config's `standoff` [min, max] is how deep along the approach the sampled surface point
lies in front of the TCP (README "Hand configs"). Too shallow and a hand whose fingers reach past
the TCP collides open or closes on air; this script plans with each window (every other field of
the config kept) and prints, per window, the force-closure candidates of each object and their
total, so the window can be chosen by measurement (README "Choosing a standoff").

  python3 scripts/standoff_sweep.py --hand tests/hands/allegro_hand.json \
      --window 0.01,0.05 --window 0.06,0.12 [--candidates 512] [--seeds 1] [--meshes ../shared/meshes/ycb-like]

One thread, no robustness trials, seeds 1..N (counts summed, margins averaged over seeds); the
default 512 candidates are the planner's first round (no refinement near earlier grasps yet), so
the counts measure the sampler's own hit rate; `--candidates 5000` (plan's default budget) shows
what the whole search then returns: per object the mean gravity_margin of the output grasps
(10, ranked by gravity_resistance), "-" where none was found.
"""
import argparse
import json
import os
import statistics
import subprocess
import sys
import tempfile

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(HERE)


def fail(message, code):
    """One line on stderr; exit 2 for bad input, 1 for a failure of the planner."""
    print(f"standoff_sweep: {message}", file=sys.stderr)
    sys.exit(code)


def window(text):
    try:
        lo, hi = (float(v) for v in text.split(","))
    except ValueError:
        raise argparse.ArgumentTypeError(f"'{text}': expected MIN,MAX in metres, e.g. 0.06,0.12")
    if lo > hi:
        raise argparse.ArgumentTypeError(f"'{text}': min > max")
    return lo, hi


def scans(folder):
    """The YCB layout (<object>/textured_simple_reoriented.obj), else every mesh file in the folder."""
    found = []
    for name in sorted(os.listdir(folder)):
        scan = os.path.join(folder, name, "textured_simple_reoriented.obj")
        if os.path.isfile(scan):
            found.append((name, scan))
        elif os.path.splitext(name)[1].lower() in (".obj", ".stl", ".ply", ".off"):
            found.append((os.path.splitext(name)[0], os.path.join(folder, name)))
    return found


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--hand", required=True, help="hand config JSON (its relative paths are kept)")
    ap.add_argument("--window", type=window, action="append", required=True, help="MIN,MAX [m]; repeat")
    ap.add_argument("--candidates", type=int, default=512)
    ap.add_argument("--seeds", type=int, default=1, help="plan with seeds 1..N")
    ap.add_argument("--meshes", default=os.path.join(ROOT, "..", "shared", "meshes", "ycb-like"))
    ap.add_argument("--graspsynth", default=os.path.join(ROOT, "build", "bin", "graspsynth"))
    args = ap.parse_args()
    try:
        with open(args.hand) as f:
            config = json.load(f)
    except OSError as e:
        fail(f"{args.hand}: cannot read the hand config: {e.strerror}", 2)
    except ValueError as e:
        fail(f"{args.hand}: not JSON: {e}", 2)
    objects = scans(args.meshes) if os.path.isdir(args.meshes) else []
    if not objects:
        fail(f"{args.meshes}: no meshes found (expected <object>/textured_simple_reoriented.obj or mesh files)", 2)
    # The variant sits beside the config so that its relative urdf and mesh paths still resolve.
    folder = os.path.dirname(os.path.abspath(args.hand))
    print(f"{len(objects)} objects, {args.candidates} candidates, 1 thread, seeds 1-{args.seeds}: force-closure "
          "candidates, then the output grasps' mean gravity_margin (* first FC: median over the runs with one)")
    print("window [m]     total  first-fc median [s]* " + " ".join(f"{name[:12]:>12}" for name, _ in objects))
    for lo, hi in args.window:
        config["standoff"] = [lo, hi]
        fd, path = tempfile.mkstemp(prefix=".standoff_sweep_", suffix=".json", dir=folder)
        out = path + ".plan.json"
        counts, margins, firsts = [0] * len(objects), [[] for _ in objects], []
        try:
            with os.fdopen(fd, "w") as f:
                json.dump(config, f)
            for i, (name, mesh) in enumerate(objects):
                for seed in range(1, args.seeds + 1):
                    if os.path.exists(out):  # never read the previous run's plan
                        os.remove(out)
                    run = subprocess.run([args.graspsynth, "plan", mesh, "--hand", path, "--threads", "1",
                                          "--max-candidates", str(args.candidates), "--time-limit", "0",
                                          "--robust-samples", "0", "--seed", str(seed), "--no-progress",
                                          "--out", out], capture_output=True, text=True)
                    if run.returncode not in (0, 3) or not os.path.exists(out):  # 3: no grasp found
                        # The variant's errors name the user's config, not the temporary copy.
                        error = run.stderr.strip().replace(path, args.hand)
                        fail(f"plan {name} failed ({run.returncode}): {error}", 2 if run.returncode == 2 else 1)
                    with open(out) as f:
                        plan = json.load(f)
                    counts[i] += plan["run"]["force_closure_candidates"]
                    if plan["run"]["force_closure_candidates"] > 0:
                        firsts.append(plan["run"]["first_force_closure_s"])
                    if plan["grasps"]:
                        margins[i].append(statistics.mean(g["gravity_margin"] for g in plan["grasps"]))
        finally:
            for p in (path, out):
                if os.path.exists(p):
                    os.remove(p)
        median = f"{statistics.median(firsts):.3f}" if firsts else "-"
        print(f"{lo:.3f}-{hi:.3f}  {sum(counts):6d}  {median:>19}  " + " ".join(f"{c:12d}" for c in counts))
        print(f"{'':13}  {'':6}  {'margin':>19}  " +
              " ".join(f"{statistics.mean(m):12.2f}" if m else f"{'-':>12}" for m in margins))


if __name__ == "__main__":
    main()
