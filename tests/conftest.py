"""Shared pytest setup: paths to the source tree, ../shared/data and Blender."""
from __future__ import annotations

import os
import shutil
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
ADDON_DIR = ROOT / "addon"
ASSETS = ROOT / "assets"
SHARED_DATA = ROOT.parent / "shared" / "data"

if str(ADDON_DIR) not in sys.path:
    sys.path.insert(0, str(ADDON_DIR))


def _blender_binary():
    return os.environ.get("ASISWALK_BLENDER") or shutil.which("blender")


@pytest.fixture(scope="session")
def shared_data() -> Path:
    """../shared/data: tests that read the real files skip only where it is absent."""
    if not SHARED_DATA.is_dir():
        pytest.skip("../shared/data is absent")
    return SHARED_DATA


@pytest.fixture(scope="session")
def blender_binary() -> str:
    """Debian's Blender (3.4) for `blender -b` tests."""
    path = _blender_binary()
    if not path:
        pytest.fail("no `blender` on PATH: run scripts/bootstrap.sh")
    return path
