"""File > Import > Laser Scan: the thin operator over ``asiswalk.core.read_scan``."""
import os

import bpy
from bpy.props import BoolProperty, CollectionProperty, EnumProperty, FloatProperty, StringProperty
from bpy_extras.io_utils import ImportHelper

from .reporting import report_failure
from . import scan_import

SCAN_EXTENSIONS = (".ply", ".pcd", ".xyz", ".pts", ".txt", ".csv", ".las", ".laz", ".e57")

UNITS_ITEMS = (
    ("auto", "Automatic", "What the file says (LAS coordinate system), else metres"),
    ("m", "Metres", "Coordinates are metres"),
    ("ft", "Feet", "Coordinates are international feet (0.3048 m)"),
    ("us-ft", "US Survey Feet", "Coordinates are US survey feet (1200/3937 m)"),
)

ORIGIN_ITEMS = (
    ("SCENE", "Scene, else Automatic",
     "The local origin of a scan already in the scene, so that scans line up; "
     "the automatic one when there is none"),
    ("AUTO", "Automatic",
     "The first point rounded to whole metres (0 on axes below 1 km): keeps "
     "georeferenced scans precise in single precision"),
    ("NONE", "None", "No shift: the file's coordinates as they are (imprecise far from 0)"),
)


def scene_scan_origin(scene):
    """The ``asiswalk_origin`` of the first scan object in ``scene``, or None."""
    for obj in scene.objects:
        if scan_import.ORIGIN_PROPERTY in obj:
            return tuple(float(v) for v in obj[scan_import.ORIGIN_PROPERTY])
    return None


def resolve_origin(mode, scene):
    """The ``origin`` argument of read_scan for an ORIGIN_ITEMS mode."""
    if mode == "NONE":
        return (0.0, 0.0, 0.0)
    if mode == "SCENE":
        return scene_scan_origin(scene)
    return None


def _set_status(context, text):
    workspace = getattr(context, "workspace", None)
    if workspace is not None:
        workspace.status_text_set(text)


def read_scan_with_progress(context, paths, units, origin):
    """read_scan with the window manager's progress indicator and a status text."""
    from .. import core
    wm = context.window_manager
    wm.progress_begin(0, 1000)
    _set_status(context, "asiswalk: reading %d scan file(s)..." % len(paths))

    def progress(fraction, stage):
        wm.progress_update(int(max(0.0, min(1.0, fraction)) * 1000))
        return True

    try:
        return core.read_scan(paths, units=units, origin=origin, progress=progress)
    finally:
        wm.progress_end()
        _set_status(context, None)


class ASISWALK_OT_import_scan(bpy.types.Operator, ImportHelper):
    """Import laser scans (several registered scans merge into one point cloud)"""
    bl_idname = "asiswalk.import_scan"
    bl_label = "Import Scan"
    bl_options = {"REGISTER", "UNDO"}

    filename_ext = ".ply"
    filter_glob: StringProperty(default=";".join("*" + e for e in SCAN_EXTENSIONS),
                                options={"HIDDEN"})
    files: CollectionProperty(type=bpy.types.OperatorFileListElement,
                              options={"HIDDEN", "SKIP_SAVE"})
    directory: StringProperty(subtype="DIR_PATH", options={"HIDDEN", "SKIP_SAVE"})

    units: EnumProperty(name="Units", items=UNITS_ITEMS, default="auto")
    origin: EnumProperty(name="Origin", items=ORIGIN_ITEMS, default="SCENE")
    display_points: BoolProperty(
        name="Show Points", default=True,
        description="Add a Mesh to Points modifier so the points show in Object Mode and renders")
    point_radius: FloatProperty(name="Point Radius", default=0.01, min=0.0001, max=1.0,
                                subtype="DISTANCE", unit="LENGTH",
                                description="Radius of the displayed points, metres")

    def scan_paths(self):
        names = [f.name for f in self.files if f.name]
        if names:
            return [os.path.join(self.directory, n) for n in names]
        return [self.filepath] if self.filepath else []

    def execute(self, context):
        paths = self.scan_paths()
        if not paths:
            self.report({"ERROR"}, "Import Scan: no scan file selected")
            return {"CANCELLED"}
        try:
            cloud = read_scan_with_progress(context, paths, self.units,
                                            resolve_origin(self.origin, context.scene))
        except Exception as exc:  # noqa: BLE001 - asiswalk errors and bugs alike: one line
            return report_failure(self, "Import Scan", exc)
        collection = context.collection or context.scene.collection
        name = os.path.splitext(os.path.basename(paths[0]))[0] or "Scan"
        obj = scan_import.create_point_cloud_object(collection, cloud, name)
        if self.display_points:
            scan_import.add_point_display(obj, self.point_radius)
        for other in context.view_layer.objects:
            other.select_set(False)
        obj.select_set(True)
        context.view_layer.objects.active = obj
        origin = ", ".join("%.3f" % v for v in cloud.origin)
        self.report({"INFO"}, "Imported %d points from %d file(s) into \"%s\" "
                    "(local origin %s m; %d non-finite points dropped)"
                    % (len(cloud.positions), len(paths), obj.name, origin,
                       cloud.dropped_nonfinite))
        return {"FINISHED"}


CLASSES = (ASISWALK_OT_import_scan,)
