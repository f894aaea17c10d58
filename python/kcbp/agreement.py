"""Posed comparison of one geom pair: kcbp (through the plugin) against a reference MuJoCo model
(the same shapes collided by MuJoCo itself, or exact primitives), optionally against the
geometric answer. One record per pose; summaries in summarize()."""
import numpy as np

from ._ext import Mesh, Primitive
from .collide import collide
from .posed import PairModel, angle_deg, geom_pose, kcbp_shape, random_direction, random_quat, touching_center
from .truth import convex_penetration

DEPTH_TOL = 1e-4    # of the object's size
ANGLE_TOL = 2.0     # degrees


def run_posed(ref_xml, kcbp_xml, poses=1000, seed=0, depth_range=(-0.01, 0.03), truth=None, uniform_share=0.0, exact=False):
    """Poses B against A: B's centre goes where the reference says they just touch along a random
    direction, then moves in by a depth drawn from depth_range (times the smaller size; negative:
    a gap). A share `uniform_share` of poses instead puts B anywhere within reach (for concave
    shapes, where the reference's touching point is the hull's). `truth(pair_model)` -> bool gives
    the geometric answer in the kcbp model's state. `exact` (two convex meshes): also the exact
    penetration (truth.convex_penetration) and both answers' normals' angles to its axis."""
    ref, kc = PairModel(ref_xml), PairModel(kcbp_xml)
    # kcbp's core called directly (kcbp.collide), beside the plugin: tells a plugin fault from a core one
    core_a, core_b = kcbp_shape(kc, kc.ga), kcbp_shape(kc, kc.gb)
    # kcbp.collide takes a mesh first: swap a primitive-mesh pair and flip its normals back
    swap = isinstance(core_a, Primitive) and isinstance(core_b, Mesh)
    core_ok = isinstance(core_a, (Mesh, Primitive)) and isinstance(core_b, (Mesh, Primitive)) and \
        (isinstance(core_a, Mesh) or isinstance(core_b, Mesh))
    size = min(ref.size_a if not ref.a_is_plane else np.inf, ref.size_b)
    rng = np.random.default_rng(seed)
    rows = []
    while len(rows) < poses:
        quat = random_quat(rng)
        u = np.array([0, 0, 1.0]) if ref.a_is_plane else random_direction(rng)
        if rng.random() < uniform_share:
            reach = ref.m.geom_rbound[ref.ga] + ref.m.geom_rbound[ref.gb]
            center = ref.center_a + u * reach * rng.random() ** (1 / 3)
        else:
            touch = touching_center(ref, u, quat)
            if touch is None:
                continue
            center = touch - u * size * rng.uniform(*depth_range)
        ref.place(center, quat)
        kc.place(center, quat)
        dr, nr, pr = ref.contacts()
        dk, nk, pk = kc.contacts()
        row = {"n_ref": len(dr), "n_kcbp": len(dk), "d_ref": dr[0] if len(dr) else np.nan,
               "d_kcbp": dk[0] if len(dk) else np.nan,
               "angle": angle_deg(nr[0], nk[0]) if len(dr) and len(dk) else np.nan,
               "pos": float(np.linalg.norm(pr[0] - pk[0])) if len(dr) and len(dk) else np.nan}
        if core_ok:
            if swap:
                c = collide(core_b, geom_pose(kc, kc.gb), core_a, geom_pose(kc, kc.ga), max_contacts=4)
            else:
                c = collide(core_a, geom_pose(kc, kc.ga), core_b, geom_pose(kc, kc.gb), max_contacts=4)
            n_c = -c.normal if swap else c.normal
            row.update(n_core=len(c), d_core=c.dist[0] if len(c) else np.nan,
                       angle_core=angle_deg(nr[0], n_c[0]) if len(dr) and len(c) else np.nan)
        if truth is not None:
            row["truth"] = bool(truth(kc))
        if exact:
            d_x, axis = convex_penetration(kc.world_triangles(kc.ga), kc.world_triangles(kc.gb))
            row.update(d_exact=d_x, angle_exact_ref=angle_deg(nr[0], axis) if len(dr) else np.nan,
                       angle_exact_core=angle_deg(n_c[0], axis) if core_ok and len(c) else np.nan)
        rows.append(row)
    out = {k: np.array([r[k] for r in rows]) for k in rows[0]}
    out["size"] = size
    out["ref_seconds"], out["kcbp_seconds"] = ref.collide_seconds, kc.collide_seconds
    return out


def core_view(rec):
    """The same records with kcbp's core (direct kcbp.collide) in place of the plugin."""
    out = dict(rec)
    out["n_kcbp"], out["d_kcbp"], out["angle"] = rec["n_core"], rec["d_core"], rec["angle_core"]
    out["pos"] = np.full(len(rec["n_ref"]), np.nan)
    return out


def agrees(rec, depth_tol, angle_tol):
    """Per pose: both see nothing; or one sees nothing and the other at most a graze (within the
    depth tolerance); or both see contact with depths within depth_tol and normals within angle_tol."""
    nr, nk = rec["n_ref"] > 0, rec["n_kcbp"] > 0
    graze_r = np.where(nr, rec["d_ref"] >= -depth_tol, True)
    graze_k = np.where(nk, rec["d_kcbp"] >= -depth_tol, True)
    both = nr & nk
    close = np.abs(np.nan_to_num(rec["d_ref"] - rec["d_kcbp"], nan=np.inf)) <= depth_tol
    aligned = np.nan_to_num(rec["angle"], nan=180.0) <= angle_tol
    # a graze may come with any normal: at a vertex-vertex touch the normal is not defined
    both_ok = close & (aligned | (graze_r & graze_k))
    return np.where(both, both_ok, np.where(nr | nk, graze_r & graze_k, True))


def exact_summary(rec, depth_tol=DEPTH_TOL, angle_tol=ANGLE_TOL):
    """Of the poses that penetrate by the exact answer (run_posed with exact), how many MuJoCo's
    (ref) and kcbp's core deepest contacts match it: depth within depth_tol of the size, normal
    within angle_tol degrees."""
    pen = rec["d_exact"] > 0
    tol = depth_tol * rec["size"]
    def ok(d, angle):
        return pen & (np.abs(-d - rec["d_exact"]) <= tol) & (angle <= angle_tol)  # NaN (no contact) fails both
    return {"penetrating": int(pen.sum()), "ref_exact": int(ok(rec["d_ref"], rec["angle_exact_ref"]).sum()),
            "core_exact": int(ok(rec["d_core"], rec["angle_exact_core"]).sum())}


def summarize(rec, extra_depth=0.0, extra_angle=0.0):
    depth_tol = DEPTH_TOL * rec["size"] + extra_depth
    ok = agrees(rec, depth_tol, ANGLE_TOL + extra_angle)
    both = (rec["n_ref"] > 0) & (rec["n_kcbp"] > 0)
    s = {"poses": len(ok), "agree": float(ok.mean()), "depth_tol": depth_tol, "angle_tol": ANGLE_TOL + extra_angle,
         "contact_share": float(both.mean()),
         "mean_contacts_ref": float(rec["n_ref"].mean()), "mean_contacts_kcbp": float(rec["n_kcbp"].mean()),
         "depth_err_median": float(np.median(np.abs(rec["d_ref"] - rec["d_kcbp"])[both])) if both.any() else np.nan,
         "depth_err_max": float(np.max(np.abs(rec["d_ref"] - rec["d_kcbp"])[both])) if both.any() else np.nan,
         "angle_median": float(np.median(rec["angle"][both])) if both.any() else np.nan,
         "pos_median": float(np.median(rec["pos"][both])) if both.any() else np.nan,
         "us_ref": 1e6 * rec["ref_seconds"] / len(ok), "us_kcbp": 1e6 * rec["kcbp_seconds"] / len(ok)}
    if "n_core" in rec and "core" not in rec:
        core = core_view(rec)
        core["core"] = True
        c = agrees(core, depth_tol, ANGLE_TOL + extra_angle)
        s["agree_core"] = float(c.mean())
    if "truth" in rec:
        t = rec["truth"]
        s["hull_wrong"] = float(((rec["n_ref"] > 0) != t).mean())
        s["kcbp_wrong"] = float(((rec["n_kcbp"] > 0) != t).mean())
        if "n_core" in rec:
            s["core_wrong"] = float(((rec["n_core"] > 0) != t).mean())
        s["hull_wrong_kcbp_right"] = float((((rec["n_ref"] > 0) != t) & ((rec["n_kcbp"] > 0) == t)).mean())
    return s
