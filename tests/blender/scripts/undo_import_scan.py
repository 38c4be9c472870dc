"""Run by test_import_scan_undo.py in Blender with a window (under Xvfb):
imports a scan through the operator, then Edit > Undo, and exits 0 when the
undo removed exactly the imported object (1 otherwise, 2 on an exception)."""
import os
import sys

import bpy

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__)))))
SCAN = sys.argv[sys.argv.index("--") + 1]


def names():
    return sorted(o.name for o in bpy.data.objects)


def run():
    try:
        sys.path.insert(0, os.path.join(ROOT, "addon"))
        import asiswalk
        asiswalk.register()
        window = bpy.context.window_manager.windows[0]
        area = next(a for a in window.screen.areas if a.type == "VIEW_3D")
        with bpy.context.temp_override(window=window, screen=window.screen, area=area):
            bpy.ops.ed.undo_push(message="before import")
            before = names()
            result = bpy.ops.asiswalk.import_scan(filepath=SCAN)
            imported = names()
            bpy.ops.ed.undo()
            undone = names()
        print("UNDO-CHECK", result, before, imported, undone, flush=True)
        ok = (result == {"FINISHED"} and len(imported) == len(before) + 1
              and undone == before and "asiswalk_origin" not in
              [k for o in bpy.data.objects for k in o.keys()])
        os._exit(0 if ok else 1)
    except Exception:  # noqa: BLE001
        import traceback
        traceback.print_exc()
        os._exit(2)


bpy.app.timers.register(run, first_interval=1.0)
