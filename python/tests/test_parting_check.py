"""kcbp_core/bench/parting_check.py, the check behind python/README's convex-patch numbers, on two
cubes crossed at an edge each, where the parting translation is known."""
import importlib.util
import json

import numpy as np
import pytest

from kcbp import shapes
from kcbp._paths_runtime import repo_root


@pytest.fixture(scope="module")
def parting_check():
    spec = importlib.util.spec_from_file_location("parting_check", repo_root() / "kcbp_core" / "bench" / "parting_check.py")
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def write_obj(path, vertices, faces):
    with open(path, "w") as f:
        f.writelines(f"v {x:.17g} {y:.17g} {z:.17g}\n" for x, y, z in vertices)
        f.writelines(f"f {i + 1} {j + 1} {k + 1}\n" for i, j, k in faces)


def crossed_cubes(out, depths):
    """A cube turned 45 degrees about y at the origin as A (its top edge along y at sqrt(1/2)), the same
    cube as B turned 45 degrees about x (bottom edge along x), lowered into A by each depth."""
    box = shapes.box_mesh([0.5, 0.5, 0.5])
    c = np.cos(np.pi / 8)
    qx = np.array([c, np.sin(np.pi / 8), 0, 0])  # B's turn, w x y z
    turn_y = np.array([[np.sqrt(0.5), 0, np.sqrt(0.5)], [0, 1, 0], [-np.sqrt(0.5), 0, np.sqrt(0.5)]])
    write_obj(out / "cubes_a.obj", box.vertices @ turn_y.T, box.faces)  # A carries its turn: it is posed at the identity
    write_obj(out / "cubes_b.obj", box.vertices, box.faces)
    h = np.sqrt(0.5)
    np.savetxt(out / "cubes_shallow_poses.txt", [[0.1, 0.2, 2 * h - d, *qx] for d in depths])


def test_crossed_cubes_part_at_the_depth(parting_check, tmp_path, capsys):
    crossed_cubes(tmp_path, [0.01, 0.02, 0.03])
    a, b, poses = parting_check.load_case(str(tmp_path), "cubes")
    for p, d in zip(poses, [0.01, 0.02, 0.03]):
        answer = parting_check.deepest(a, b, p)
        assert answer[0] == pytest.approx(d, abs=1e-9) and answer[3] == pytest.approx(1, abs=1e-9)
        # Along z the cubes part at exactly the depth; along a tilted normal they need more.
        assert parting_check.parting_translation(a, b, p, np.array([0, 0, 1.0]), d) == pytest.approx(d, rel=1e-6)
        tilted = np.array([0.3, 0, 1.0]) / np.linalg.norm([0.3, 0, 1.0])
        assert parting_check.parting_translation(a, b, p, tilted, d) > 1.01 * d
    parting_check.main([str(tmp_path), "--save", str(tmp_path / "answers.json")])
    assert "cubes: 3 poses, 3 with contacts; |d - t| / t median 0.000, max 0.000" in capsys.readouterr().out
    # Against answers that differ (a depth twice too large), this build's normal is as good and its gap smaller.
    saved = json.load(open(tmp_path / "answers.json"))
    saved["cubes"] = [[2 * x[0]] + x[1:] for x in saved["cubes"]]
    json.dump(saved, open(tmp_path / "worse.json", "w"))
    parting_check.main([str(tmp_path), "--against", str(tmp_path / "worse.json")])
    out = capsys.readouterr().out
    assert "3 differ from --against: least t this build 3, other 3; |d - t| / t there median 0.000 vs 1.000" in out
