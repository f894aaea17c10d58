"""python -m kcbp.report --build build --out out: the demo report (out/report.md + PNGs).

Runs the bundled scenes with and without kcbp, the contact harness suites, tightness and build
benchmarks, renders one frame per scene, and prints the summary table."""
import argparse
import os
import sys
import time

os.environ.setdefault("MUJOCO_GL", "egl")  # headless; osmesa works too (read before mujoco is imported)

import numpy as np  # noqa: E402

from . import plugin  # noqa: E402
from ._paths_runtime import models_dir  # noqa: E402

MESHES = ["bowl.stl", "cup.stl", "mug.stl", "factory_round_peg_8mm.obj", "factory_round_hole_8mm.obj", "factory_nut_m16.obj"]
KS = [6, 14, 18, 26, 44, 64]
KDOP_KS = [6, 14, 18, 26]


class Progress:
    """One line on the terminal, rewritten as the work goes."""

    def __init__(self, total):
        self.total, self.done, self.t0 = total, 0, time.perf_counter()

    def __call__(self, what):
        self.done += 1
        sys.stderr.write(f"\rreport: [{self.done}/{self.total}] {time.perf_counter() - self.t0:6.1f}s {what[:60]:<60}")
        sys.stderr.flush()

    def end(self):
        sys.stderr.write("\n")


def tightness_rows(progress):
    import kcbp
    rows = []
    for name in MESHES:
        progress(f"tightness {name}")
        v, _ = kcbp.read_mesh(os.path.join(models_dir(), "meshes", name))
        hull = kcbp.exact_hull(v)[2]
        rows.append({"mesh": name, "kcbp": {k: hull / kcbp.build(v, k=k).volume for k in KS},
                     "kdop": {k: hull / kcbp.build_kdop(v, k=k).volume for k in KDOP_KS}})
    return rows


def build_speed_rows(progress):
    import kcbp
    rows = []
    rng = np.random.default_rng(0)
    for n in (10_000, 100_000, 1_000_000):
        progress(f"build speed {n} points")
        pts = rng.normal(size=(n, 3))
        t0 = time.perf_counter()
        kcbp.build(pts, k=26)
        t_k = time.perf_counter() - t0
        t0 = time.perf_counter()
        kcbp.exact_hull(pts)
        t_h = time.perf_counter() - t0
        rows.append({"points": n, "kcbp_ms": 1e3 * t_k, "hull_ms": 1e3 * t_h})
    return rows


def scene_rows(scenes, steps, out, progress):
    import mujoco
    from . import mjcf, scene
    rows = []
    for name in scenes:
        path = os.path.join(models_dir(), "scenes", name)
        progress(f"simulate {name}")
        uses_kcbp = "kcbp.collision" in open(path).read()
        row = {"scene": name}
        methods = [("kcbp", True), ("mujoco", False)] if uses_kcbp else [("decomposition", False)]
        for method, with_plugin in methods:
            m, t, states = scene.simulate(path, steps, with_plugin)
            d = mujoco.MjData(m)
            d.qpos[:] = states[-1]
            mujoco.mj_forward(m, d)
            row[method] = 1e6 * t
            free = [b for b in range(m.nbody) if m.body_jntnum[b] and m.jnt_type[m.body_jntadr[b]] == 0]
            row[f"{method}_z"] = float(d.xpos[free[0], 2]) if free else float("nan")
            if method in ("kcbp", "decomposition"):
                row["image"] = render(m, d, os.path.join(out, f"scene_{name[:-4]}.png"))
        rows.append(row)
    return rows


def render(m, d, png):
    import mujoco
    try:
        with mujoco.Renderer(m, 240, 320) as r:
            cam = mujoco.MjvCamera()
            mujoco.mjv_defaultFreeCamera(m, cam)
            cam.distance *= 0.6
            cam.elevation = -30
            r.update_scene(d, cam)
            import matplotlib.pyplot as plt
            plt.imsave(png, r.render())
        return os.path.basename(png)
    except Exception as e:  # no GL here: the report says so instead of failing
        return f"(no image: {e})"


def plots(tight, speed, scenes_, suite_rows, out):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    fig, ax = plt.subplots(figsize=(6, 4))
    for i, r in enumerate(tight):
        c = f"C{i}"
        ax.plot(KS, [r["kcbp"][k] for k in KS], "-o", color=c, label=r["mesh"])
        ax.plot(KDOP_KS, [r["kdop"][k] for k in KDOP_KS], "--x", color=c)
    ax.set(xlabel="k", ylabel="tau = V(hull) / V(polytope)", title="k-CBP (solid) vs k-DOP (dashed)")
    ax.legend(fontsize=6)
    fig.tight_layout(); fig.savefig(os.path.join(out, "tau_vs_k.png"), dpi=120); plt.close(fig)

    fig, ax = plt.subplots(figsize=(5, 4))
    n = [r["points"] for r in speed]
    ax.loglog(n, [r["kcbp_ms"] for r in speed], "-o", label="kcbp.build k=26")
    ax.loglog(n, [r["hull_ms"] for r in speed], "-s", label="exact hull (CGAL)")
    ax.set(xlabel="points", ylabel="ms", title="build time"); ax.legend()
    fig.tight_layout(); fig.savefig(os.path.join(out, "build_time.png"), dpi=120); plt.close(fig)

    fig, ax = plt.subplots(figsize=(7, 4))
    labels = [r["scene"][:-4] for r in scenes_]
    x = np.arange(len(labels))
    for j, method in enumerate(("kcbp", "mujoco", "decomposition")):
        ax.bar(x + 0.27 * (j - 1), [r.get(method, 0) for r in scenes_], 0.27, label=method)
    ax.set_xticks(x, labels, rotation=30, ha="right", fontsize=7)
    ax.set(ylabel="us per step", yscale="log", title="step time per scene"); ax.legend()
    fig.tight_layout(); fig.savefig(os.path.join(out, "step_time.png"), dpi=120); plt.close(fig)

    fig, ax = plt.subplots(figsize=(6, 4))
    bins = np.logspace(-10, -1, 40)
    for s in suite_rows:
        rec = s["records"]
        both = (rec["n_ref"] > 0) & (rec["n_kcbp"] > 0)
        err = np.abs(rec["d_ref"] - rec["d_kcbp"])[both]
        if len(err):
            ax.hist(np.maximum(err, 1e-10), bins=bins, histtype="step", label=s["pair"])
    ax.set(xscale="log", xlabel="|depth kcbp - depth MuJoCo| (m)", ylabel="poses", title="depth error, convex and primitive pairs")
    ax.legend(fontsize=6)
    fig.tight_layout(); fig.savefig(os.path.join(out, "depth_error.png"), dpi=120); plt.close(fig)


def main(argv=None):
    ap = argparse.ArgumentParser(prog="python -m kcbp.report")
    ap.add_argument("--build", default="build", help="the CMake build folder holding lib/libkcbp_collision.so")
    ap.add_argument("--out", default="out")
    ap.add_argument("--poses", type=int, default=1000, help="poses per convex/primitive pair (concave and scene pairs: a third)")
    ap.add_argument("--steps", type=int, default=500)
    args = ap.parse_args(argv)
    os.makedirs(args.out, exist_ok=True)
    if not os.environ.get("KCBP_PLUGIN"):
        os.environ["KCBP_PLUGIN"] = os.path.abspath(os.path.join(args.build, "lib", plugin.LIBRARY))
    plugin.load_plugin()
    from . import compare, scene, suites
    scenes = sorted(f for f in os.listdir(os.path.join(models_dir(), "scenes")) if f.endswith(".xml"))
    kcbp_scenes = [s for s in scenes if "kcbp.collision" in open(os.path.join(models_dir(), "scenes", s)).read()]
    suite_cases = {k: f() for k, f in suites.SUITES.items()}
    progress = Progress(len(MESHES) + 3 + len(scenes) + sum(len(c) for c in suite_cases.values()) + len(kcbp_scenes))

    tight = tightness_rows(progress)
    speed = build_speed_rows(progress)
    scenes_ = scene_rows(scenes, args.steps, args.out, progress)
    suite_rows = {}
    for k, cases in suite_cases.items():
        suite_rows[k] = compare.run_cases(cases, args.poses if k != "concave" else max(args.poses // 3, 50), 0, progress)
    scene_pairs = []
    for s in kcbp_scenes:
        cases = scene.scene_cases(os.path.join(models_dir(), "scenes", s))
        rows = compare.run_cases(cases, max(args.poses // 3, 50), 0, None)
        for r in rows:
            r["pair"] = f"{s[:-4]}: {r['pair']}"
        scene_pairs += rows
        progress(f"pairs of {s}")
    progress.end()
    plots(tight, speed, scenes_, suite_rows["convex"] + suite_rows["primitives"], args.out)
    text = write_markdown(args.out, tight, speed, scenes_, suite_rows, scene_pairs, compare)
    print(summary(scenes_, suite_rows))
    print(f"report: {os.path.join(args.out, 'report.md')}")
    return 0 if text else 1


def summary(scenes_, suite_rows):
    lines = ["| check | result |", "|---|---|"]
    for k in ("convex", "primitives"):
        for s in suite_rows[k]:
            lines.append(f"| {k}: {s['pair']} ({s['poses']} poses) | agree {s['agree']:.1%} (target >= 99%) |")
    for s in suite_rows["concave"]:
        lines.append(f"| concave: {s['pair']} | MuJoCo hull wrong {s['hull_wrong']:.1%}, kcbp wrong {s['kcbp_wrong']:.1%} |")
    for r in scenes_:
        if "kcbp" in r:
            lines.append(f"| step {r['scene']} (mean from release) | kcbp {r['kcbp']:.1f} us, MuJoCo {r['mujoco']:.1f} us (x{r['kcbp'] / r['mujoco']:.1f}); "
                         f"free body z {r['kcbp_z']:.3f} vs {r['mujoco_z']:.3f} |")
        else:
            lines.append(f"| step {r['scene']} | convex decomposition {r['decomposition']:.1f} us; z {r['decomposition_z']:.3f} |")
    return "\n".join(lines)


def write_markdown(out, tight, speed, scenes_, suite_rows, scene_pairs, compare):
    md = ["# kcbp demo report", "", "Made by `make demo` (`python -m kcbp.report`). Times are from this machine; compare ratios.", "",
          "## Summary", "", summary(scenes_, suite_rows), "",
          "## Tightness: tau = V(hull) / V(polytope) (1 is the hull)", "", "![tau vs k](tau_vs_k.png)", "",
          "| mesh | " + " | ".join(f"k-CBP {k}" for k in KS) + " | " + " | ".join(f"{k}-DOP" for k in KDOP_KS) + " |",
          "|---|" + "---|" * (len(KS) + len(KDOP_KS))]
    for r in tight:
        md.append(f"| {r['mesh']} | " + " | ".join(f"{r['kcbp'][k]:.3f}" for k in KS) + " | " +
                  " | ".join(f"{r['kdop'][k]:.3f}" for k in KDOP_KS) + " |")
    md += ["", "## Build time against the exact hull (Gaussian points)", "", "![build time](build_time.png)", "",
           "| points | kcbp.build k=26 (ms) | CGAL exact hull (ms) | ratio |", "|---|---|---|---|"]
    md += [f"| {r['points']} | {r['kcbp_ms']:.1f} | {r['hull_ms']:.1f} | {r['hull_ms'] / r['kcbp_ms']:.1f}x |" for r in speed]
    md += ["", "## Scenes: step time and where the free body ends", "",
           "Mean step time over the whole run from release, falls and landings included (kcbp_bench_scenes times "
           "the settled steps only).", "", "![step time](step_time.png)", "",
           "| scene | kcbp us/step | MuJoCo hull us/step | decomposition us/step | z kcbp | z MuJoCo | frame |", "|---|---|---|---|---|---|---|"]
    for r in scenes_:
        img = r.get("image", "")
        img = f"![{r['scene']}]({img})" if img.endswith(".png") else img
        f = lambda k: f"{r[k]:.1f}" if k in r else "-"
        z = lambda k: f"{r[k]:.3f}" if k in r else "-"
        md.append(f"| {r['scene']} | {f('kcbp')} | {f('mujoco')} | {f('decomposition')} | {z('kcbp_z')} | "
                  f"{z('mujoco_z') if 'mujoco_z' in r else z('decomposition_z')} | {img} |")
    titles = {"convex": "Convex meshes: kcbp vs MuJoCo's hull collision (exact for convex shapes)",
              "primitives": "Tessellated primitives under kcbp vs MuJoCo's primitive colliders",
              "concave": "Concave meshes: kcbp and MuJoCo's hull answer vs the geometric answer (brute force)"}
    for k, rows in suite_rows.items():
        md += ["", f"## {titles[k]}", "", compare.format_table(rows)]
    md += ["", "Agreement: both see nothing; or depths within 1e-4 of the smaller object's size (plus the tessellation "
           "error) and normals within 2 degrees (plus the tessellation's angle); a graze within the depth tolerance "
           "counts either way. `agree_core` is kcbp.collide called directly, without the plugin.",
           "", "![depth error](depth_error.png)", "", "## Every kcbp pair of the bundled scenes", "",
           compare.format_table(scene_pairs), ""]
    text = "\n".join(md)
    with open(os.path.join(out, "report.md"), "w") as fh:
        fh.write(text)
    return text


if __name__ == "__main__":
    sys.exit(main())
