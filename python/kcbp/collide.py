"""kcbp.collide and the pose formats it accepts."""
import numpy as np

from . import _ext


def _quat_to_mat(q):
    """MuJoCo's convention: q = (w, x, y, z), normalised here (MuJoCo normalises too)."""
    n = np.linalg.norm(q)
    if not np.isfinite(n) or n == 0:
        raise ValueError(f"pose: quaternion must be finite and non-zero, got {q.tolist()}")
    w, x, y, z = q / n
    return np.array([[1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)],
                     [2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)],
                     [2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)]])


def pose(p):
    """(rotation (3, 3), translation (3,)) from any accepted pose:
    None (identity), a (4, 4) homogeneous matrix, or a pair (translation (3,), rotation) where the
    rotation is a (3, 3) matrix or a (4,) quaternion w, x, y, z (MuJoCo's order)."""
    if p is None:
        return np.eye(3), np.zeros(3)
    if isinstance(p, np.ndarray) and p.shape == (4, 4):
        m = np.asarray(p, dtype=np.float64)
        if not np.allclose(m[3], [0, 0, 0, 1]):
            raise ValueError(f"pose: the last row of a 4x4 pose must be 0 0 0 1, got {m[3].tolist()}")
        return np.ascontiguousarray(m[:3, :3]), np.ascontiguousarray(m[:3, 3])
    if isinstance(p, (tuple, list)) and len(p) == 2:
        t = np.ascontiguousarray(p[0], dtype=np.float64)
        r = np.asarray(p[1], dtype=np.float64)
        if t.shape != (3,):
            raise ValueError(f"pose: translation must have shape (3,), got {t.shape}")
        if r.shape == (4,):
            r = _quat_to_mat(r)
        elif r.shape != (3, 3):
            raise ValueError(f"pose: rotation must be a (3, 3) matrix or a (4,) quaternion, got shape {r.shape}")
        return np.ascontiguousarray(r), t
    raise TypeError("pose must be None, a (4, 4) array, or (translation, rotation matrix or wxyz quaternion); "
                    f"got {type(p).__name__}")


def collide(mesh_a, pose_a, b, pose_b, margin=0.0, max_contacts=4, pairs=False, boolean_only=False, cache=None, memory=None,
            persist=0.0, track=0.0):
    """Contacts between kcbp.Mesh `mesh_a` and `b` (a kcbp.Mesh or kcbp.Primitive) at the given poses.

    Returns kcbp.Contacts: pos (n, 3), normal (n, 3) from A to B, dist (n,) (negative when
    penetrating, at most `margin`), tri_a / tri_b (n,), vert_a / vert_b (n,: the vertex inside the
    other mesh whose depth a contact measured, else -1), intersect, stats; deepest first, at most
    max_contacts. The GIL is released during the query.

    cache: a kcbp.Cache kept with this pair of shapes while they move along a trajectory (temporal
    coherence, as the plugin does per pair): the same answers, faster at rest or apart. While
    tracking (below) answers a pair of meshes, its cache also certifies the triangle pairs that stay
    intersecting and skips their exact tests (stats["certified"] counts them).

    memory: a kcbp.ContactMemory kept with this pair along a trajectory (as the plugin does per
    pair): a resting contact keeps its contact set from query to query instead of re-choosing it,
    and between two meshes its inside vertices and its normals too (hysteresis); the answers then
    depend on the memory as well as the pose.

    persist: with a memory, a pair that has moved slowly and less than this fraction of the smaller
    shape's size since its (two or more) remembered contacts were found gets them carried to the
    new pose instead of a query (stats["from_memory"]); the plugin's default is 3e-5, 0 is off.

    track: with a memory, between two meshes: while their intersecting triangle pairs are those of
    the query that last generated the contacts and the pair has moved less than this fraction of
    the smaller shape's size since, the remembered contact vertices are measured again instead of
    contacts generated afresh (stats["tracked"]); the plugin's default is 2e-4, 0 is off."""
    if cache is not None and not isinstance(cache, _ext.Cache):
        raise TypeError(f"collide: cache must be a kcbp.Cache or None, got {type(cache).__name__}")
    if memory is not None and not isinstance(memory, _ext.ContactMemory):
        raise TypeError(f"collide: memory must be a kcbp.ContactMemory or None, got {type(memory).__name__}")
    ra, ta = pose(pose_a)
    rb, tb = pose(pose_b)
    return _ext._collide(mesh_a, ra, ta, b, rb, tb, _number("margin", margin, float), _number("max_contacts", max_contacts, int),
                         bool(pairs), bool(boolean_only), cache, memory, _number("persist", persist, float),
                         _number("track", track, float))


def collide_plane(mesh_a, pose_a, pose_plane, margin=0.0, max_contacts=4, memory=None, persist=0.0):
    """Contacts between kcbp.Mesh `mesh_a` and a plane: z = 0 of `pose_plane`'s frame, solid below,
    unbounded, as MuJoCo's plane geom. Its vertices within the margin are the candidates (midway to
    the plane, normal from the mesh into the plane, minus the plane's z axis), reduced to
    max_contacts; memory and persist as for kcbp.collide."""
    if memory is not None and not isinstance(memory, _ext.ContactMemory):
        raise TypeError(f"collide_plane: memory must be a kcbp.ContactMemory or None, got {type(memory).__name__}")
    ra, ta = pose(pose_a)
    rp, tp = pose(pose_plane)
    return _ext._collide_plane(mesh_a, ra, ta, rp, tp, _number("margin", margin, float),
                               _number("max_contacts", max_contacts, int), memory, _number("persist", persist, float))


def _number(name, value, kind):
    """float(value) or int(value); anything that is not a number is a ValueError naming the argument."""
    if isinstance(value, (str, bytes)) or (kind is int and isinstance(value, float) and not value.is_integer()):
        raise ValueError(f"collide: {name} must be {'an integer' if kind is int else 'a number'}, got {value!r}")
    try:
        return kind(value)
    except (TypeError, ValueError, OverflowError):
        raise ValueError(f"collide: {name} must be {'an integer' if kind is int else 'a number'}, got {value!r}") from None
