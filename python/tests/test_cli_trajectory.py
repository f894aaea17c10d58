"""`kcbp collide --trajectory` keeps one candidate cache across the poses of a file: the answers
must be those of the plain command, pose for pose, while one bowl settles into another."""
import json
import subprocess

import numpy as np

from kcbp._paths_runtime import repo_root


def run(cli, poses, *extra):
    bowl = str(repo_root() / "models" / "meshes" / "bowl.stl")
    r = subprocess.run([cli, "collide", bowl, bowl, "--poses", poses, "--json", "--max-contacts", "8", *extra],
                       capture_output=True, text=True, timeout=120)
    assert r.returncode == 0, r.stderr
    return [json.loads(line) for line in r.stdout.splitlines()]


def test_trajectory_gives_the_plain_answers(cli, tmp_path):
    # B nests in A where it is 25.79 mm higher. It drops from 55 mm to 0.3 mm below that height
    # (a few jumps, then steps of 2.5e-5 m), then jitters by 1e-6 m as a resting body does, tilting slowly.
    rng = np.random.default_rng(7)
    z = np.concatenate([np.linspace(0.055, 0.03, 20), np.linspace(0.03, 0.0255, 200),
                        0.0255 + 1e-6 * rng.standard_normal(100)])
    angle = np.linspace(0, 0.02, len(z))
    poses = np.column_stack([1e-4 * np.sin(angle * 50), np.zeros_like(z), z,
                             np.cos(angle / 2), np.sin(angle / 2), np.zeros_like(z), np.zeros_like(z)])
    path = tmp_path / "poses.txt"
    np.savetxt(path, poses, fmt="%.17g")
    plain, cached = run(cli, str(path)), run(cli, str(path), "--trajectory")
    assert len(plain) == len(cached) == len(z)
    touching = sum(1 for p in plain if p["contacts"])
    assert touching >= 100, f"the bowls should meet on most of the way down, met on {touching} poses"
    for i, (p, c) in enumerate(zip(plain, cached)):
        assert p["intersect"] == c["intersect"] and p["contacts"] == c["contacts"], f"pose {i} differs"
    # The cache answers the resting poses from its list: fewer exact triangle tests than the plain query.
    assert sum(c["triangle_tests"] for c in cached[-100:]) < sum(p["triangle_tests"] for p in plain[-100:])
