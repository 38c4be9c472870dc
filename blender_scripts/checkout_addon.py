"""Makes ``import asiswalk`` in a headless script load THIS checkout's add-on.

Blender puts the user's add-on folders on ``sys.path`` (and may already have
imported an enabled ``asiswalk`` add-on) before ``-P script.py`` runs. A user
link such as ``~/.config/blender/3.4/scripts/addons/asiswalk`` pointing at
another checkout would then win, with that checkout's (stale) native module.
Every ``blender_scripts/*.py`` therefore calls :func:`import_checkout_asiswalk`,
which puts ``<checkout>/addon`` first on ``sys.path`` and drops an already
imported ``asiswalk`` (and its ``asiswalk._native``) that came from elsewhere.
"""
import importlib
import os
import sys

ADDON_DIR = os.path.join(os.path.dirname(os.path.dirname(os.path.abspath(__file__))), "addon")


def _is_ours(module):
    path = getattr(module, "__file__", None)
    if not path:
        return False
    package_dir = os.path.realpath(os.path.join(ADDON_DIR, "asiswalk"))
    return os.path.realpath(os.path.dirname(path)) == package_dir


def import_checkout_asiswalk(addon_dir=ADDON_DIR):
    """Returns this checkout's ``asiswalk`` package, importing it if needed."""
    while addon_dir in sys.path:
        sys.path.remove(addon_dir)
    sys.path.insert(0, addon_dir)
    old = sys.modules.get("asiswalk")
    if old is not None and not _is_ours(old):
        unregister = getattr(old, "unregister", None)
        if unregister is not None:      # an enabled add-on from another checkout
            try:
                unregister()
            except Exception:  # noqa: BLE001 - it was not registered; nothing to undo
                pass
        for name in [n for n in sys.modules if n == "asiswalk" or n.startswith("asiswalk.")]:
            del sys.modules[name]
    importlib.invalidate_caches()
    import asiswalk
    if not _is_ours(asiswalk):
        raise ImportError("asiswalk was imported from %s, not from %s"
                          % (getattr(asiswalk, "__file__", "?"), addon_dir))
    return asiswalk
