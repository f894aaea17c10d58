"""FCL (python-fcl, OBBRSS) on the meshes and poses kcbp_bench_collide wrote, with ratios.

Benchmark-only dependency: .venv/bin/pip install python-fcl
Usage: .venv/bin/python kcbp_core/bench/fcl_compare.py OUT_DIR

Prints per case: FCL OBBRSS build (both meshes), first-hit boolean query, and the all-contacts
query (what kcbp's full query must find before reducing), medians over the same poses (and the
all-contacts query on the resting-contact poses), and
kcbp / FCL ratios from OUT_DIR/results.json (below 1: kcbp is faster). Python call overhead is
included in FCL's times (about 1-2 us a call), which favours kcbp slightly; it is reported.
"""
import json
import statistics
import sys
import time

import fcl
import numpy as np


def read_obj(path):
    verts, tris = [], []
    with open(path) as f:
        for line in f:
            p = line.split()
            if not p:
                continue
            if p[0] == "v":
                verts.append([float(x) for x in p[1:4]])
            elif p[0] == "f":
                idx = [int(x.split("/")[0]) - 1 for x in p[1:]]
                for i in range(1, len(idx) - 1):  # fan polygons
                    tris.append([idx[0], idx[i], idx[i + 1]])
    return np.array(verts, dtype=np.float64), np.array(tris, dtype=np.int64)


def build(verts, tris):
    m = fcl.BVHModel()  # OBBRSS is python-fcl's BVHModel default
    m.beginModel(len(verts), len(tris))
    m.addSubModel(verts, tris)
    m.endModel()
    return m


def quat_to_rot(w, x, y, z):
    return np.array([
        [1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)],
        [2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)],
        [2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)],
    ])


def main(out_dir):
    results = json.load(open(f"{out_dir}/results.json"))["cases"]
    by_case = {}
    for r in results:
        by_case.setdefault(r["case"], {})[r["k"]] = r
    overhead = []
    t = fcl.Transform()
    for _ in range(2000):
        t0 = time.perf_counter()
        t.setTranslation(np.zeros(3))
        overhead.append(time.perf_counter() - t0)
    print(f"python call overhead ~{statistics.median(overhead) * 1e6:.2f} us per fcl call (included in FCL times)")
    hdr = (f"{'case':16} {'k':>3} | {'FCL build ms':>12} {'kcbp':>8} {'ratio':>6} | {'FCL bool us':>11} {'kcbp':>8} {'ratio':>6} |"
           f" {'FCL all us':>10} {'contacts':>8} {'kcbp full4':>10} {'ratio':>6}")
    print(hdr)
    for case, ks in by_case.items():
        va, ta = read_obj(f"{out_dir}/{case}_a.obj")
        vb, tb = read_obj(f"{out_dir}/{case}_b.obj")
        builds = []
        for _ in range(3):
            t0 = time.perf_counter()
            ma, mb = build(va, ta), build(vb, tb)
            builds.append(time.perf_counter() - t0)
        build_ms = min(builds) * 1e3
        oa = fcl.CollisionObject(ma, fcl.Transform())
        poses = [list(map(float, l.split())) for l in open(f"{out_dir}/{case}_poses.txt") if l.strip()]
        objs = [fcl.CollisionObject(mb, fcl.Transform(quat_to_rot(*p[3:7]), np.array(p[0:3]))) for p in poses]
        req1 = fcl.CollisionRequest(num_max_contacts=1, enable_contact=False)
        reqall = fcl.CollisionRequest(num_max_contacts=1 << 30, enable_contact=True)
        tb_us, ta_us, ncont, hits = [], [], [], 0
        for ob in objs:
            res = fcl.CollisionResult()
            t0 = time.perf_counter()
            fcl.collide(oa, ob, req1, res)
            tb_us.append((time.perf_counter() - t0) * 1e6)
            hits += res.is_collision
            res = fcl.CollisionResult()
            t0 = time.perf_counter()
            fcl.collide(oa, ob, reqall, res)
            ta_us.append((time.perf_counter() - t0) * 1e6)
            ncont.append(len(res.contacts))
        fb, fa = statistics.median(tb_us), statistics.median(ta_us)
        # Resting contact (shallow poses, as a simulation asks): all contacts.
        shallow = [list(map(float, l.split())) for l in open(f"{out_dir}/{case}_shallow_poses.txt") if l.strip()]
        sa_us = []
        for p in shallow:
            ob = fcl.CollisionObject(mb, fcl.Transform(quat_to_rot(*p[3:7]), np.array(p[0:3])))
            res = fcl.CollisionResult()
            t0 = time.perf_counter()
            fcl.collide(oa, ob, reqall, res)
            sa_us.append((time.perf_counter() - t0) * 1e6)
        fs = statistics.median(sa_us) if sa_us else float("nan")
        for k, r in sorted(ks.items()):
            print(f"{case:16} {k:3} | {build_ms:12.2f} {r['build_ms']:8.2f} {r['build_ms'] / build_ms:6.2f} |"
                  f" {fb:11.2f} {r['bool_us']:8.2f} {r['bool_us'] / fb:6.2f} |"
                  f" {fa:10.1f} {statistics.median(ncont):8.0f} {r['full4_us']:10.1f} {r['full4_us'] / fa:6.2f}")
        print(f"{'':16}     FCL agrees on intersection for {hits}/{len(objs)} poses (all were chosen intersecting by kcbp)")
        for k, r in sorted(ks.items()):
            if "obb" in r:  # kcbp's own OBB tree on its topology (all pairs, no contacts)
                o = r["obb"]
                print(f"{'':16} {k:3} OBB tree on kcbp's topology: bool {o['bool_us']:.2f} us ({o['bool_us'] / fb:.2f} of FCL),"
                      f" all pairs {o['all_us']:.1f} us ({o['all_us'] / fa:.2f}), resting all pairs {o['shallow_all_us']:.1f} us"
                      f" ({o['shallow_all_us'] / fs:.2f})")
        for k, r in sorted(ks.items()):
            if "shallow_full4_us" in r and sa_us:
                print(f"{'':16} {k:3} resting contact ({len(shallow)} poses): FCL all {fs:.1f} us, kcbp full4 {r['shallow_full4_us']:.1f} us"
                      f" ({r['shallow_full4_us'] / fs:.2f}), from a candidate cache {r['shallow_cached_us']:.1f} us ({r['shallow_cached_us'] / fs:.2f}) first, "
                      f"{r['shallow_steady_us']:.1f} us ({r['shallow_steady_us'] / fs:.2f}) after")


if __name__ == "__main__":
    main(sys.argv[1] if len(sys.argv) > 1 else "out/bench_collide")
