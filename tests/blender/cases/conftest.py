"""Fixtures for tests that drive real Blender.

The same test files run twice: in-process with the bpy wheel (Blender 5.x,
collected by the main pytest run) and inside Debian's `blender -b` (3.4) by
tests/blender/test_in_blender_binary.py. Each test starts from an empty
factory scene with the add-on registered.
"""
import pytest

bpy = pytest.importorskip("bpy")

import asiswalk  # noqa: E402


@pytest.fixture(autouse=True)
def clean_blender():
    bpy.ops.wm.read_factory_settings(use_empty=True)
    asiswalk.register()
    yield
    asiswalk.unregister()


@pytest.fixture
def blender_version():
    return bpy.app.version
