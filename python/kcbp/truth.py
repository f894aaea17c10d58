"""The geometric answer, by brute force in numpy, independent of kcbp and MuJoCo: do two shapes'
surfaces touch? Used where MuJoCo's hull answer cannot be the reference (concave meshes)."""
import numpy as np


def point_triangle_distance(p, v0, v1, v2):
    """Distance from point p (3,) to each triangle (T, 3 each): Ericson's closest-point regions."""
    ab, ac, ap = v1 - v0, v2 - v0, p - v0
    d1, d2 = np.einsum("ij,ij->i", ab, ap), np.einsum("ij,ij->i", ac, ap)
    bp = p - v1
    d3, d4 = np.einsum("ij,ij->i", ab, bp), np.einsum("ij,ij->i", ac, bp)
    cp = p - v2
    d5, d6 = np.einsum("ij,ij->i", ab, cp), np.einsum("ij,ij->i", ac, cp)
    va, vb, vc = d3 * d6 - d5 * d4, d5 * d2 - d1 * d6, d1 * d4 - d3 * d2
    with np.errstate(divide="ignore", invalid="ignore"):
        denom = va + vb + vc
        v, w = vb / denom, vc / denom
        closest = v0 + ab * v[:, None] + ac * w[:, None]  # interior
        # edges
        t_ab = d1 / (d1 - d3)
        t_ac = d2 / (d2 - d6)
        t_bc = (d4 - d3) / ((d4 - d3) + (d5 - d6))
    edge_ab = (vc <= 0) & (d1 >= 0) & (d3 <= 0)
    edge_ac = (vb <= 0) & (d2 >= 0) & (d6 <= 0)
    edge_bc = (va <= 0) & ((d4 - d3) >= 0) & ((d5 - d6) >= 0)
    closest = np.where(edge_bc[:, None], v1 + (v2 - v1) * t_bc[:, None], closest)
    closest = np.where(edge_ac[:, None], v0 + ac * t_ac[:, None], closest)
    closest = np.where(edge_ab[:, None], v0 + ab * t_ab[:, None], closest)
    closest = np.where(((d6 >= 0) & (d5 <= d6))[:, None], v2, closest)
    closest = np.where(((d3 >= 0) & (d4 <= d3))[:, None], v1, closest)
    closest = np.where(((d1 <= 0) & (d2 <= 0))[:, None], v0, closest)
    # degenerate (zero-area) triangles: nearest vertex
    bad = ~np.isfinite(closest).all(axis=1)
    if bad.any():
        cand = np.stack([v0[bad], v1[bad], v2[bad]], axis=1)
        closest[bad] = cand[np.arange(bad.sum()), np.argmin(np.linalg.norm(cand - p, axis=2), axis=1)]
    return np.linalg.norm(closest - p, axis=1)


def sphere_mesh_gap(center, radius, tris):
    """Signed gap between a sphere and a triangle surface (T, 3, 3): < 0 when the sphere cuts it."""
    d = point_triangle_distance(np.asarray(center, float), tris[:, 0], tris[:, 1], tris[:, 2])
    return float(d.min()) - radius


def _segments_hit_triangles(p0, p1, tris, chunk=200000):
    """Whether any segment (S, 3)-(S, 3) crosses any triangle (T, 3, 3) (Moller-Trumbore)."""
    if len(p0) == 0 or len(tris) == 0:
        return False
    v0, e1, e2 = tris[:, 0], tris[:, 1] - tris[:, 0], tris[:, 2] - tris[:, 0]
    step = max(1, chunk // len(tris))
    for s in range(0, len(p0), step):
        o = p0[s:s + step, None, :]
        d = (p1 - p0)[s:s + step, None, :]
        h = np.cross(d, e2[None])
        a = np.einsum("ijk,jk->ij", h, e1)
        with np.errstate(divide="ignore", invalid="ignore"):
            f = 1.0 / a
            sv = o - v0[None]
            u = f * np.einsum("ijk,ijk->ij", sv, h)
            q = np.cross(sv, e1[None])
            v = f * np.einsum("ijk,ijk->ij", d, q)
            t = f * np.einsum("jk,ijk->ij", e2, q)
            hit = (np.abs(a) > 1e-300) & (u >= 0) & (v >= 0) & (u + v <= 1) & (t >= 0) & (t <= 1)
        if hit.any():
            return True
    return False


def _near(tris, lo, hi):
    """Triangles whose bounding box overlaps [lo, hi]."""
    tmin, tmax = tris.min(axis=1), tris.max(axis=1)
    return tris[np.all((tmax >= lo) & (tmin <= hi), axis=1)]


def _edges(tris):
    return np.concatenate([tris[:, 0], tris[:, 1], tris[:, 2]]), np.concatenate([tris[:, 1], tris[:, 2], tris[:, 0]])


def meshes_touch(tris_a, tris_b):
    """Whether two triangle surfaces (world frame, (T, 3, 3)) intersect: two triangles meet iff an
    edge of one crosses the other, so edges of each against the triangles of the other suffice."""
    lo = np.maximum(tris_a.min(axis=(0, 1)), tris_b.min(axis=(0, 1)))
    hi = np.minimum(tris_a.max(axis=(0, 1)), tris_b.max(axis=(0, 1)))
    if np.any(lo > hi):
        return False
    a, b = _near(tris_a, lo, hi), _near(tris_b, lo, hi)
    return _segments_hit_triangles(*_edges(a), b) or _segments_hit_triangles(*_edges(b), a)


def plane_mesh_gap(plane_pos, plane_mat, tris):
    """Lowest height of the surface above a plane (MuJoCo's plane: z = 0 in its frame, infinite)."""
    z = (tris.reshape(-1, 3) - plane_pos) @ plane_mat[:, 2]
    return float(z.min())


def convex_penetration(tris_a, tris_b):
    """The exact penetration of two convex polytopes given as triangles (T, 3, 3) in one frame:
    (depth, unit axis from A to B), the least overlap over every face normal of both and every
    cross product of an edge of each (the separating axis theorem). Depth < 0: apart, by at least
    that much. For checking contacts on tessellated convex meshes, where MuJoCo's own convex answer
    is not exact (python/README.md)."""
    va, vb = tris_a.reshape(-1, 3), tris_b.reshape(-1, 3)

    def face_normals(t):
        n = np.cross(t[:, 1] - t[:, 0], t[:, 2] - t[:, 0])
        length = np.linalg.norm(n, axis=1)
        return n[length > 0] / length[length > 0, None]

    def edge_directions(t):
        e = np.concatenate([t[:, 1] - t[:, 0], t[:, 2] - t[:, 1], t[:, 0] - t[:, 2]])
        e = e[np.linalg.norm(e, axis=1) > 0]
        e /= np.linalg.norm(e, axis=1)[:, None]
        e *= np.where(e[:, :1] < 0, -1.0, 1.0)  # one sign per direction, so that duplicates merge
        return np.unique(np.round(e, 12), axis=0)

    ea, eb = edge_directions(tris_a), edge_directions(tris_b)
    cross = np.cross(ea[:, None, :], eb[None, :, :]).reshape(-1, 3)
    length = np.linalg.norm(cross, axis=1)
    cross = cross[length > 1e-9] / length[length > 1e-9, None]
    faces = np.concatenate([face_normals(tris_a), face_normals(tris_b)])
    # Both signs of every axis: the overlap along any direction bounds the penetration from above,
    # so extra axes cost nothing in exactness, and the answer does not depend on the winding.
    axes = np.concatenate([faces, -faces, cross, -cross])
    overlap = (va @ axes.T).max(axis=0) - (vb @ axes.T).min(axis=0)
    k = int(np.argmin(overlap))
    return float(overlap[k]), axes[k]
