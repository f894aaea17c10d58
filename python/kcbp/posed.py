"""Posing two geoms against each other in MuJoCo and reading the contacts of that pair."""
import time

import mujoco
import numpy as np


class PairModel:
    """A compiled pair model (see mjcf.pair_xml): geom 0 is A (world), geom 1 is B (free body)."""

    def __init__(self, xml):
        self.m = mujoco.MjModel.from_xml_string(xml)
        self.d = mujoco.MjData(self.m)
        self.ga, self.gb = 0, 1
        self.b_offset = self.m.geom_pos[self.gb].copy()  # B's geom centre in its body frame
        self.b_quat = self.m.geom_quat[self.gb].copy()
        self.size_a = 2 * float(self.m.geom_rbound[self.ga])
        self.size_b = 2 * float(self.m.geom_rbound[self.gb])
        self.collide_seconds = 0.0
        mujoco.mj_kinematics(self.m, self.d)  # A is static: its pose is fixed from here on
        self.center_a = self.d.geom_xpos[self.ga].copy()
        self.a_is_plane = self.m.geom_type[self.ga] == mujoco.mjtGeom.mjGEOM_PLANE

    def place(self, center, quat):
        """Puts B's geom centre at `center` with body orientation `quat` (w, x, y, z)."""
        rot = np.zeros(9)
        mujoco.mju_quat2Mat(rot, quat)
        self.d.qpos[:3] = center - rot.reshape(3, 3) @ self.b_offset
        self.d.qpos[3:7] = quat
        mujoco.mj_kinematics(self.m, self.d)

    def distance(self, distmax):
        """MuJoCo's signed distance between A and B (negative when penetrating), through the collision table."""
        return mujoco.mj_geomDistance(self.m, self.d, self.ga, self.gb, distmax, None)

    def touching(self):
        """Whether MuJoCo reports any contact for the pair (margin 0). Bisection uses this rather than
        mj_geomDistance, whose answer under a large distmax is not reliable for meshes."""
        mujoco.mj_collision(self.m, self.d)
        return self.d.ncon > 0

    def contacts(self):
        """(dist (n,), normal (n, 3) from A to B, pos (n, 3)) of the pair, deepest first."""
        t0 = time.perf_counter()
        mujoco.mj_collision(self.m, self.d)
        self.collide_seconds += time.perf_counter() - t0
        n = self.d.ncon
        if n == 0:
            return np.zeros(0), np.zeros((0, 3)), np.zeros((0, 3))
        con = self.d.contact
        geom = np.array(con.geom[:n])
        dist = np.array(con.dist[:n])
        normal = np.array(con.frame[:n, :3])
        pos = np.array(con.pos[:n])
        normal[geom[:, 0] == self.gb] *= -1  # MuJoCo's normal points from geom[0] to geom[1]
        order = np.argsort(dist, kind="stable")
        return dist[order], normal[order], pos[order]

    def world_triangles(self, g):
        """World-frame triangles (T, 3, 3) of a mesh geom."""
        i = int(self.m.geom_dataid[g])
        va, vn = self.m.mesh_vertadr[i], self.m.mesh_vertnum[i]
        fa, fn = self.m.mesh_faceadr[i], self.m.mesh_facenum[i]
        v = self.m.mesh_vert[va:va + vn] @ self.d.geom_xmat[g].reshape(3, 3).T + self.d.geom_xpos[g]
        return v[self.m.mesh_face[fa:fa + fn]]


def kcbp_shape(pm, g):
    """The geom as kcbp sees it: a kcbp.Mesh from MuJoCo's (recentred) vertices, or a kcbp.Primitive."""
    from . import _ext
    from .mjcf import TYPE_NAMES
    t = TYPE_NAMES[int(pm.m.geom_type[g])]
    if t in ("plane", "hfield", "sdf"):  # not kcbp.collide's shapes
        return None
    if t != "mesh":
        return _ext.Primitive(t, pm.m.geom_size[g].tolist())
    i = int(pm.m.geom_dataid[g])
    va, vn = pm.m.mesh_vertadr[i], pm.m.mesh_vertnum[i]
    fa, fn = pm.m.mesh_faceadr[i], pm.m.mesh_facenum[i]
    return _ext.Mesh(np.ascontiguousarray(pm.m.mesh_vert[va:va + vn], dtype=float), pm.m.mesh_face[fa:fa + fn])


def geom_pose(pm, g):
    return pm.d.geom_xpos[g].copy(), pm.d.geom_xmat[g].reshape(3, 3).copy()


def random_quat(rng):
    q = rng.normal(size=4)
    return q / np.linalg.norm(q)


def random_direction(rng):
    u = rng.normal(size=3)
    return u / np.linalg.norm(u)


def touching_center(ref, u, quat, iters=22):
    """B's centre along direction u from A's centre where `ref` (a PairModel) says the two just
    touch, by bisection on the sign of MuJoCo's distance; None when they touch at every offset
    checked (B cannot get out) or never."""
    ca = ref.center_a
    reach = ref.m.geom_rbound[ref.ga] + ref.m.geom_rbound[ref.gb]
    if ref.a_is_plane:  # rbound 0 (infinite plane): B alone sets the scale
        reach = 2 * ref.m.geom_rbound[ref.gb]
    lo, hi = 0.0, 1.05 * reach
    ref.place(ca + u * hi, quat)
    if ref.touching():
        return None
    for _ in range(iters):
        mid = 0.5 * (lo + hi)
        ref.place(ca + u * mid, quat)
        if not ref.touching():
            hi = mid
        else:
            lo = mid
    return ca + u * hi


def angle_deg(n1, n2):
    return float(np.degrees(np.arccos(np.clip(np.dot(n1, n2), -1.0, 1.0))))
