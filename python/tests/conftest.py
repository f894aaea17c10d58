import os

import numpy as np
import pytest

import kcbp


@pytest.fixture(scope="session")
def plugin_loaded():
    """The plugin registered in this process. Under `make test` (KCBP_REQUIRE_PLUGIN=1) a missing
    plugin is a failure; elsewhere the test is skipped, and pytest reports it as skipped."""
    try:
        return kcbp.load_plugin()
    except kcbp.PluginNotBuiltError as e:
        if os.environ.get("KCBP_REQUIRE_PLUGIN") == "1":
            pytest.fail(str(e))
        pytest.skip(str(e))


@pytest.fixture(scope="session")
def cli():
    """The kcbp command-line tool of this clone's build (build/bin/kcbp): a failure under make test, else a skip."""
    from kcbp._paths_runtime import repo_root
    path = repo_root() / "build" / "bin" / "kcbp"
    if not path.is_file():
        if os.environ.get("KCBP_REQUIRE_PLUGIN") == "1":
            pytest.fail(f"{path} not built (make build)")
        pytest.skip(f"{path} not built (make build)")
    return str(path)


@pytest.fixture
def cube_points():
    c = np.array([[x, y, z] for x in (-1, 1) for y in (-1, 1) for z in (-1, 1)], float)
    rng = np.random.default_rng(0)
    return np.r_[c, rng.uniform(-1, 1, size=(500, 3))]


def box_mesh(half):
    v, f, _ = kcbp.exact_hull(np.array([[x, y, z] for x in (-1, 1) for y in (-1, 1) for z in (-1, 1)], float) * half)
    return v, f
