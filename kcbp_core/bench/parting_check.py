"""How well the deepest contact's depth and normal part the meshes, on kcbp_bench_collide's resting poses.

Usage: .venv/bin/python kcbp_core/bench/parting_check.py OUT_DIR [--save FILE] [--against FILE]

For each case OUT_DIR holds (<case>_{a,b}.obj, <case>_shallow_poses.txt), the installed kcbp
module's deepest contact (normal n from A to B, depth d) at every pose, and by bisection on boolean
queries the translation t along n that parts the meshes. A depth is right when d == t, a normal
good when its t is small (the least over all directions is the penetration depth). Prints per
case the median and largest |d - t| / t. --save writes the answers (to compare another build
later); --against FILE compares with answers saved from another build: at the poses where the two
differ, how often each one's t is the least and both builds' gaps there.
"""
import argparse
import glob
import json
import os

import numpy as np

import kcbp


def load_case(out, name):
    va, fa = kcbp.read_mesh(f"{out}/{name}_a.obj")
    vb, fb = kcbp.read_mesh(f"{out}/{name}_b.obj")
    poses = np.loadtxt(f"{out}/{name}_shallow_poses.txt", ndmin=2)  # translation, quaternion w x y z
    return kcbp.Mesh(va, fa, k=26), kcbp.Mesh(vb, fb, k=26), poses


def deepest(a, b, p):
    """[depth, nx, ny, nz] of the deepest contact at pose p, or None where there is none."""
    c = kcbp.collide(a, None, b, (p[:3], p[3:]), max_contacts=4)
    if len(c.dist) == 0:
        return None
    i = int(np.argmin(c.dist))
    return [float(-c.dist[i])] + c.normal[i].tolist()


def parting_translation(a, b, p, n, guess):
    """The least t with B moved by t n clear of A (bisection to 1e-12 of the bracket; 2x steps out)."""
    rotation = kcbp.pose((p[:3], p[3:]))[0]

    def hits(t):
        return kcbp.collide(a, None, b, (p[:3] + t * n, rotation), boolean_only=True).intersect

    lo, hi = 0.0, max(guess, 1e-12)
    while hits(hi):
        lo, hi = hi, 2 * hi
    for _ in range(40):
        mid = 0.5 * (lo + hi)
        lo, hi = (mid, hi) if hits(mid) else (lo, mid)
    return hi


def gap(answer, t):
    return abs(answer[0] - t) / t


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("out_dir")
    ap.add_argument("--save", help="write this build's answers to FILE (JSON)")
    ap.add_argument("--against", help="answers saved by another build with --save")
    args = ap.parse_args(argv)
    names = sorted(os.path.basename(f)[:-len("_shallow_poses.txt")] for f in glob.glob(f"{args.out_dir}/*_shallow_poses.txt"))
    if not names:
        raise SystemExit(f"parting_check: no *_shallow_poses.txt in {args.out_dir} (run kcbp_bench_collide {args.out_dir} first)")
    other = json.load(open(args.against)) if args.against else {}
    saved = {}
    for name in names:
        a, b, poses = load_case(args.out_dir, name)
        answers = [deepest(a, b, p) for p in poses]
        saved[name] = answers
        gaps = [gap(x, parting_translation(a, b, p, np.array(x[1:]), x[0])) for x, p in zip(answers, poses) if x]
        line = f"{name}: {len(poses)} poses, {len(gaps)} with contacts; |d - t| / t median {np.median(gaps):.3f}, max {np.max(gaps):.3f}"
        if name in other:
            least, gaps_new, gaps_old, differ = [0, 0], [], [], 0
            for x, y, p in zip(answers, other[name], poses):
                if not x or not y or np.allclose(x, y, rtol=0, atol=1e-12):
                    continue
                differ += 1
                tx = parting_translation(a, b, p, np.array(x[1:]), x[0])
                ty = parting_translation(a, b, p, np.array(y[1:]), y[0])
                least[0] += tx <= ty * (1 + 1e-4)
                least[1] += ty <= tx * (1 + 1e-4)
                gaps_new.append(gap(x, tx)), gaps_old.append(gap(y, ty))
            if differ:
                line += (f"; {differ} differ from --against: least t this build {least[0]}, other {least[1]}; |d - t| / t there "
                         f"median {np.median(gaps_new):.3f} vs {np.median(gaps_old):.3f}, max {np.max(gaps_new):.3f} vs {np.max(gaps_old):.3f}")
            else:
                line += "; the same answers as --against"
        print(line, flush=True)
    if args.save:
        with open(args.save, "w") as f:
            json.dump(saved, f)


if __name__ == "__main__":
    main()
