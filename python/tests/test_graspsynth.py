"""The Python module against closed forms and against the command line (same inputs, same seed:
the same numbers). Run by ctest (python_module) with PYTHONPATH=build/python, GRASPSYNTH_CLI (the
graspsynth executable) and GRASPSYNTH_SOURCE_DIR set."""
import json
import math
import os
import subprocess
import threading

import numpy as np
import pytest

import graspsynth

SOURCE = os.environ.get("GRASPSYNTH_SOURCE_DIR", os.path.join(os.path.dirname(__file__), "..", ".."))
CLI = os.environ.get("GRASPSYNTH_CLI", os.path.join(SOURCE, "build", "bin", "graspsynth"))
BOX = os.path.join(SOURCE, "meshes", "box.obj")
CYLINDER = os.path.join(SOURCE, "meshes", "cylinder.obj")

# Run-record fields that are wall-clock times (differ between any two runs).
TIMINGS = {"time_s", "setup_time_s", "search_time_s", "candidates_per_second", "first_force_closure_s", "robust_time_s"}


def cli(*args):
    return subprocess.run([CLI, *args], capture_output=True, text=True)


def cli_error(*args):
    """The one error line of a failing command, without its 'graspsynth: error: ' prefix."""
    r = cli(*args)
    assert r.returncode == 2, r.stderr
    lines = r.stderr.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith("graspsynth: error: "), r.stderr
    return lines[0][len("graspsynth: error: "):]


def without_timings(doc):
    if isinstance(doc, dict):
        return {k: without_timings(v) for k, v in doc.items() if k not in TIMINGS}
    if isinstance(doc, list):
        return [without_timings(v) for v in doc]
    return doc


# ---- quality ---------------------------------------------------------------------------------

@pytest.mark.parametrize("mu", [0.1, 0.5, 1.0, 2.0])
def test_quality_planar_antipodal_closed_form(mu):
    # Contacts at (+-1, 0), outward normals: the L1 GWS is a tetrahedron with every facet at
    # mu / sqrt(2 + mu^2) from the origin.
    q = graspsynth.quality(np.array([[1.0, 0], [-1, 0]]), np.array([[1.0, 0], [-1, 0]]), mu,
                           planar=True, metrics="force_closure,epsilon_l1")
    assert q["force_closure"] is True
    assert q["epsilon_l1"] == pytest.approx(mu / math.sqrt(2 + mu * mu), abs=1e-12)
    assert q["wrench_count"] == 4


def test_quality_matches_the_command_line():
    path = os.path.join(SOURCE, "examples", "three_finger_grasp.json")
    with open(path) as f:
        given = json.load(f)
    points = np.array([c["point"] for c in given["contacts"]])
    normals = np.array([c["normal"] for c in given["contacts"]])
    fields = {k: v for k, v in given.items() if k not in ("contacts", "mu")}
    for options in ([], ["--method", "qhull", "--metrics", "force_closure,epsilon_l1,task_resistance"]):
        expected = json.loads(cli("quality", *options, path).stdout)
        kwargs = dict(zip([o.lstrip("-") for o in options[::2]], options[1::2]))
        got = graspsynth.quality(points, normals, given["mu"], **fields, **kwargs)
        assert got == expected  # doubles printed round-trip: exactly the same numbers


def test_quality_per_contact_friction_equals_uniform():
    rng = np.random.default_rng(4)
    for _ in range(10):
        d = rng.normal(size=(4, 3))
        n = d / np.linalg.norm(d, axis=1, keepdims=True)
        p = 0.03 * n
        uniform = graspsynth.quality(p, n, 0.4, metrics="epsilon_l1,force_closure")
        per_contact = graspsynth.quality(p, n, np.full(4, 0.4), metrics="epsilon_l1,force_closure")
        assert uniform == per_contact


def test_quality_force_group_shares_the_normal_force():
    # Two soft pads squeezing along y; pad 0 given twice. In one force group the copy adds
    # nothing (the pair's payload); without a group pad 0 could push twice the force.
    p = np.array([[0, -0.03, 0], [0, 0.03, 0], [0, -0.03, 0]])
    n = np.array([[0, -1.0, 0], [0, 1, 0], [0, -1, 0]])
    kw = dict(contact_model="soft", torsional_friction=0.0025, max_normal_force=70,
              metrics="gravity_resistance,torque_resistance")
    pair = graspsynth.quality(p[:2], n[:2], 0.5, **kw)
    grouped = graspsynth.quality(p, n, 0.5, force_group=[0, -1, 0], **kw)
    assert grouped["gravity_resistance"] == pytest.approx(pair["gravity_resistance"], rel=1e-9)
    assert grouped["torque_resistance"] == pytest.approx(pair["torque_resistance"], rel=1e-9)
    with pytest.raises(ValueError, match="force_group: expected one integer per contact"):
        graspsynth.quality(p, n, 0.5, force_group=[0, 0], **kw)


def test_quality_errors_are_the_command_lines(tmp_path):
    bad = tmp_path / "bad.json"
    bad.write_text(json.dumps({"contacts": [{"point": [0, 0, 0], "normal": [1, 0, 0]},
                                            {"point": [1, 0, 0], "normal": [0, 0, 0]}]}))
    line = cli_error("quality", str(bad))
    with pytest.raises(ValueError) as e:
        graspsynth.quality([[0, 0, 0], [1, 0, 0]], [[1, 0, 0], [0, 0, 0]])
    assert line == f"{bad}: input 0: {e.value}"
    assert str(e.value).startswith("contacts[1].normal: ")
    with pytest.raises(ValueError, match=r"^normals: 1 rows, expected one per point \(2\)$"):
        graspsynth.quality([[0, 0, 0], [1, 0, 0]], [[1, 0, 0]])
    with pytest.raises(ValueError, match=r"^points: expected an N x 3 array"):
        graspsynth.quality([0, 0, 0], [[1, 0, 0]])
    with pytest.raises(ValueError, match=r"^contacts\[0\]\.point"):  # JSON has no NaN: named here
        graspsynth.quality([[math.nan, 0, 0], [1, 0, 0]], [[1, 0, 0], [-1, 0, 0]])
    with pytest.raises(ValueError, match="^cone_edges: "):
        graspsynth.quality([[0, 0, 0], [1, 0, 0]], [[1, 0, 0], [-1, 0, 0]], cone_edges=2)
    with pytest.raises(TypeError, match="cone_edge"):
        graspsynth.quality([[0, 0, 0], [1, 0, 0]], [[1, 0, 0], [-1, 0, 0]], cone_edge=8)


# ---- meshes and hands ------------------------------------------------------------------------

def test_load_mesh_box_mass_properties_and_units():
    box = graspsynth.load_mesh(BOX)
    assert box.vertices.shape == (8, 3) and box.triangles.shape == (12, 3)
    props = box.mass_properties()
    assert props["volume"] == pytest.approx(0.05 * 0.04 * 0.10, rel=1e-7)  # 5 x 4 x 10 cm (the OBJ reader rounds to float)
    np.testing.assert_allclose(props["center_of_mass"], 0, atol=1e-15)
    # Inertia of a solid box at unit density about its centre: V (b^2 + c^2) / 12 ...
    v, (a, b, c) = props["volume"], (0.05, 0.04, 0.10)
    np.testing.assert_allclose(np.diag(props["inertia"]), [v * (b * b + c * c) / 12, v * (a * a + c * c) / 12,
                                                            v * (a * a + b * b) / 12], rtol=1e-7)
    in_mm = graspsynth.load_mesh(BOX, units="mm", scale=2.0)
    np.testing.assert_array_equal(in_mm.vertices, box.vertices * 0.001 * 2.0)
    np.testing.assert_array_equal(in_mm.triangles, box.triangles)
    same = graspsynth.Mesh(box.vertices, box.triangles)
    assert same.mass_properties()["volume"] == props["volume"]


def test_mesh_and_hand_errors_are_the_command_lines(tmp_path):
    missing = str(tmp_path / "missing.obj")
    line = cli_error("plan", missing, "--no-progress")
    with pytest.raises(ValueError) as e:
        graspsynth.load_mesh(missing)
    assert str(e.value) == line
    with pytest.raises(ValueError) as e:
        graspsynth.load_mesh(BOX, units="inch")
    assert str(e.value) == cli_error("plan", BOX, "--units", "inch").replace("--units", "units")
    line = cli_error("plan", BOX, "--hand", "no-such-hand")
    with pytest.raises(ValueError) as e:
        graspsynth.Hand.load("no-such-hand")
    assert str(e.value) == line.replace("--hand", "hand")  # the argument's name for the flag's
    with pytest.raises(ValueError, match=r"^triangles\[0\]: vertex index 9"):
        graspsynth.Mesh(np.zeros((3, 3)), [[0, 1, 9]])


def test_hand_load():
    hand = graspsynth.Hand.load("parallel-jaw")
    assert hand.name == "parallel-jaw" and hand.dof == 1 and len(hand.joint_names) == 1
    assert set(graspsynth.Hand.builtin_names()) >= {"parallel-jaw", "three-finger"}
    assert graspsynth.Hand.load("three-finger").dof >= 2


# ---- plan ------------------------------------------------------------------------------------

def cli_plan(tmp_path, mesh, *args):
    out = tmp_path / "grasps.json"
    r = cli("plan", mesh, "--no-progress", "--out", str(out), *args)
    assert r.returncode == 0, r.stderr
    with open(out) as f:
        return json.load(f)


def assert_same_plan(doc, result):
    """Module result == the command's grasps file: every field but wall-clock times, and each
    grasp's pose, contacts and qualities exactly (round-trip printed doubles)."""
    assert without_timings(json.loads(result.to_json())) == without_timings(doc)
    assert len(result.grasps) == len(doc["grasps"]) > 0
    for g, expected in zip(result.grasps, doc["grasps"]):
        assert g["X_object_tcp"].shape == (4, 4)
        np.testing.assert_array_equal(g["X_object_tcp"], np.array(expected["X_object_tcp"]))
        assert g["score"] == expected["score"]
        assert g["quality"] == expected["quality"]
        assert g["contacts"] == expected["contacts"]
        np.testing.assert_array_equal(g["contact_points"], [c["point"] for c in expected["contacts"]])
        np.testing.assert_array_equal(g["contact_normals"], [c["normal"] for c in expected["contacts"]])
        assert g["grasp_joints"] == expected["grasp_joints"]


def test_plan_same_seed_as_the_command_line_with_its_defaults(tmp_path):
    # Only the seed given: the module's defaults are the command's (the whole run record agrees).
    doc = cli_plan(tmp_path, BOX, "--seed", "7")
    result = graspsynth.plan(graspsynth.load_mesh(BOX), graspsynth.Hand.load("parallel-jaw"), seed=7)
    assert_same_plan(doc, result)
    assert result.candidates_evaluated == doc["run"]["candidates_evaluated"] == 5000


def test_plan_same_seed_as_the_command_line_with_options(tmp_path):
    doc = cli_plan(tmp_path, CYLINDER, "--seed", "3", "--max-candidates", "800", "--num-grasps", "4",
                   "--metric", "epsilon_l1", "--support-plane", "none", "--threads", "2", "--min-distance", "0.01",
                   "--robust-samples", "5", "--hand", "three-finger", "--density", "700", "--time-limit", "0")
    result = graspsynth.plan(CYLINDER, "three-finger", seed=3, max_candidates=800, num_grasps=4,
                             metric="epsilon_l1", support_plane="none", threads=2, min_distance=0.01,
                             robust_samples=5, density=700.0, time_limit=0)
    assert_same_plan(doc, result)


def test_plan_option_errors_name_the_option():
    mesh = graspsynth.load_mesh(BOX)
    for option, value, flag_value in [("num_grasps", 0, "0"), ("metric", "epsilon_l3", "epsilon_l3"),
                                      ("min_distance", -1.0, "-1"), ("up", "w", "w"), ("cone_edges", 1, "1"),
                                      ("approach_cone", "0,0,-1:200", "0,0,-1:200"), ("grip_force", -2.0, "-2")]:
        flag = "--" + option.replace("_", "-")
        line = cli_error("plan", BOX, "--no-progress", flag, flag_value)
        with pytest.raises(ValueError) as e:
            graspsynth.plan(mesh, "parallel-jaw", **{option: value})
        assert str(e.value) == line.replace(flag, option), option
    with pytest.raises(TypeError, match="'num_grasp'"):
        graspsynth.plan(mesh, "parallel-jaw", num_grasp=3)
    with pytest.raises(TypeError, match="^seed: "):
        graspsynth.plan(mesh, "parallel-jaw", seed="one")
    with pytest.raises(ValueError, match="^seed: "):
        graspsynth.plan(mesh, "parallel-jaw", seed=-1)


def test_plan_releases_the_gil():
    # While plans run in two threads, this thread keeps running Python code: with the GIL held by
    # a plan it would wait for the whole plan instead. The plans agree with a sequential one.
    mesh, hand = graspsynth.load_mesh(BOX), graspsynth.Hand.load("parallel-jaw")
    results = [None, None]

    def run(i):
        results[i] = graspsynth.plan(mesh, hand, seed=5, max_candidates=1500, robust_samples=0)

    threads = [threading.Thread(target=run, args=(i,)) for i in range(2)]
    for t in threads:
        t.start()
    ticks = 0
    while any(t.is_alive() for t in threads):
        ticks += 1
        threads[0].join(0.001)
    for t in threads:
        t.join()
    assert ticks > 20
    sequential = graspsynth.plan(mesh, hand, seed=5, max_candidates=1500, robust_samples=0)
    for r in results:
        assert without_timings(json.loads(r.to_json())) == without_timings(json.loads(sequential.to_json()))
