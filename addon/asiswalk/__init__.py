"""asiswalk: walks of real people through laser-scanned buildings, as they are.

This package is both a Blender add-on (``register``/``unregister``; the bpy side
is ``asiswalk.blender`` and is imported only there) and a Blender-free library
(``asiswalk.core``: numpy and the native module), which is what tests, scripts
and ``python -m asiswalk`` use.
"""

bl_info = {
    "name": "asiswalk",
    "author": "asiswalk developers",
    "version": (0, 1, 0),
    "blender": (3, 4, 0),
    "location": "File > Import > Laser Scan; View3D > Sidebar > asiswalk",
    "description": "Digital-human walks through as-is laser-scanned buildings",
    "category": "Import-Export",
}

from .core import *  # noqa: E402,F401,F403  (the Blender-free API)
from .core import __all__ as _core_all  # noqa: E402

__all__ = list(_core_all) + ["register", "unregister"]


def register():
    from . import blender
    blender.register()


def unregister():
    from . import blender
    blender.unregister()
