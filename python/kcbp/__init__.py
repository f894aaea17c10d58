"""kcbp: k-CBP bounding polyhedra, k-CBP BVH collision queries, and the MuJoCo plugin loader.

    import kcbp, numpy as np
    p = kcbp.build(points, k=26)             # Polytope: normals, offsets, vertices, faces, tightness
    mesh = kcbp.Mesh(vertices, faces, k=26)  # the BVH of k-CBPs
    c = kcbp.collide(mesh, pose_a, mesh, pose_b, margin=0.0, max_contacts=4)
    cache = kcbp.Cache()                     # one per pair along a trajectory: same answers, faster
    c = kcbp.collide(mesh, pose_a, mesh, pose_b, cache=cache)
    memory = kcbp.ContactMemory()            # one per pair: a resting contact keeps its contact set
    c = kcbp.collide(mesh, pose_a, mesh, pose_b, cache=cache, memory=memory)
    kcbp.load_plugin()                       # registers kcbp.collision with mujoco, once
    kcbp.clear_build_cache()                 # the plugin's mesh BVHs kept for later compiles

Arrays: points/vertices (N, 3) float64 (other float dtypes convert), faces (T, 3) integers. A wrong
shape raises TypeError, a bad value (NaN, an index out of range, a bad option) ValueError.
"""
from ._ext import (Cache, ContactMemory, Contacts, Mesh, Polytope, Primitive, backends, build, build_equal_area,
                   build_kdop, exact_hull, read_mesh)
from .collide import collide, collide_plane, pose
from .plugin import PluginNotBuiltError, clear_build_cache, load_plugin, plugin_path, set_build_cache_capacity

__all__ = ["Cache", "ContactMemory", "Contacts", "Mesh", "Polytope", "Primitive", "backends", "build", "build_equal_area", "build_kdop",
           "exact_hull", "read_mesh", "collide", "collide_plane", "pose", "load_plugin", "plugin_path", "PluginNotBuiltError",
           "clear_build_cache", "set_build_cache_capacity"]
