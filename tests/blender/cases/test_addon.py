"""The add-on registers in real Blender and its native module works there."""
import bpy

import asiswalk
from asiswalk.core.native import native


def test_native_module_loads_inside_blender():
    assert native.__version__ == "0.1.0"
    assert bpy.app.version >= (3, 4, 0)


def test_register_twice_is_harmless():
    asiswalk.unregister()
    asiswalk.register()
