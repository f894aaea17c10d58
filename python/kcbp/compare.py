"""python -m kcbp.compare MODEL.xml | --suite convex|primitives|concave

Poses every kcbp geom pair of MODEL.xml (or of a built-in suite) with and without the plugin and
reports, per pair: agreement with MuJoCo's own answer, contact counts, depth, normal-angle and
position differences, collision times; for concave meshes how often MuJoCo's hull answer and
kcbp's disagree with the geometric answer. For a model it also simulates the scene both ways
(step times, contacts in the same states)."""
import argparse
import json
import sys

import numpy as np

from . import agreement, plugin
from .suites import SUITES

COLUMNS = [("pair", "{}"), ("poses", "{}"), ("agree", "{:.1%}"), ("agree_core", "{:.1%}"), ("contacts ref/kcbp", "{}"),
           ("depth err med", "{:.2e}"), ("angle med", "{:.2f}"), ("hull wrong", "{}"), ("kcbp wrong", "{}"),
           ("us ref/kcbp", "{}")]


def run_cases(cases, poses, seed, progress=None, exact=False):
    rows = []
    for i, c in enumerate(cases):
        if progress:
            progress(f"[{i + 1}/{len(cases)}] {c.name}")
        ref_xml, kcbp_xml = c.xml()
        rec = agreement.run_posed(ref_xml, kcbp_xml, poses=poses, seed=seed + i, truth=c.truth, uniform_share=c.uniform_share,
                                  exact=exact)
        s = agreement.summarize(rec, c.extra_depth, c.extra_angle)
        if exact:
            s.update(agreement.exact_summary(rec))
        s["pair"] = c.name
        s["records"] = rec
        rows.append(s)
    return rows


def format_table(rows):
    def cell(s, key):
        if key == "contacts ref/kcbp":
            return f"{s['mean_contacts_ref']:.2f}/{s['mean_contacts_kcbp']:.2f}"
        if key == "us ref/kcbp":
            return f"{s['us_ref']:.1f}/{s['us_kcbp']:.1f}"
        if key in ("hull wrong", "kcbp wrong"):
            k = "hull_wrong" if key == "hull wrong" else "kcbp_wrong"
            return f"{s[k]:.1%}" if k in s else "-"
        key2 = {"depth err med": "depth_err_median", "angle med": "angle_median"}.get(key, key)
        v = s.get(key2)
        if v is None or (isinstance(v, float) and np.isnan(v)):
            return "-"
        return dict(COLUMNS)[key].format(v)
    head = "| " + " | ".join(k for k, _ in COLUMNS) + " |"
    sep = "|" + "---|" * len(COLUMNS)
    return "\n".join([head, sep] + ["| " + " | ".join(cell(s, k) for k, _ in COLUMNS) + " |" for s in rows])


def jsonable(rows):
    return [{k: (float(v) if isinstance(v, (np.floating, float)) else v) for k, v in r.items() if k != "records"} for r in rows]


def main(argv=None):
    ap = argparse.ArgumentParser(prog="python -m kcbp.compare", description=__doc__.split("\n\n")[1])
    ap.add_argument("model", nargs="?", help="an MJCF scene that uses kcbp.collision")
    ap.add_argument("--suite", choices=sorted(SUITES), help="a built-in comparison instead of a model")
    ap.add_argument("--poses", type=int, default=1000, help="random poses per pair (default 1000)")
    ap.add_argument("--steps", type=int, default=500, help="simulation steps per run for a model (default 500; 0: none)")
    ap.add_argument("--seed", type=int, default=0)
    ap.add_argument("--json", help="also write the summaries as JSON here")
    ap.add_argument("--exact", action="store_true",
                    help="convex meshes only: also count the poses where MuJoCo's and kcbp's deepest contact match the "
                         "exact penetration (brute-force separating axes; slow on fine meshes)")
    args = ap.parse_args(argv)
    if (args.model is None) == (args.suite is None):
        ap.error("give a MODEL.xml or --suite, not both")
    plugin.load_plugin()
    progress = lambda msg: print(f"compare: {msg}", file=sys.stderr, flush=True)
    out = {}
    if args.suite:
        cases = SUITES[args.suite]()
    else:
        from . import scene
        cases = scene.scene_cases(args.model)
    rows = run_cases(cases, args.poses, args.seed, progress, exact=args.exact)
    print(format_table(rows))
    if args.exact:
        print(f"\nagainst the exact penetration (depth within {agreement.DEPTH_TOL:g} of the size, "
              f"normal within {agreement.ANGLE_TOL:g} degrees):")
        for s in rows:
            p = max(1, s["penetrating"])
            print(f"{s['pair']}: {s['penetrating']} penetrating poses; MuJoCo {s['ref_exact']} ({s['ref_exact'] / p:.0%}), "
                  f"kcbp core {s['core_exact']} ({s['core_exact'] / p:.0%})")
    out["pairs"] = jsonable(rows)
    if args.model and args.steps > 0:
        from . import scene
        _, t_k, states = scene.simulate(args.model, args.steps, True)
        _, t_m, _ = scene.simulate(args.model, args.steps, False)
        rep = scene.replay_contacts(args.model, states)
        nk, dk = rep["kcbp"]
        nm, dm = rep["mujoco"]
        print(f"\nsimulation, {args.steps} steps: {1e6 * t_k:.1f} us/step with kcbp, {1e6 * t_m:.1f} us/step MuJoCo's own "
              f"(x{t_k / t_m:.1f}); same {len(states)} states: mean contacts {nk.mean():.2f} (kcbp) vs {nm.mean():.2f} (MuJoCo), "
              f"deepest {dk.min():.2e} vs {dm.min():.2e}")
        out["simulation"] = {"steps": args.steps, "us_per_step_kcbp": 1e6 * t_k, "us_per_step_mujoco": 1e6 * t_m,
                             "states": len(states), "contacts_kcbp": float(nk.mean()), "contacts_mujoco": float(nm.mean())}
    if args.json:
        with open(args.json, "w") as f:
            json.dump(out, f, indent=1)
    return 0


if __name__ == "__main__":
    sys.exit(main())
