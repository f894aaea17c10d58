"""Where the clone's models/ and build/ are: from the build-time record, or the source tree."""
import os
from pathlib import Path


def repo_root():
    try:
        from ._paths import REPO_ROOT
        return Path(REPO_ROOT)
    except ImportError:
        return Path(__file__).resolve().parents[2]


def models_dir():
    return os.environ.get("KCBP_MODELS") or str(repo_root() / "models")
