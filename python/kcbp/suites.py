"""The harness's built-in comparisons, each a list of geom pairs with their reference:
- convex: convex meshes, kcbp against MuJoCo's own hull collision (not the exact penetration on the
  finer meshes: truth.convex_penetration, python/README.md);
- primitives: tessellated primitives under kcbp against MuJoCo's primitive colliders;
- concave: meshes from the scenes, kcbp and MuJoCo's hull answer against the geometric answer."""
import os

import numpy as np

from . import mjcf, shapes, truth
from ._paths_runtime import models_dir


class Case:
    def __init__(self, name, a, b, ref_a=None, truth=None, extra_depth=0.0, extra_angle=0.0, uniform_share=0.0):
        self.name, self.a, self.b = name, a, b
        self.ref_a = ref_a or a  # what MuJoCo collides in the reference model in place of A
        self.truth, self.extra_depth, self.extra_angle, self.uniform_share = truth, extra_depth, extra_angle, uniform_share

    def xml(self, config=None):
        return mjcf.pair_xml(self.ref_a, self.b, plugin=False), mjcf.pair_xml(self.a, self.b, plugin=True, config=config)


def convex_cases():
    box = shapes.box_mesh([0.04, 0.03, 0.02])
    ball = shapes.sphere_mesh(0.03, n=400)
    cyl = shapes.cylinder_mesh(0.02, 0.04, n=24)
    return [Case("sphere400-box (meshes)", ball, box), Case("box-box (meshes)", box, shapes.box_mesh([0.03, 0.03, 0.03])),
            Case("cylinder24-sphere400 (meshes)", cyl, ball)]


def primitive_cases():
    out = []
    sph = shapes.sphere_mesh(0.03, n=3000)
    err = shapes.inset(sph)
    ang = float(np.degrees(np.arccos(1 - err / 0.03)))
    out.append(Case("sphere~mesh vs box", sph, shapes.primitive("box", [0.04, 0.03, 0.02]),
                    ref_a=shapes.primitive("sphere", [0.03, 0, 0]), extra_depth=err, extra_angle=ang))
    box = shapes.box_mesh([0.04, 0.03, 0.02])
    for other in (shapes.primitive("sphere", [0.02, 0, 0]), shapes.primitive("capsule", [0.015, 0.03, 0]),
                  shapes.primitive("box", [0.03, 0.02, 0.025])):
        out.append(Case(f"box~mesh vs {other.type}", box, other, ref_a=shapes.primitive("box", [0.04, 0.03, 0.02])))
    cyl = shapes.cylinder_mesh(0.02, 0.04, n=96)
    out.append(Case("cylinder~mesh vs box", cyl, shapes.primitive("box", [0.03, 0.03, 0.03]),
                    ref_a=shapes.primitive("cylinder", [0.02, 0.04, 0]), extra_depth=0.02 * (1 - np.cos(np.pi / 96)),
                    extra_angle=float(np.degrees(np.pi / 96))))
    return out


def sphere_truth(r):
    return lambda kc: truth.sphere_mesh_gap(kc.d.geom_xpos[kc.gb], r, kc.world_triangles(kc.ga)) <= 0


def mesh_truth(kc):
    return truth.meshes_touch(kc.world_triangles(kc.ga), kc.world_triangles(kc.gb))


def scene_shape(scene, geom):
    """A geom of a bundled scene as MuJoCo compiled it (mesh vertices in the geom frame)."""
    import mujoco
    m = mujoco.MjModel.from_xml_string(mjcf.scene_xml(os.path.join(models_dir(), "scenes", scene), with_plugin=False))
    return mjcf.Shape.from_model(m, mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_GEOM, geom))


def concave_cases():
    bowl = scene_shape("ball_bowl.xml", "bowl")
    torus, ball = scene_shape("ball_torus.xml", "torus"), scene_shape("ball_torus.xml", "ball")
    mug = scene_shape("mug_peg.xml", "mug")
    peg = shapes.cylinder_mesh(0.008, 0.06, n=48, name="peg~mesh")
    return [Case("bowl vs sphere r0.02", bowl, shapes.primitive("sphere", [0.02, 0, 0]), truth=sphere_truth(0.02), uniform_share=0.5),
            Case("torus vs ball (meshes)", torus, ball, truth=mesh_truth, uniform_share=0.5),
            Case("mug vs peg~mesh", mug, peg, truth=mesh_truth, uniform_share=0.5)]


SUITES = {"convex": convex_cases, "primitives": primitive_cases, "concave": concave_cases}
