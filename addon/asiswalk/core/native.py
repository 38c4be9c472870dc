"""Loads the compiled module ``_native`` that sits beside the package.

``ASISWALK_NATIVE_DIR`` may name another directory holding a build of it (a
developer's build tree); otherwise it is the one the build put in the package.
"""
from __future__ import annotations

import importlib.util
import os
import sys

from .errors import NATIVE_ERROR_CLASSES, AsiswalkError

_PACKAGE = __name__.rsplit(".", 2)[0]          # "asiswalk", or bl_ext.<repo>.asiswalk
_PACKAGE_DIR = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))


def _load():
    name = _PACKAGE + "._native"
    if name in sys.modules:
        return sys.modules[name]
    search = [os.environ["ASISWALK_NATIVE_DIR"]] if os.environ.get("ASISWALK_NATIVE_DIR") else []
    search.append(_PACKAGE_DIR)
    for folder in search:
        for entry in sorted(os.listdir(folder)) if os.path.isdir(folder) else ():
            if entry.startswith("_native.") and entry.endswith(".so"):
                spec = importlib.util.spec_from_file_location(name, os.path.join(folder, entry))
                module = importlib.util.module_from_spec(spec)
                spec.loader.exec_module(module)
                sys.modules[name] = module
                module._set_error_classes(dict(NATIVE_ERROR_CLASSES))
                return module
    raise AsiswalkError(
        "asiswalk's native module (_native*.so) was not found in "
        + " or ".join(search) + ": build it with `bash scripts/bootstrap.sh`")


native = _load()
