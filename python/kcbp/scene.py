"""A bundled scene with and without kcbp: its collidable geom pairs as harness cases, and the same
simulated states seen by both."""
import time

import mujoco
import numpy as np

from . import mjcf, truth
from .suites import Case, mesh_truth, sphere_truth


def is_convex(shape):
    """A closed mesh whose enclosed volume equals its hull's; open meshes count as concave."""
    from . import _ext
    v, f = shape.vertices, shape.faces
    tri = v[f]
    vol = np.einsum("ij,ij->i", tri[:, 0], np.cross(tri[:, 1], tri[:, 2])).sum() / 6
    hull = _ext.exact_hull(np.ascontiguousarray(v))[2]
    return vol > 0 and hull / vol < 1.001


def _plane_truth(kc):
    return truth.plane_mesh_gap(kc.d.geom_xpos[kc.ga], kc.d.geom_xmat[kc.ga].reshape(3, 3), kc.world_triangles(kc.gb)) <= 0


def scene_cases(path):
    """Every geom pair of the scene that kcbp answers (at least one geom carries the plugin), on
    different bodies that are not both static, as a posed-comparison Case."""
    mk = mujoco.MjModel.from_xml_string(mjcf.scene_xml(path, with_plugin=True))
    mn = mujoco.MjModel.from_xml_string(mjcf.scene_xml(path, with_plugin=False))
    shapes = [mjcf.Shape.from_model(mn, g) for g in range(mn.ngeom)]
    convex = {}
    cases = []
    for i in range(mn.ngeom):
        for j in range(i + 1, mn.ngeom):
            if mk.geom_plugin[i] < 0 and mk.geom_plugin[j] < 0:
                continue
            if mn.geom_bodyid[i] == mn.geom_bodyid[j] or (mn.body_weldid[mn.geom_bodyid[i]] == 0 and mn.body_weldid[mn.geom_bodyid[j]] == 0):
                continue
            if not ((mn.geom_contype[i] & mn.geom_conaffinity[j]) or (mn.geom_contype[j] & mn.geom_conaffinity[i])):
                continue
            a, b = shapes[i], shapes[j]
            if b.type == "plane":
                a, b = b, a
            for s in (a, b):
                if s.type == "mesh" and s.name not in convex:
                    convex[s.name] = is_convex(s)
            concave = any(s.type == "mesh" and not convex[s.name] for s in (a, b))
            t = None
            if concave:
                if a.type == "plane":
                    t = _plane_truth
                elif b.type == "sphere" and a.type == "mesh":
                    t = sphere_truth(float(b.size[0]))
                elif a.type == "mesh" and b.type == "mesh":
                    t = mesh_truth
            cases.append(Case(f"{a.name}-{b.name}", a, b, truth=t, uniform_share=0.5 if concave else 0.0))
            cases[-1].concave = concave
    return cases


def simulate(path, steps, with_plugin):
    """Steps the scene; returns (model, mean seconds per step, qpos every 10 steps)."""
    m = mujoco.MjModel.from_xml_string(mjcf.scene_xml(path, with_plugin))
    d = mujoco.MjData(m)
    states = []
    t0 = time.perf_counter()
    for s in range(steps):
        mujoco.mj_step(m, d)
        if s % 10 == 9:
            states.append(d.qpos.copy())
    return m, (time.perf_counter() - t0) / steps, states


def replay_contacts(path, states):
    """The plugin run's states replayed in both models: per state, contacts and deepest depth per model."""
    out = {}
    for with_plugin in (True, False):
        m = mujoco.MjModel.from_xml_string(mjcf.scene_xml(path, with_plugin))
        d = mujoco.MjData(m)
        n, depth = [], []
        for q in states:
            d.qpos[:] = q
            mujoco.mj_forward(m, d)
            n.append(d.ncon)
            depth.append(float(d.contact.dist[:d.ncon].min()) if d.ncon else 0.0)
        out["kcbp" if with_plugin else "mujoco"] = (np.array(n), np.array(depth))
    return out
