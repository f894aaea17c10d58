"""The contact harness: its geometric reference, its MJCF rewriting, and the comparisons the issue
asks for (convex meshes and tessellated primitives against MuJoCo, concave meshes against the
geometric answer)."""
import json
import os

import mujoco
import numpy as np
import pytest

from kcbp import agreement, compare, mjcf, suites, truth
from kcbp._paths_runtime import models_dir

from conftest import box_mesh


def test_point_triangle_distance_regions():
    tri = np.array([[[0, 0, 0], [1, 0, 0], [0, 1, 0]]], float)
    for p, d in [([0.2, 0.2, 0.5], 0.5), ([-1, 0, 0], 1.0), ([0.5, -2, 0], 2.0), ([1, 1, 0], 0.5 ** 0.5)]:
        assert truth.point_triangle_distance(np.array(p, float), tri[:, 0], tri[:, 1], tri[:, 2])[0] == pytest.approx(d)


def test_meshes_touch_is_exact_for_cubes():
    v, f = box_mesh(0.5)
    a = v[f]
    assert truth.meshes_touch(a, a + [0.99, 0, 0]) and not truth.meshes_touch(a, a + [1.01, 0, 0])
    assert truth.sphere_mesh_gap([0, 0, 0.8], 0.25, a) == pytest.approx(0.05)


def test_convex_penetration_is_the_least_overlap_axis():
    # Two unit cubes: one face over another (the face normal), and crossed at an edge each, where the
    # least overlap is along neither cube's faces but the cross product of the two edges.
    v, f = box_mesh(0.5)

    def cube(center, rot=np.eye(3)):
        return (v @ rot.T + center)[f]
    d, n = truth.convex_penetration(cube([0, 0, 0]), cube([0, 0, 0.9]))
    assert d == pytest.approx(0.1) and np.allclose(n, [0, 0, 1])
    d, n = truth.convex_penetration(cube([0, 0, 0]), cube([0, 0, 1.2]))
    assert d == pytest.approx(-0.2)
    c, s = np.cos(np.pi / 4), np.sin(np.pi / 4)
    about_x = np.array([[1, 0, 0], [0, c, -s], [0, s, c]])
    about_y = np.array([[c, 0, s], [0, 1, 0], [-s, 0, c]])
    a = cube([0, 0, 0], about_x)                              # its top edge runs along x, at z = sqrt(1/2)
    b = cube([0, 0, 2 * np.sqrt(0.5) - 0.05], about_y)        # its bottom edge along y crosses it, 0.05 deep
    d, n = truth.convex_penetration(a, b)
    assert d == pytest.approx(0.05) and np.allclose(np.abs(n), [0, 0, 1])


def test_exact_counts_the_poses_where_each_answer_matches_the_separating_axes(plugin_loaded, capsys):
    """compare --exact on the box-box suite: MuJoCo's box-box EPA matches the exact penetration at
    most poses (90% at 200); kcbp's core, whose separating-axis test on convex patches includes the
    edge-edge axes, at least as many (100% at 200). A fault in the counting (penetrating poses
    miscounted, a count blind to the tolerance) fails."""
    case = {c.name: c for c in suites.SUITES["convex"]()}["box-box (meshes)"]
    ref_xml, kcbp_xml = case.xml()
    rec = agreement.run_posed(ref_xml, kcbp_xml, poses=40, seed=8, exact=True)
    s = agreement.exact_summary(rec)
    assert 20 <= s["penetrating"] <= 40
    assert s["penetrating"] == int((rec["d_exact"] > 0).sum())
    assert s["ref_exact"] >= 0.6 * s["penetrating"] and s["core_exact"] >= s["ref_exact"]
    # Depths off by 1% of the size match nowhere.
    off = dict(rec, d_ref=rec["d_ref"] - 0.01 * rec["size"], d_core=rec["d_core"] - 0.01 * rec["size"])
    assert agreement.exact_summary(off) == {"penetrating": s["penetrating"], "ref_exact": 0, "core_exact": 0}
    # Loosened tolerances admit at least as many, and a pose apart never counts.
    loose = agreement.exact_summary(rec, depth_tol=1e-2, angle_tol=20)
    assert loose["ref_exact"] >= s["ref_exact"] and loose["core_exact"] >= s["core_exact"]
    assert compare.main(["--suite", "convex", "--poses", "4", "--exact", "--steps", "0"]) == 0
    assert "against the exact penetration" in capsys.readouterr().out


def test_scene_without_plugin_has_none(plugin_loaded):
    path = os.path.join(models_dir(), "scenes", "ball_bowl.xml")
    with_k = mujoco.MjModel.from_xml_string(mjcf.scene_xml(path, True))
    without = mujoco.MjModel.from_xml_string(mjcf.scene_xml(path, False))
    assert with_k.nplugin == 1 and without.nplugin == 0 and (with_k.geom_plugin >= 0).sum() == 1
    assert (without.geom_plugin >= 0).sum() == 0 and without.ngeom == with_k.ngeom


def _run(case, poses=1000, config=None):
    ref, kx = case.xml(config)
    rec = agreement.run_posed(ref, kx, poses=poses, seed=7, truth=case.truth, uniform_share=case.uniform_share)
    s = agreement.summarize(rec, case.extra_depth, case.extra_angle)
    assert s["poses"] == poses and 0.3 <= s["contact_share"] <= 0.95, s  # the sample has both contacts and misses
    return s


def _cases(suite):
    return {c.name: c for c in suites.SUITES[suite]()}


CORE_FAULT = pytest.mark.xfail(strict=True, reason="kcbp's own convex answer differs from MuJoCo's hull collision, which "
                                                   "is not the exact penetration of these tessellated meshes either "
                                                   "(python/README.md)")


@pytest.mark.parametrize("name", list(_cases("convex")))
def test_convex_meshes_agree_with_mujoco_hull(plugin_loaded, name):
    # With the default config convex="mujoco", a pair of convex meshes goes to MuJoCo's own exact
    # convex collision: this checks that dispatch (convexity detected, the saved function called).
    assert _run(_cases("convex")[name])["agree"] >= 0.99


# kcbp's own answer for convex pairs (config convex="kcbp"): the floors are the agreement measured
# when the patch normal became the lens's thinnest direction (67%, 64%, 48% on 300 poses), so a
# regression in the core's contacts fails here; the 99% is the strict xfail below.
CORE_FLOORS = {"sphere400-box (meshes)": 0.55, "box-box (meshes)": 0.55, "cylinder24-sphere400 (meshes)": 0.40}


@pytest.mark.parametrize("name", list(CORE_FLOORS))
def test_kcbp_convex_answer_keeps_its_measured_agreement(plugin_loaded, name):
    assert _run(_cases("convex")[name], config={"convex": "kcbp"})["agree"] >= CORE_FLOORS[name]


@CORE_FAULT
@pytest.mark.parametrize("name", list(_cases("convex")))
def test_kcbp_convex_answer_agrees_with_mujoco_hull(plugin_loaded, name):
    assert _run(_cases("convex")[name], config={"convex": "kcbp"})["agree"] >= 0.99


@pytest.mark.parametrize("name", ["box~mesh vs sphere", "box~mesh vs capsule"])
def test_box_mesh_agrees_with_mujoco_primitives(plugin_loaded, name):
    assert _run(_cases("primitives")[name])["agree"] >= 0.99


# A convex mesh against a box goes to MuJoCo's convex path (plugin README, config `convex`). Against
# MuJoCo's primitive box-box collider that path still differs beyond 1e-4 of the size on edge-edge
# poses (agreement over these 1000 poses: box mesh vs box 92.3%, cylinder mesh vs box 91.1%, in
# `make demo`'s report): MuJoCo's two colliders disagree with each other there, so these two stay
# strict xfails until kcbp answers them better than both.
MUJOCO_BOX_COLLIDERS_DIFFER = pytest.mark.xfail(strict=True, reason="MuJoCo's convex path and its primitive box collider "
                                                                   "differ on edge-edge poses")


@pytest.mark.parametrize("name", ["sphere~mesh vs box",
                                  pytest.param("box~mesh vs box", marks=MUJOCO_BOX_COLLIDERS_DIFFER),
                                  pytest.param("cylinder~mesh vs box", marks=MUJOCO_BOX_COLLIDERS_DIFFER)])
def test_tessellated_primitives_agree_with_mujoco_primitives(plugin_loaded, name):
    assert _run(_cases("primitives")[name])["agree"] >= 0.99


@pytest.mark.parametrize("name", list(_cases("concave")))
def test_concave_hull_is_wrong_where_kcbp_matches_geometry(plugin_loaded, name):
    s = _run(_cases("concave")[name], poses=200)
    assert s["hull_wrong"] >= 0.02 and s["hull_wrong_kcbp_right"] >= 0.02, s
    assert s["kcbp_wrong"] <= 0.01, s


def test_compare_cli_on_a_scene(plugin_loaded, tmp_path, capsys):
    out = tmp_path / "c.json"
    assert compare.main([os.path.join(models_dir(), "scenes", "ball_bowl.xml"), "--poses", "60", "--steps", "50",
                         "--json", str(out)]) == 0
    text = capsys.readouterr().out
    assert "| bowl-ball | 60 |" in text and "us/step with kcbp" in text
    data = json.loads(out.read_text())
    assert data["pairs"][0]["poses"] == 60 and data["simulation"]["us_per_step_kcbp"] > 0
