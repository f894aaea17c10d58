"""Convex test meshes (exact hulls of point sets, so faces are outward and closed) and the
tessellation error of each against the primitive it approximates."""
import numpy as np

from . import _ext
from .mjcf import Shape


def hull_shape(points, name):
    v, f, _ = _ext.exact_hull(np.ascontiguousarray(points, dtype=float))
    return Shape("mesh", [0, 0, 0], v, f, name)


def box_mesh(half, name="box_mesh"):
    c = np.array([[x, y, z] for x in (-1, 1) for y in (-1, 1) for z in (-1, 1)], float)
    return hull_shape(c * np.asarray(half, float), name)


def sphere_mesh(r, n=1500, name="sphere_mesh"):
    """n points of a Fibonacci lattice on the sphere: nearly uniform faces."""
    i = np.arange(n) + 0.5
    z = 1 - 2 * i / n
    phi = np.pi * (1 + 5 ** 0.5) * i
    rho = np.sqrt(1 - z * z)
    return hull_shape(r * np.c_[rho * np.cos(phi), rho * np.sin(phi), z], name)


def cylinder_mesh(r, half_height, n=64, name="cylinder_mesh"):
    a = 2 * np.pi * np.arange(n) / n
    ring = np.c_[r * np.cos(a), r * np.sin(a), np.zeros(n)]
    return hull_shape(np.r_[ring + [0, 0, -half_height], ring + [0, 0, half_height]], name)


def inset(shape):
    """Largest gap between a convex mesh centred at the origin and its circumscribed primitive
    along a face normal: min over faces of the face plane's distance from the centre, from the
    largest vertex radius. An upper bound of the tessellation's depth error for spheres."""
    v, f = shape.vertices, shape.faces
    tri = v[f]
    n = np.cross(tri[:, 1] - tri[:, 0], tri[:, 2] - tri[:, 0])
    n /= np.linalg.norm(n, axis=1)[:, None]
    plane = np.einsum("ij,ij->i", n, tri[:, 0])
    return float(np.linalg.norm(v, axis=1).max() - plane.min())


def primitive(type, size, name=None):
    return Shape(type, size, name=name or type)
