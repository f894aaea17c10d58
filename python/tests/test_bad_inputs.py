"""The bad-input catalogue, end to end: every input of issue 7 through the CLI (build/bin/kcbp), the
Python API and MJCF (mujoco.MjModel.from_xml_string with kcbp.collision), each with the message it
must give, or OK where the input is valid and must work.

One row per input below (CATALOGUE). Each surface's entry is a list of (call, expected):
  expected = a regex that the error message must match (CLI: exit status != 0, the message on
             stderr, naming the file or option; Python: the exception type and message;
             MJCF: ValueError from mujoco with the plugin's or MuJoCo's message),
  expected = OK: the call must succeed (and its result is checked for sense).
Input files are generated into a temporary folder. MJCF mesh errors that MuJoCo catches itself
(fewer than 4 vertices, flat meshes, NaN, numbers beyond float) are MuJoCo's messages: the mesh
never reaches kcbp.

The 10M-triangle mesh: kcbp limits a mesh BVH to 4M triangles (kcbp/mesh_limits.h: about 0.5 KB
per triangle while building; KCBP_MAX_MESH_TRIANGLES overrides). Python gets a real 10M-triangle
grid; the CLI and MJCF paths run the same check with the limit lowered through the environment (a
10M-triangle file or MJCF would take most of the time budget just to be read by CGAL or MuJoCo).
"""
import os
import re
import resource
import subprocess
import time
from dataclasses import dataclass, field

import mujoco
import numpy as np
import pytest

import kcbp

OK = "OK"
TET = np.array([[0, 0, 0], [1, 0, 0], [0, 1, 0], [0, 0, 1]], float)
TET_FACES = np.array([[0, 2, 1], [0, 1, 3], [0, 3, 2], [1, 2, 3]])
SQUARE = np.array([[0, 0, 0], [1, 0, 0], [0, 1, 0], [1, 1, 0]], float)       # coplanar
SQUARE_FACES = np.array([[0, 1, 2], [1, 3, 2]])
LINE = np.array([[0, 0, 0], [1, 0, 0], [2, 0, 0], [3, 0, 0]], float)          # collinear
LINE_FACES = np.array([[0, 1, 2], [1, 2, 3]])
NAN_TET = np.r_[TET[:3], [[0, 0, np.nan]]]

NO_VOLUME = r"the set has no volume \(fewer than 4 affinely independent points"
K_RANGE = r"must be an integer in \[4, 1024\], got '?{}'?"


def grid(n):
    """A wavy n x n grid surface: (n+1)^2 vertices, 2 n^2 triangles."""
    x = np.linspace(0.0, 1.0, n + 1)
    X, Y = np.meshgrid(x, x, indexing="ij")
    V = np.c_[X.ravel(), Y.ravel(), 0.01 * np.sin(20 * X.ravel()) * np.cos(20 * Y.ravel())]
    i = (np.arange(n)[:, None] * (n + 1) + np.arange(n)[None, :]).ravel()
    F = np.r_[np.c_[i, i + n + 1, i + 1], np.c_[i + 1, i + n + 1, i + n + 2]].astype(np.int32)
    return V, F


def obj_text(v, f=()):
    lines = ["v " + " ".join(repr(float(c)) if np.isfinite(c) else str(c).lower() for c in p) for p in v]
    lines += ["f " + " ".join(str(int(i) + 1) for i in t) for t in f]
    return "\n".join(lines) + "\n"


def xyz_text(v):
    return "".join(" ".join(repr(float(c)) for c in p) + "\n" for p in v)


# Every file the catalogue names, written into tmp_path by the `files` fixture.
FILES = {
    "empty.stl": "",
    "one.xyz": xyz_text(TET[:1]),
    "two.xyz": xyz_text(TET[:2]),
    "three.xyz": xyz_text(TET[:3]),
    "triangle.obj": obj_text(TET[:3], [[0, 1, 2]]),
    "coplanar.obj": obj_text(SQUARE, SQUARE_FACES),
    "collinear.obj": obj_text(LINE, LINE_FACES),
    "nan.obj": obj_text(NAN_TET, TET_FACES),
    "tet.obj": obj_text(TET, TET_FACES),
    "tet1e30.obj": obj_text(TET * 1e30, TET_FACES),
    "tet1e37.obj": obj_text(TET * 1e37, TET_FACES),
    "tet1e101.obj": obj_text(TET * 1e101, TET_FACES),
    "grid1152.obj": obj_text(*grid(24)),
    "poses.txt": "0 0 0 1 0 0 0\n",
    "poses1e30.txt": "1e29 1e29 1e29 1 0 0 0\n",
}


def mjcf(config="", mesh='vertex="0 0 0 1 0 0 0 1 0 0 0 1" face="0 2 1 0 1 3 0 3 2 1 2 3"'):
    """A kcbp mesh geom (the input under test) with a kcbp ball mesh falling onto it."""
    return f"""<mujoco>
  <extension><plugin plugin="kcbp.collision"><instance name="kcbp">{config}</instance></plugin></extension>
  <asset><mesh name="input" {mesh}/><mesh name="ball" builtin="sphere" params="1" scale="0.1 0.1 0.1"/></asset>
  <worldbody>
    <geom name="input" type="mesh" mesh="input"><plugin instance="kcbp"/></geom>
    <body pos="0.2 0.2 0.5"><freejoint/><geom type="mesh" mesh="ball"><plugin instance="kcbp"/></geom></body>
  </worldbody>
</mujoco>"""


def cfg(key, value):
    return f'<config key="{key}" value="{value}"/>'


def verts(a):
    return 'vertex="' + " ".join(repr(float(c)) if np.isfinite(c) else "nan" for c in np.ravel(a)) + '"'


def faces(f):
    return 'face="' + " ".join(str(int(i)) for i in np.ravel(f)) + '"'


PLUGIN = "kcbp.collision instance 'kcbp': "


def limited(n, call):
    """call, with KCBP_MAX_MESH_TRIANGLES=n (the restore_limit fixture undoes it)."""
    def run(files):
        os.environ["KCBP_MAX_MESH_TRIANGLES"] = str(n)
        return call(files)
    return run


@dataclass
class Row:
    input: str
    cli: list = field(default_factory=list)   # (argv after `kcbp`, env, expected)
    py: list = field(default_factory=list)    # (description, f(files) -> result, exception type, expected)
    mjcf: list = field(default_factory=list)  # (xml or f(files) -> xml, env, expected)


CATALOGUE = [
    Row("empty file",
        cli=[(["build", "empty.stl"], {}, r"empty\.stl: the file is empty"),
             (["collide", "empty.stl", "tet.obj", "--poses", "poses.txt"], {}, r"empty\.stl: the file is empty")],
        py=[("read_mesh(empty.stl)", lambda f: kcbp.read_mesh(f["empty.stl"]), ValueError, r"empty\.stl: the file is empty"),
            ("build(no points)", lambda f: kcbp.build(np.zeros((0, 3))), ValueError, r"^points: no points$"),
            ("Mesh(no triangles)", lambda f: kcbp.Mesh(np.zeros((0, 3)), np.zeros((0, 3), int)), ValueError,
             r"^mesh: no triangles$")],
        mjcf=[(lambda f: mjcf(mesh=f'file="{f["empty.stl"]}"'), {}, r"STL file '.*empty\.stl' is empty")]),
    Row("1 point",
        cli=[(["build", "one.xyz"], {}, r"one\.xyz: " + NO_VOLUME)],
        py=[("build(1 point)", lambda f: kcbp.build(TET[:1]), ValueError, r"^points: " + NO_VOLUME),
            ("Mesh(1 point)", lambda f: kcbp.Mesh(TET[:1], np.zeros((0, 3), int)), ValueError, r"^mesh: no triangles$")],
        mjcf=[(mjcf(mesh=verts(TET[:1])), {}, r"at least 4 vertices required")]),
    Row("2 points",
        cli=[(["build", "two.xyz"], {}, r"two\.xyz: " + NO_VOLUME)],
        py=[("build(2 points)", lambda f: kcbp.build(TET[:2]), ValueError, r"^points: " + NO_VOLUME)],
        mjcf=[(mjcf(mesh=verts(TET[:2])), {}, r"at least 4 vertices required")]),
    Row("3 points (one triangle: no volume for a k-CBP, a valid collision mesh)",
        cli=[(["build", "three.xyz"], {}, r"three\.xyz: " + NO_VOLUME),
             (["collide", "triangle.obj", "tet.obj", "--poses", "poses.txt"], {}, OK)],
        py=[("build(3 points)", lambda f: kcbp.build(TET[:3]), ValueError, r"^points: " + NO_VOLUME),
            ("Mesh(1 triangle)", lambda f: kcbp.Mesh(TET[:3], np.array([[0, 1, 2]])), None, OK)],
        mjcf=[(mjcf(mesh=verts(TET[:3]) + ' face="0 1 2"'), {}, r"at least 4 vertices required")]),
    Row("coplanar mesh (a flat square)",
        cli=[(["build", "coplanar.obj"], {}, r"coplanar\.obj: " + NO_VOLUME),
             (["collide", "coplanar.obj", "tet.obj", "--poses", "poses.txt"], {}, OK)],
        py=[("build(coplanar)", lambda f: kcbp.build(SQUARE), ValueError, r"^points: " + NO_VOLUME),
            ("Mesh(coplanar)", lambda f: kcbp.Mesh(SQUARE, SQUARE_FACES), None, OK)],
        mjcf=[(mjcf(mesh=verts(SQUARE) + " " + faces(SQUARE_FACES)), {}, r"mesh 'input' has coplanar vertices")]),
    Row("collinear mesh",
        cli=[(["build", "collinear.obj"], {}, r"collinear\.obj: " + NO_VOLUME),
             (["collide", "collinear.obj", "tet.obj", "--poses", "poses.txt"], {}, OK)],
        py=[("build(collinear)", lambda f: kcbp.build(LINE), ValueError, r"^points: " + NO_VOLUME),
            ("Mesh(collinear, zero-area triangles)", lambda f: kcbp.Mesh(LINE, LINE_FACES), None, OK)],
        mjcf=[(mjcf(mesh=verts(LINE) + " " + faces(LINE_FACES)), {}, r"mesh 'input' has collinear vertices")]),
    Row("NaN vertex",
        cli=[(["build", "nan.obj"], {}, r"nan\.obj: vertex 3 \(line 4\) is not finite or not a number: 'v 0\.0 0\.0 nan'"),
             (["collide", "tet.obj", "nan.obj", "--poses", "poses.txt"], {}, r"nan\.obj: vertex 3 \(line 4\) is not finite")],
        py=[("build(NaN)", lambda f: kcbp.build(NAN_TET), ValueError, r"^points: vertex 3 is not finite \(0, 0, nan\)"),
            ("Mesh(NaN)", lambda f: kcbp.Mesh(NAN_TET, TET_FACES), ValueError, r"^mesh: vertex 3 is not finite \(0, 0, nan\)")],
        mjcf=[(mjcf(mesh=verts(NAN_TET) + " " + faces(TET_FACES)), {}, r"vertex coordinate 3 is not finite")]),
    Row("1e30 coordinates (inside the supported range: must work)",
        cli=[(["build", "tet1e30.obj"], {}, OK),
             (["collide", "tet1e30.obj", "tet1e30.obj", "--poses", "poses1e30.txt"], {}, OK)],
        py=[("build(1e30)", lambda f: kcbp.build(TET * 1e30), None, OK),
            ("collide(Mesh(1e30), Mesh(1e30))", lambda f: kcbp.collide(
                kcbp.Mesh(TET * 1e30, TET_FACES), None, kcbp.Mesh(TET * 1e30, TET_FACES), ([1e29, 1e29, 1e29], [1, 0, 0, 0])),
             None, OK)],
        mjcf=[(mjcf(mesh=verts(TET * 1e30) + " " + faces(TET_FACES)), {}, OK)]),
    Row("1e37 coordinates (beyond a mesh BVH's 1e36; a k-CBP of points takes them)",
        cli=[(["build", "tet1e37.obj"], {}, OK),
             (["collide", "tet.obj", "tet1e37.obj", "--poses", "poses.txt"], {},
              r"tet1e37\.obj: vertex 1 has a coordinate beyond 1e36 \(kcbp's limit for a mesh BVH")],
        py=[("Mesh(1e37)", lambda f: kcbp.Mesh(TET * 1e37, TET_FACES), ValueError,
             r"^mesh: vertex 1 has a coordinate beyond 1e36 \(kcbp's limit for a mesh BVH, which stores floats; scale the input\)$")],
        mjcf=[(mjcf(mesh=verts(TET * 1e37) + " " + faces(TET_FACES)), {},
               re.escape(PLUGIN) + r"geom 'input' \(mesh 'input'\): input: vertex \d+ has a coordinate beyond 1e36")]),
    Row("1e101 coordinates (beyond 1e100: rejected)",
        cli=[(["build", "tet1e101.obj"], {}, r"tet1e101\.obj: vertex 1 has a coordinate beyond 1e100 \(kcbp's limit; scale the input\)"),
             (["collide", "tet1e101.obj", "tet.obj", "--poses", "poses.txt"], {}, r"tet1e101\.obj: vertex 1 has a coordinate beyond 1e36")],
        py=[("build(1e101)", lambda f: kcbp.build(TET * 1e101), ValueError, r"^points: vertex 1 has a coordinate beyond 1e100"),
            ("Mesh(1e101)", lambda f: kcbp.Mesh(TET * 1e101, TET_FACES), ValueError, r"^mesh: vertex 1 has a coordinate beyond 1e36")],
        mjcf=[(mjcf(mesh=verts(TET * 1e101) + " " + faces(TET_FACES)), {}, r"number is too large in attribute 'vertex'")]),
    Row("k = 3",
        cli=[(["build", "tet.obj", "-k", "3"], {}, "option -k " + K_RANGE.format(3)),
             (["collide", "tet.obj", "tet.obj", "--poses", "poses.txt", "-k", "3"], {}, "option -k " + K_RANGE.format(3))],
        py=[("build(k=3)", lambda f: kcbp.build(TET, k=3), ValueError, r"^option k " + K_RANGE.format(3) + "$"),
            ("Mesh(k=3)", lambda f: kcbp.Mesh(TET, TET_FACES, k=3), ValueError, r"^mesh: option k must be in \[4, 1024\], got 3$")],
        mjcf=[(mjcf(cfg("k", 3)), {}, re.escape(PLUGIN) + "config 'k' " + K_RANGE.format(3))]),
    Row("k = 100000",
        cli=[(["build", "tet.obj", "-k", "100000"], {}, "option -k " + K_RANGE.format(100000)),
             (["collide", "tet.obj", "tet.obj", "--poses", "poses.txt", "-k", "100000"], {}, "option -k " + K_RANGE.format(100000))],
        py=[("build(k=100000)", lambda f: kcbp.build(TET, k=100000), ValueError, r"^option k " + K_RANGE.format(100000) + "$"),
            ("Mesh(k=100000)", lambda f: kcbp.Mesh(TET, TET_FACES, k=100000), ValueError,
             r"^mesh: option k must be in \[4, 1024\], got 100000$")],
        mjcf=[(mjcf(cfg("k", 100000)), {}, re.escape(PLUGIN) + "config 'k' " + K_RANGE.format(100000))]),
    Row("unknown backend",
        cli=[(["build", "tet.obj", "--backend", "warp"], {},
              r"option --backend: support search backend 'warp' is not one of cpu, cpu-reference, gl-zbuffer")],
        py=[("build(backend='warp')", lambda f: kcbp.build(TET, backend="warp"), ValueError,
             r"^unknown backend 'warp'; available: auto, cpu, cpu-reference"),
            ("Mesh(backend='warp')", lambda f: kcbp.Mesh(TET, TET_FACES, backend="warp"), ValueError,
             r"^unknown backend 'warp'; available: auto, cpu, cpu-reference")],
        mjcf=[(mjcf(cfg("backend", "warp")), {},
               re.escape(PLUGIN) + r"config 'backend' must be one of auto, cpu, gl-zbuffer, gl-pingpong, gl-compute, got 'warp'")]),
    Row("a config value that is not a number",
        cli=[(["build", "tet.obj", "-k", "abc"], {}, "option -k " + K_RANGE.format("abc")),
             (["collide", "tet.obj", "tet.obj", "--poses", "poses.txt", "--margin", "abc"], {},
              r"option --margin must be a number in \[0, 1e\+300\], got 'abc'"),
             (["collide", "tet.obj", "tet.obj", "--poses", "poses.txt", "--leaf", "1.5"], {},
              r"option --leaf must be an integer in \[1, 32\], got '1\.5'")],
        py=[("build(k='abc')", lambda f: kcbp.build(TET, k="abc"), TypeError, r"build\(\): incompatible function arguments"),
            ("Mesh(k='abc')", lambda f: kcbp.Mesh(TET, TET_FACES, k="abc"), TypeError, r"__init__\(\): incompatible function arguments"),
            ("collide(margin='abc')", lambda f: kcbp.collide(kcbp.Mesh(TET, TET_FACES), None, kcbp.Mesh(TET, TET_FACES), None,
                                                             margin="abc"), ValueError, r"^collide: margin must be a number, got 'abc'$"),
            ("collide(max_contacts='4')", lambda f: kcbp.collide(kcbp.Mesh(TET, TET_FACES), None, kcbp.Mesh(TET, TET_FACES), None,
                                                                 max_contacts="4"), ValueError,
             r"^collide: max_contacts must be an integer, got '4'$")],
        mjcf=[(mjcf(cfg("k", "abc")), {}, re.escape(PLUGIN + "config 'k' must be an integer in [4, 1024], got 'abc'")),
              (mjcf(cfg("grid", "1.5")), {}, re.escape(PLUGIN + "config 'grid' must be an integer in [1, 1000], got '1.5'")),
              (mjcf(cfg("maxcontact", "four")), {}, re.escape(PLUGIN + "config 'maxcontact'"))]),
    Row("more triangles than the limit (10M; the CLI and MJCF with KCBP_MAX_MESH_TRIANGLES=1000)",
        cli=[(["collide", "grid1152.obj", "tet.obj", "--poses", "poses.txt"], {"KCBP_MAX_MESH_TRIANGLES": "1000"},
              r"grid1152\.obj: 1152 triangles, more than kcbp's limit of 1000 per mesh \(a BVH needs about 0\.5 KB per triangle, "
              r"0\.6 MB here\); decimate the mesh or set KCBP_MAX_MESH_TRIANGLES"),
             (["collide", "grid1152.obj", "tet.obj", "--poses", "poses.txt"], {"KCBP_MAX_MESH_TRIANGLES": "many"},
              r"KCBP_MAX_MESH_TRIANGLES must be an integer >= 1, got 'many'"),
             (["collide", "grid1152.obj", "tet.obj", "--poses", "poses.txt"], {"KCBP_MAX_MESH_TRIANGLES": "2000"}, OK)],
        py=[("Mesh(1152 triangles, limit 1000)", limited(1000, lambda f: kcbp.Mesh(*grid(24))), ValueError,
             r"^mesh: 1152 triangles, more than kcbp's limit of 1000 per mesh"),
            ("Mesh(1152 triangles, limit 2000)", limited(2000, lambda f: kcbp.Mesh(*grid(24))), None, OK)],
        # and the real 10M-triangle grid: test_python_10M_triangles_fail_at_once_with_the_limit
        mjcf=[(mjcf(mesh=verts(grid(25)[0]) + " " + faces(grid(25)[1])), {"KCBP_MAX_MESH_TRIANGLES": "1000"},
               re.escape(PLUGIN) + r"geom 'input' \(mesh 'input'\): input: 1250 triangles, more than kcbp's limit of 1000 per mesh"),
              (mjcf(mesh=verts(grid(26)[0]) + " " + faces(grid(26)[1])), {"KCBP_MAX_MESH_TRIANGLES": "2000"}, OK)]),
]


def cases(surface):
    out = []
    for row in CATALOGUE:
        for i, entry in enumerate(getattr(row, surface)):
            out.append(pytest.param(entry, id=f"{row.input.split(' (')[0].replace(' ', '_')}-{i}"))
    return out


@pytest.fixture(scope="module")
def files(tmp_path_factory):
    d = tmp_path_factory.mktemp("bad_inputs")
    for name, text in FILES.items():
        (d / name).write_text(text)
    return {name: str(d / name) for name in FILES}


@pytest.fixture(autouse=True)
def restore_limit():
    saved = os.environ.pop("KCBP_MAX_MESH_TRIANGLES", None)
    yield
    os.environ.pop("KCBP_MAX_MESH_TRIANGLES", None)
    if saved is not None:
        os.environ["KCBP_MAX_MESH_TRIANGLES"] = saved


@pytest.mark.parametrize("entry", cases("cli"))
def test_cli(entry, cli, files):
    argv, env, expected = entry
    argv = [files.get(a, a) for a in argv]
    r = subprocess.run([cli, *argv], capture_output=True, text=True, timeout=60, env={**os.environ, **env},
                       cwd=os.path.dirname(files["tet.obj"]))
    if expected is OK:
        assert r.returncode == 0, r.stderr
        if argv[0] == "build":  # a polytope with a volume, printed
            assert re.search(r"k-CBP +k = 26, \d+ faces", r.stdout) and "volume" in r.stdout, r.stdout
        else:
            assert re.search(r"pose 0: (intersect|apart)", r.stdout), r.stdout
        return
    assert r.returncode != 0, r.stdout
    assert r.returncode not in (-6, 134, -11, 139), f"crashed: {r.returncode}\n{r.stderr}"
    err = r.stderr.strip().splitlines()[-1]
    assert err.startswith(f"kcbp {argv[0]}: "), r.stderr
    assert re.search(expected, err), err
    assert re.search(r"\.(obj|xyz|stl)\b|option |KCBP_", err), "names no file or option: " + err


@pytest.mark.parametrize("entry", cases("py"))
def test_python(entry, files):
    what, call, error, expected = entry
    if expected is OK:
        r = call(files)
        if isinstance(r, kcbp.Polytope):
            assert np.isfinite(r.vertices).all() and len(r.faces) >= 4, what
        elif isinstance(r, kcbp.Contacts):
            assert r.intersect and len(r.dist) > 0 and np.isfinite(r.pos).all(), what
        else:
            assert isinstance(r, kcbp.Mesh) and len(r.faces) > 0, what
        return
    with pytest.raises(error) as e:
        call(files)
    assert re.search(expected, str(e.value)), f"{what}: {e.value}"


def test_python_10M_triangles_fail_at_once_with_the_limit():
    V, F = grid(2237)  # 10,008,338 triangles, 5M vertices
    assert len(F) > 10_000_000
    rss0 = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss
    t0 = time.perf_counter()
    with pytest.raises(ValueError) as e:
        kcbp.Mesh(V, F)
    elapsed = time.perf_counter() - t0
    assert re.fullmatch(r"mesh: 10008338 triangles, more than kcbp's limit of 4000000 per mesh \(a BVH needs about "
                        r"0\.5 KB per triangle, 5\.1 GB here\); decimate the mesh or set KCBP_MAX_MESH_TRIANGLES",
                        str(e.value)), str(e.value)
    assert elapsed < 5.0, elapsed
    grown_mb = (resource.getrusage(resource.RUSAGE_SELF).ru_maxrss - rss0) / 1024
    assert grown_mb < 1024, grown_mb  # the mesh copy only, no BVH


@pytest.mark.parametrize("entry", cases("mjcf"))
def test_mjcf(entry, files, plugin_loaded):
    xml, env, expected = entry
    if callable(xml):
        xml = xml(files)
    os.environ.update(env)
    if expected is OK:
        m = mujoco.MjModel.from_xml_string(xml)
        d = mujoco.MjData(m)
        mujoco.mj_step(m, d, 50)
        assert np.isfinite(d.qpos).all()
        return
    with pytest.raises(ValueError) as e:
        mujoco.MjModel.from_xml_string(xml)
    assert re.search(expected, str(e.value)), str(e.value)
