"""Finding and loading the kcbp.collision MuJoCo plugin, exactly once per process.

MuJoCo keeps one process-wide plugin table. Loading a second copy of the library (another path)
makes mj_loadPluginLibrary raise mujoco.FatalError, and a ctypes.CDLL of it makes MuJoCo exit the
process, so load_plugin() first asks MuJoCo whether kcbp.collision is already registered (by
whoever loaded it) and loads nothing in that case.
"""
import os
import threading
from pathlib import Path

LIBRARY = "libkcbp_collision.so"
PLUGIN_NAME = "kcbp.collision"

_lock = threading.Lock()
_loaded_path = None  # the path this module loaded, or "" when someone else registered the plugin


class PluginNotBuiltError(FileNotFoundError):
    """The plugin library is nowhere kcbp looks: build it (make build) or set KCBP_PLUGIN."""


def _repo_root():
    try:
        from ._paths import REPO_ROOT  # written by the build: the clone the package came from
        return Path(REPO_ROOT)
    except ImportError:  # running from the source tree
        return Path(__file__).resolve().parents[2]


def _candidates():
    if os.environ.get("KCBP_PLUGIN"):
        return [Path(os.environ["KCBP_PLUGIN"])]
    out = []
    if os.environ.get("KCBP_PLUGIN_DIR"):  # what ctest's environment sets
        out.append(Path(os.environ["KCBP_PLUGIN_DIR"]) / LIBRARY)
    out.append(_repo_root() / "build" / "lib" / LIBRARY)
    return out


def plugin_path():
    """The plugin library kcbp would load: $KCBP_PLUGIN if set, else $KCBP_PLUGIN_DIR/libkcbp_collision.so,
    else build/lib/libkcbp_collision.so in the clone the package was built from.
    Raises PluginNotBuiltError naming every place it looked."""
    tried = _candidates()
    for p in tried:
        if p.is_file():
            return str(p.resolve())
    raise PluginNotBuiltError(
        f"{LIBRARY} not found (looked in: {', '.join(str(p) for p in tried)}); "
        "build it with `make build` or point KCBP_PLUGIN at the library")


def is_registered():
    """Whether MuJoCo's plugin table already holds kcbp.collision (loaded by anyone)."""
    import mujoco
    probe = f'<mujoco><extension><plugin plugin="{PLUGIN_NAME}"/></extension></mujoco>'
    try:
        mujoco.MjModel.from_xml_string(probe)
        return True
    except ValueError:  # "unknown plugin": not registered
        return False


def load_plugin(path=None):
    """Registers kcbp.collision with mujoco and returns the library's path.

    Idempotent and safe when the plugin is already registered, by this function or by the caller
    (mujoco.mj_loadPluginLibrary): then nothing is loaded and the path already in use is returned
    ("" when another party loaded it). `path` overrides plugin_path()."""
    global _loaded_path
    import mujoco
    with _lock:
        if _loaded_path is not None:
            return _loaded_path
        if is_registered():
            _loaded_path = ""
            return _loaded_path
        lib = str(Path(path).resolve()) if path is not None else plugin_path()
        if not Path(lib).is_file():
            raise PluginNotBuiltError(f"{lib}: no such plugin library")
        mujoco.mj_loadPluginLibrary(lib)
        if not is_registered():
            raise RuntimeError(f"{lib} loaded but registered no plugin named {PLUGIN_NAME}")
        _loaded_path = lib
        return lib


def _library():
    """The kcbp.collision image in this process, loading the plugin first if need be. Found through
    /proc/self/maps when another party loaded it, and opened with RTLD_NOLOAD: a second load of
    the library would register the plugin again, which ends the process."""
    import ctypes
    load_plugin()
    path = _loaded_path
    if not path:
        with open("/proc/self/maps") as maps:
            for line in maps:
                fields = line.split(None, 5)
                if len(fields) == 6 and fields[5].rstrip("\n").endswith("/" + LIBRARY):
                    path = fields[5].rstrip("\n")
                    break
    if not path:
        raise RuntimeError(f"{PLUGIN_NAME} is registered but no {LIBRARY} is mapped in this process (linked statically?)")
    try:
        lib = ctypes.CDLL(path, mode=os.RTLD_NOLOAD | os.RTLD_NOW)
        lib.kcbp_set_build_cache_capacity.restype = ctypes.c_size_t
        lib.kcbp_set_build_cache_capacity.argtypes = [ctypes.c_size_t]
        lib.kcbp_clear_build_cache.restype = None
        lib.kcbp_clear_build_cache.argtypes = []
    except (OSError, AttributeError) as e:
        raise RuntimeError(f"{path}: no kcbp build cache calls in the loaded plugin library ({e})") from e
    return lib


def clear_build_cache():
    """Forgets the mesh BVHs kcbp keeps for models compiled later (and the last released model
    build), as mujoco's asset cache is cleared: the next compile builds afresh. BVHs that live
    models use stay with them."""
    _library().kcbp_clear_build_cache()


def set_build_cache_capacity(nbytes):
    """Bounds the bytes of cached mesh BVHs that no live model uses (default 256 MiB; 0 keeps none)
    and returns the bound before. Raises ValueError for a negative or non-integer bound."""
    import operator
    try:
        n = operator.index(nbytes)  # ints and numpy integers, not floats
    except TypeError:
        n = None
    if isinstance(nbytes, bool) or n is None or not 0 <= n < 2**64:
        raise ValueError(f"set_build_cache_capacity: nbytes must be an integer in [0, 2**64), got {nbytes!r}")
    return int(_library().kcbp_set_build_cache_capacity(n))
