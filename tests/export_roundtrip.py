#!/usr/bin/env python3
"""graspsynth export, read back by other code: plan with the Franka hand config on the bundled
mug, export moveit / isaac / graspgen, parse them with PyYAML and json, and check against the
grasps file and the URDF (parsed here, independently of the C++ hand model):
  - every format's root pose composed with X_root_tcp (from the URDF's joint origins and the
    config's tcp link) is the grasps file's X_object_tcp within 1e-9;
  - MoveIt's joint states list every moving joint of the hand's subtree, mimic joints follow the
    URDF's mimic rule; Isaac's cspace lists the actuated joints;
  - MoveIt's approach is the file's approach direction and distance; every Grasp field present.
  - the grasps file's own X_object_root and joint states agree with the same URDF numbers.
With the third argument `acronym`: the ACRONYM HDF5 export read back with h5py instead, its
transforms times the inverse of ACRONYM's gripper frame (built here from the config's axes and
the URDF) are X_object_tcp within 1e-9, the gripper's x axis is the URDF finger joint's axis.
Usage: export_roundtrip.py BINARY SOURCE_DIR [acronym]   (exit 77 = skipped)
"""
import json
import math
import os
import subprocess
import sys
import tempfile
import xml.etree.ElementTree as ET

try:
    import numpy as np
    import yaml
except ImportError as e:  # the packages are in scripts/setup.sh
    print(f"skipped: {e} (apt-get install python3-yaml python3-numpy)")
    sys.exit(77)

binary, source = sys.argv[1], sys.argv[2]
mode = sys.argv[3] if len(sys.argv) > 3 else "yaml"
if mode == "acronym":
    try:
        import h5py
    except ImportError as e:
        print(f"skipped: {e} (apt-get install python3-h5py)")
        sys.exit(77)
config_path = os.path.join(source, "tests/hands/franka_hand.json")
config = json.load(open(config_path))
urdf_path = os.path.normpath(os.path.join(os.path.dirname(config_path), config["urdf"]))
if not os.path.exists(urdf_path):
    print(f"skipped: {urdf_path} not found (../shared/hands)")
    sys.exit(77)


def rpy_matrix(r, p, y):
    cr, sr, cp, sp, cy, sy = math.cos(r), math.sin(r), math.cos(p), math.sin(p), math.cos(y), math.sin(y)
    return np.array([[cy * cp, cy * sp * sr - sy * cr, cy * sp * cr + sy * sr],
                     [sy * cp, sy * sp * sr + cy * cr, sy * sp * cr - cy * sr],
                     [-sp, cp * sr, cp * cr]])


def origin(joint):
    o = joint.find("origin")
    xyz = [float(v) for v in (o.get("xyz", "0 0 0") if o is not None else "0 0 0").split()]
    rpy = [float(v) for v in (o.get("rpy", "0 0 0") if o is not None else "0 0 0").split()]
    T = np.eye(4)
    T[:3, :3] = rpy_matrix(*rpy)
    T[:3, 3] = xyz
    return T


urdf = ET.parse(urdf_path).getroot()
joints = urdf.findall("joint")
by_child = {j.find("child").get("link"): j for j in joints}
root, tcp = config["root_link"], config["tcp_link"]
X_root_tcp = np.eye(4)
link = tcp
while link != root:  # tcp_link's chain of fixed joints up to the root
    j = by_child[link]
    assert j.get("type") == "fixed", j.get("name")
    X_root_tcp = origin(j) @ X_root_tcp
    link = j.find("parent").get("link")
subtree, frontier = {root}, [root]
while frontier:
    parent = frontier.pop()
    for j in joints:
        if j.find("parent").get("link") == parent:
            subtree.add(j.find("child").get("link"))
            frontier.append(j.find("child").get("link"))
moving = [j for j in joints if j.get("type") != "fixed" and j.find("parent").get("link") in subtree]

failures = []


def check(cond, what):
    if not cond:
        failures.append(what)


def pose(position, quat_xyzw):
    x, y, z, w = quat_xyzw
    R = np.array([[1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)],
                  [2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)],
                  [2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)]])
    T = np.eye(4)
    T[:3, :3] = R
    T[:3, 3] = position
    return T


def check_joint_state(values, actuated, what):
    """values: every moving joint -> value; actuated: the actuated joints' values."""
    check(sorted(values) == sorted(j.get("name") for j in moving), f"{what}: joints {sorted(values)}")
    for j in moving:
        mimic = j.find("mimic")
        if mimic is None:
            check(abs(values[j.get("name")] - actuated[j.get("name")]) < 1e-12, f"{what}: {j.get('name')}")
        else:
            expected = float(mimic.get("multiplier", 1)) * values[mimic.get("joint")] + float(mimic.get("offset", 0))
            check(abs(values[j.get("name")] - expected) < 1e-12, f"{what}: mimic {j.get('name')}")


def acronym(tmp, grasps_path, grasps):
    path = os.path.join(tmp, "g.h5")
    r = subprocess.run([binary, "export", grasps_path, "--format", "acronym", "--out", path],
                       capture_output=True, text=True)
    if r.returncode == 2 and "built without HDF5" in r.stderr:
        print(f"skipped: {r.stderr.strip()}")
        sys.exit(77)
    check(r.returncode == 0, f"acronym: export failed: {r.stderr}")
    f = h5py.File(path, "r")
    T = np.array(f["grasps/transforms"])
    check(T.shape == (len(grasps), 4, 4), f"acronym: transforms {T.shape}")
    # ACRONYM's gripper frame (acronym_tools create_gripper_marker: base at the origin, fingers at
    # x = +-0.041 m, reaching along +z): z = approach, x = closing axis, at the root link.
    z = np.array(config["approach_axis"], float)
    x = np.array(config["closing_axis"], float)
    X_tcp_gripper = np.eye(4)
    X_tcp_gripper[:3, :3] = np.column_stack([x, np.cross(z, x), z])
    X_tcp_gripper[:3, 3] = np.linalg.inv(X_root_tcp)[:3, 3]
    X_gripper_tcp = np.linalg.inv(X_tcp_gripper)
    check(np.abs(np.array(f["graspsynth/X_gripper_tcp"]) - X_gripper_tcp).max() < 1e-12, "acronym: X_gripper_tcp")
    X_root_gripper = X_root_tcp @ X_tcp_gripper
    finger = next(j for j in moving if j.find("mimic") is None)
    axis = np.array([float(v) for v in finger.find("axis").get("xyz").split()])
    check(finger.find("parent").get("link") == root, "acronym: the finger joint hangs from the root link")
    axis_root = origin(finger)[:3, :3] @ axis
    check(abs(abs(X_root_gripper[:3, 0] @ axis_root) - 1) < 1e-12, "acronym: gripper x is not the finger axis")
    for i, g in enumerate(grasps):
        check(np.abs(T[i] @ X_gripper_tcp - np.array(g["X_object_tcp"])).max() < 1e-9, f"acronym {i}: transform")
    check(f["object/file"][()].decode() == json.load(open(grasps_path))["object"]["file"], "acronym: object/file")
    check(f["object/scale"][()] == 1.0, "acronym: object/scale")
    check("object/mass" in f, "acronym: object/mass")
    q = f["grasps/qualities/graspsynth"]
    check(list(q["force_closure"]) == [1] * len(grasps), "acronym: force_closure")
    check(list(q["score"]) == [g["score"] for g in grasps], "acronym: score")
    check(list(q["epsilon_l1"]) == [g["quality"]["epsilon_l1"] for g in grasps], "acronym: epsilon_l1")


with tempfile.TemporaryDirectory() as tmp:
    grasps_path = os.path.join(tmp, "g.json")
    subprocess.run([binary, "plan", os.path.join(source, "meshes/mug.obj"), "--hand", config_path,
                    "--support-plane", "z=0", "--max-candidates", "400", "--time-limit", "0",
                    "--num-grasps", "5", "--no-progress", "--out", grasps_path], check=True)
    grasps = json.load(open(grasps_path))["grasps"]
    check(len(grasps) > 0, "the plan found no grasp")
    if mode == "acronym":
        acronym(tmp, grasps_path, grasps)
        if failures:
            print("\n".join(failures))
            sys.exit(1)
        print(f"ok: {len(grasps)} grasps read back from the ACRONYM HDF5 file")
        sys.exit(0)
    for i, g in enumerate(grasps):  # the grasps file's own root pose and joint states
        check(np.abs(np.array(g["X_object_root"]) @ X_root_tcp - np.array(g["X_object_tcp"])).max() < 1e-9,
              f"grasps file {i}: X_object_root x X_root_tcp != X_object_tcp")
        check(np.abs(pose(g["root_position"], g["root_quat_xyzw"]) - np.array(g["X_object_root"])).max() < 1e-12,
              f"grasps file {i}: root_position / root_quat_xyzw")
        check_joint_state(g["grasp_joint_state"], g["grasp_joints"], f"grasps file {i}: grasp_joint_state")
        check_joint_state(g["pregrasp_joint_state"], g["pregrasp_joints"], f"grasps file {i}: pregrasp_joint_state")
    out = {}
    for fmt in ("moveit", "isaac", "graspgen"):
        path = os.path.join(tmp, fmt)
        subprocess.run([binary, "export", grasps_path, "--format", fmt, "--out", path], check=True)
        out[fmt] = open(path).read()
    X_tcp = [np.array(g["X_object_tcp"]) for g in grasps]

    moveit = yaml.safe_load(out["moveit"])
    check(isinstance(moveit, list) and len(moveit) == len(grasps), "moveit: one Grasp per grasp")
    fields = {"id", "pre_grasp_posture", "grasp_posture", "grasp_pose", "grasp_quality", "pre_grasp_approach",
              "post_grasp_retreat", "post_place_retreat", "max_contact_force", "allowed_touch_objects"}
    for i, (m, g) in enumerate(zip(moveit, grasps)):
        check(set(m) == fields, f"moveit {i}: fields {sorted(m)}")
        p, o = m["grasp_pose"]["pose"]["position"], m["grasp_pose"]["pose"]["orientation"]
        T = pose([p["x"], p["y"], p["z"]], [o["x"], o["y"], o["z"], o["w"]])
        check(np.abs(T @ X_root_tcp - X_tcp[i]).max() < 1e-9, f"moveit {i}: root pose x X_root_tcp != X_object_tcp")
        check(m["grasp_pose"]["header"]["frame_id"] == "object", f"moveit {i}: frame_id")
        for key, joints_key in (("grasp_posture", "grasp_joints"), ("pre_grasp_posture", "pregrasp_joints")):
            names = m[key]["joint_names"]
            check(len(names) == len(set(names)), f"moveit {i}: {key} names a joint twice")
            check_joint_state(dict(zip(names, m[key]["points"][0]["positions"])), g[joints_key], f"moveit {i}: {key}")
        a = m["pre_grasp_approach"]
        v = a["direction"]["vector"]
        check(np.abs(np.array([v["x"], v["y"], v["z"]]) - np.array(g["approach"]["direction"])).max() < 1e-12,
              f"moveit {i}: approach direction")
        check(abs(a["desired_distance"] - g["approach"]["distance"]) < 1e-15, f"moveit {i}: approach distance")
        check(m["grasp_quality"] == g["score"], f"moveit {i}: quality")

    isaac = yaml.safe_load(out["isaac"])
    check(isaac["format"] == "isaac_grasp" and isaac["format_version"] == 1.0, "isaac: header")
    check(isaac["gripper_frame"] == root, "isaac: gripper_frame")
    check(len(isaac["grasps"]) == len(grasps), "isaac: one entry per grasp")
    for i, g in enumerate(grasps):
        e = isaac["grasps"][f"grasp_{g['rank']}"]
        w, xyz = e["orientation"]["w"], e["orientation"]["xyz"]
        T = pose(e["position"], xyz + [w])
        check(np.abs(T @ X_root_tcp - X_tcp[i]).max() < 1e-9, f"isaac {i}: root pose x X_root_tcp != X_object_tcp")
        check(0 <= e["confidence"] <= 1, f"isaac {i}: confidence {e['confidence']}")
        check(e["cspace_position"] == g["grasp_joints"], f"isaac {i}: cspace_position")
        check(e["pregrasp_cspace_position"] == g["pregrasp_joints"], f"isaac {i}: pregrasp_cspace_position")

    graspgen = json.loads(out["graspgen"])
    for i, T in enumerate(graspgen["grasps"]["transforms"]):
        check(np.abs(np.array(T) @ X_root_tcp - X_tcp[i]).max() < 1e-9, f"graspgen {i}: transform")

if failures:
    print("\n".join(failures))
    sys.exit(1)
print(f"ok: {len(grasps)} grasps in 3 formats read back")
