#!/usr/bin/env python3
"""Which grasp metric predicts that a grasp holds? (README "Ranking that means something")

Plans on every shared YCB object (collision meshes; 025_mug in cm) with each built-in hand,
ranked by epsilon_l1, validates every returned grasp in MuJoCo (graspsynth validate), and
computes per hand the ROC-AUC of each metric for "held against gravity from 6 directions"
(held_gravity) and for "held gravity and the shake" (held), pooled over the objects and, for
held_gravity, the mean over objects of the AUC within one object (objects with grasps that hold
and grasps that drop; the count in brackets). Then, for the metrics named in
--compare, re-plans top-10 lists ranked by each and reports how many of them hold, separately on
the objects of even and odd index (a metric chosen on one half is checked on the other); a name
NAME+robust ranks by the robust trials' p_gravity_margin over the best 3 x 10 by NAME
(--robust-pool 3), a plain NAME by NAME alone (plan's default, --robust-pool 0).
Writes study.md (the tables) and study.json (every grasp) to --out. Standard library only.

  python3 scripts/ranking_study.py --out /tmp/study [--grip-force 10] [--hands parallel-jaw]
"""
import argparse, json, os, subprocess, sys

METRICS = ["epsilon_l1", "epsilon_linf", "volume_l1", "isotropy", "sigma_min", "det_ggt", "epsilon_sampled",
           "gravity_resistance", "torque_resistance", "min_friction"]
LOWER_IS_BETTER = {"min_friction"}


def objects(root):
    out = []
    for name in sorted(os.listdir(root)):
        d = os.path.join(root, name)
        if not os.path.isdir(d):
            continue
        mesh = os.path.join(d, "collision_vhacd.obj")
        if not os.path.exists(mesh):
            cands = sorted(f for f in os.listdir(d) if "collision" in f and f.endswith(".obj"))
            if not cands:
                continue
            mesh = os.path.join(d, cands[0])
        out.append((name, mesh, "cm" if name == "025_mug" else "m"))
    return out


def run(cmd):
    p = subprocess.run(cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    return p.returncode, p.stdout, p.stderr


def auc(scores, labels):
    """ROC-AUC by the Mann-Whitney U statistic (ties count 1/2); None without both classes."""
    pos = [s for s, l in zip(scores, labels) if l]
    neg = [s for s, l in zip(scores, labels) if not l]
    if not pos or not neg:
        return None
    wins = 0.0
    for p in pos:
        for n in neg:
            wins += 1.0 if p > n else 0.5 if p == n else 0.0
    return wins / (len(pos) * len(neg))


def plan_and_validate(args, name, mesh, units, hand, metric, num, tag):
    grip = "hand" if args.grip_force is None else f"{args.grip_force:g}N"
    plan = os.path.join(args.out, f"plan_{tag}_{grip}_{name}_{hand}.json")
    val = os.path.join(args.out, f"val_{tag}_{grip}_{name}_{hand}.json")
    cand = args.candidates if hand == "parallel-jaw" else args.candidates_multi
    if not os.path.exists(val):
        grip_flag = [] if args.grip_force is None else ["--grip-force", str(args.grip_force)]
        # NAME+robust: ranked by the robust trials' p_gravity_margin over the best 3 x num by NAME
        # (--robust-pool 3); a plain NAME: by NAME alone (--robust-pool 0, plan's default).
        base, _, robust = metric.partition("+")
        pool = "3" if robust == "robust" else "0"
        code, _, err = run([args.bin, "plan", mesh, "--units", units, "--hand", hand, "--metric", base, "--robust-pool", pool,
                            "--num-grasps", str(num), "--max-candidates", str(cand), *grip_flag,
                            "--density", str(args.density), "--threads", "1", "--no-progress", "--out", plan])
        if code not in (0, 3):
            sys.exit(f"plan failed on {name}: {err}")
        if code == 3:
            return None, None
        code, _, err = run([args.bin, "validate", plan, "--out", val])
        if code != 0:
            sys.exit(f"validate failed on {name}: {err}")
        sys.stderr.write(f"{tag} {name} {hand}: {err.strip()}\n")
    with open(plan) as f:
        p = json.load(f)
    with open(val) as f:
        v = json.load(f)
    return p, v


def main():
    ap = argparse.ArgumentParser()
    here = os.path.dirname(os.path.abspath(__file__))
    ap.add_argument("--bin", default=os.path.join(here, "..", "build", "bin", "graspsynth"))
    ap.add_argument("--meshes", default=os.path.join(here, "..", "..", "shared", "meshes", "ycb-like"))
    ap.add_argument("--out", required=True)
    ap.add_argument("--hands", nargs="+", default=["parallel-jaw", "three-finger"])
    ap.add_argument("--num-grasps", type=int, default=20)
    ap.add_argument("--candidates", type=int, default=5000)
    ap.add_argument("--candidates-multi", type=int, default=1000)
    ap.add_argument("--grip-force", type=float, default=None,
                    help="normal force per contact [N] for every hand (default: each hand's own grip_force)")
    ap.add_argument("--density", type=float, default=400.0)
    ap.add_argument("--compare", nargs="*", default=["epsilon_l1", "gravity_resistance", "gravity_resistance+robust"])
    args = ap.parse_args()
    os.makedirs(args.out, exist_ok=True)
    objs = objects(args.meshes)
    rows = []
    for i, (name, mesh, units) in enumerate(objs):
        for hand in args.hands:
            p, v = plan_and_validate(args, name, mesh, units, hand, "epsilon_l1", args.num_grasps, "study")
            if p is None:
                continue
            for g, r in zip(p["grasps"], v["grasps"]):
                row = {"object": name, "half": i % 2, "hand": hand, "rank": g["rank"],
                       "held": r["held"], "held_gravity": r["held_gravity"],
                       "payload_kg": g.get("payload_kg"), "gravity_margin": g.get("gravity_margin")}
                for m in METRICS:
                    row[m] = g["quality"].get(m)
                rb = g.get("robust") or {}
                for k in ("p_force_closure", "p_gravity_margin", "mean", "p10"):
                    row["robust_" + k] = rb.get(k)
                rows.append(row)
    predictors = METRICS + ["gravity_margin", "robust_p_force_closure", "robust_p_gravity_margin",
                            "robust_mean", "robust_p10"]
    lines = ["| metric | " + " | ".join(f"{h}: AUC held_gravity | per object | {h}: AUC held" for h in args.hands) + " |",
             "|---|" + "---|---|---|" * len(args.hands)]
    best = {}
    for m in predictors:
        cells = []
        for h in args.hands:
            sel = [r for r in rows if r["hand"] == h and r.get(m) is not None]
            sign = -1 if m in LOWER_IS_BETTER else 1
            a1 = auc([sign * r[m] for r in sel], [r["held_gravity"] for r in sel])
            a2 = auc([sign * r[m] for r in sel], [r["held"] for r in sel])
            # Within one object (what a ranking decides): the mean AUC over the objects with both classes.
            per = [auc([sign * r[m] for r in sel if r["object"] == o], [r["held_gravity"] for r in sel if r["object"] == o])
                   for o in sorted({r["object"] for r in sel})]
            per = [a for a in per if a is not None]
            best.setdefault(h, []).append((a1 or 0, m))
            cells += ["-" if a1 is None else f"{a1:.3f}",
                      f"{sum(per) / len(per):.3f} ({len(per)})" if per else "-",
                      "-" if a2 is None else f"{a2:.3f}"]
        lines.append(f"| `{m}` | " + " | ".join(cells) + " |")
    counts = []
    for h in args.hands:
        sel = [r for r in rows if r["hand"] == h]
        objs_h = len({r["object"] for r in sel})
        counts.append(f"{h}: {len(sel)} grasps on {objs_h} objects, {sum(r['held_gravity'] for r in sel)} held gravity, "
                      f"{sum(r['held'] for r in sel)} held gravity and the shake")
    grip = "each hand's grip_force" if args.grip_force is None else "grip %.3g N" % args.grip_force
    out = ["## ROC-AUC per metric (plans ranked by epsilon_l1, top %d per object, %s, density %.3g kg/m^3)"
           % (args.num_grasps, grip, args.density), "", *lines, "", "; ".join(counts), ""]
    for h in args.hands:
        ranked = sorted(best[h], reverse=True)
        out.append(f"best predictor of held_gravity, {h}: " + ", ".join(f"{m} {a:.3f}" for a, m in ranked[:4]))
    out.append("")
    # Top-10 lists ranked by each compared metric, per half of the objects.
    out += ["## Top-10 grasps that hold, ranked by each metric", "",
            "| hand | --metric | objects 0, 2, 4, ... held_gravity | held | objects 1, 3, 5, ... held_gravity | held |",
            "|---|---|---|---|---|---|"]
    for h in args.hands:
        for m in args.compare:
            tally = [[0, 0, 0], [0, 0, 0]]
            for i, (name, mesh, units) in enumerate(objs):
                p, v = plan_and_validate(args, name, mesh, units, h, m, 10, "top10_" + m)
                if p is None:
                    continue
                for r in v["grasps"]:
                    tally[i % 2][0] += 1
                    tally[i % 2][1] += r["held_gravity"]
                    tally[i % 2][2] += r["held"]
            cells = []
            for t in tally:
                cells += [f"{t[1]}/{t[0]} ({100.0 * t[1] / max(t[0], 1):.0f} %)", f"{t[2]}/{t[0]} ({100.0 * t[2] / max(t[0], 1):.0f} %)"]
            out.append(f"| {h} | `{m}` | " + " | ".join(cells) + " |")
    text = "\n".join(out) + "\n"
    with open(os.path.join(args.out, "study.md"), "w") as f:
        f.write(text)
    with open(os.path.join(args.out, "study.json"), "w") as f:
        json.dump(rows, f, indent=1)
    print(text)


if __name__ == "__main__":
    main()
