"""kcbp.load_plugin in fresh interpreters: MuJoCo's plugin table is per process and a clash can
end the process, so every scenario runs in a subprocess and must exit 0 and print its marker."""
import os
import shutil
import subprocess
import sys

import pytest

import kcbp

PROBE = ('<mujoco><extension><plugin plugin="kcbp.collision"><instance name="k"/></plugin></extension>'
         '<asset><mesh name="m" builtin="sphere" params="1"/></asset><worldbody>'
         '<geom type="mesh" mesh="m"><plugin instance="k"/></geom></worldbody></mujoco>')


def run(code, plugin, **env):
    full = dict(os.environ, KCBP_PLUGIN=plugin, **env)
    r = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, env=full, timeout=120)
    return r.returncode, r.stdout + r.stderr


def test_twice_returns_the_same_path_and_the_model_compiles(plugin_loaded):
    path = kcbp.plugin_path()
    code = (f"import kcbp\na = kcbp.load_plugin()\nb = kcbp.load_plugin()\nassert a == b == {path!r}, (a, b)\n"
            f"import mujoco\nm = mujoco.MjModel.from_xml_string({PROBE!r})\nassert m.nplugin == 1\nprint('OK')")
    rc, out = run(code, path)
    assert rc == 0 and "OK" in out, out


def test_after_import_mujoco(plugin_loaded):
    code = f"import mujoco\nimport kcbp\nkcbp.load_plugin()\nmujoco.MjModel.from_xml_string({PROBE!r})\nprint('OK')"
    rc, out = run(code, kcbp.plugin_path())
    assert rc == 0 and "OK" in out, out


def test_already_loaded_by_mujoco_loads_nothing(plugin_loaded):
    path = kcbp.plugin_path()
    code = (f"import mujoco\nmujoco.mj_loadPluginLibrary({path!r})\nimport kcbp\nassert kcbp.load_plugin() == ''\n"
            f"assert kcbp.load_plugin() == ''\nmujoco.MjModel.from_xml_string({PROBE!r})\nprint('OK')")
    rc, out = run(code, path)
    assert rc == 0 and "OK" in out, out


def test_a_second_copy_elsewhere_is_not_loaded(plugin_loaded, tmp_path):
    # Loading this copy for real would make MuJoCo exit the process ("already registered").
    copy = tmp_path / "libkcbp_collision.so"
    shutil.copy(kcbp.plugin_path(), copy)
    path = kcbp.plugin_path()
    code = (f"import kcbp\na = kcbp.load_plugin()\nb = kcbp.load_plugin({str(copy)!r})\nassert a == b == {path!r}\n"
            "print('OK')")
    rc, out = run(code, path)
    assert rc == 0 and "OK" in out, out


def test_concurrent_calls_load_once(plugin_loaded):
    code = ("import threading, kcbp\nout = []\nts = [threading.Thread(target=lambda: out.append(kcbp.load_plugin())) for _ in range(8)]\n"
            "[t.start() for t in ts]\n[t.join() for t in ts]\nassert len(set(out)) == 1 and out[0], out\nprint('OK')")
    rc, out = run(code, kcbp.plugin_path())
    assert rc == 0 and "OK" in out, out


def test_missing_plugin_is_a_clear_error(tmp_path):
    missing = str(tmp_path / "nowhere" / "libkcbp_collision.so")
    code = ("import kcbp\ntry:\n    kcbp.load_plugin()\nexcept kcbp.PluginNotBuiltError as e:\n    print('ERR', e)\n"
            "try:\n    kcbp.plugin_path()\nexcept FileNotFoundError as e:\n    print('ERR2', e)\n")
    rc, out = run(code, missing)
    assert rc == 0 and f"ERR {kcbp.plugin.LIBRARY} not found (looked in: {missing})" in out and "make build" in out, out
    assert "ERR2" in out, out


def test_build_cache_is_reused_cleared_and_bounded_from_python(plugin_loaded):
    # In a subprocess: the verbose log is the plugin's stderr, and the capacity is process-wide.
    def scene(k):
        return ('<mujoco><extension><plugin plugin="kcbp.collision"><instance name="k">'
                f'<config key="k" value="{k}"/></instance></plugin></extension>'
                '<asset><mesh name="m" builtin="sphere" params="2"/><mesh name="t" builtin="supertorus" params="16 0.4 1 1"/></asset>'
                '<worldbody><geom type="mesh" mesh="m"><plugin instance="k"/></geom>'
                '<geom type="mesh" mesh="t" pos="1 0 0"><plugin instance="k"/></geom></worldbody></mujoco>')
    code = f"""
import mujoco, kcbp, sys
import numpy as np
def compile(xml, tag):
    mujoco.MjModel.from_xml_string(xml)
    sys.stderr.flush(); print(tag, file=sys.stderr, flush=True)
kcbp.load_plugin()
compile({scene(35)!r}, 'A'); compile({scene(36)!r}, 'B'); compile({scene(35)!r}, 'A_again')
kcbp.clear_build_cache(); compile({scene(35)!r}, 'A_cleared')
before = kcbp.set_build_cache_capacity(0)
assert before == 256 << 20, before
compile({scene(36)!r}, 'B0'); compile({scene(35)!r}, 'A0'); compile({scene(36)!r}, 'B0_again'); compile({scene(35)!r}, 'A0_again')
assert kcbp.set_build_cache_capacity(before) == 0
assert kcbp.set_build_cache_capacity(np.int64(before)) == before  # numpy integers are integers
for bad in (-1, 1.5, True, "1", 2**64):
    try:
        kcbp.set_build_cache_capacity(bad)
    except ValueError as e:
        assert "nbytes" in str(e)
    else:
        raise AssertionError(bad)
print('OK')
"""
    rc, out = run(code, kcbp.plugin_path(), KCBP_VERBOSE="1")
    assert rc == 0 and "OK" in out, out
    # Each compile's log lines come before its tag on stderr.
    logs, current = {}, []
    for line in out.splitlines():
        if line.startswith("kcbp.collision: built"):
            current.append(line)
        elif line in ("A", "B", "A_again", "A_cleared", "B0", "A0", "B0_again", "A0_again"):
            logs[line] = " ".join(current)
            current = []
    assert "built 2 mesh BVH(s)" in logs["A"] and "built 2 mesh BVH(s)" in logs["B"], out
    assert "built 0 mesh BVH(s)" in logs["A_again"] and "2 from kcbp's build cache" in logs["A_again"], out
    assert "built 2 mesh BVH(s)" in logs["A_cleared"], out
    assert "built 2 mesh BVH(s)" in logs["A0_again"], out  # capacity 0: nothing kept once B0 was compiled between
