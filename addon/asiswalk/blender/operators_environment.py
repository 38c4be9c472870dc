"""Build Environment: the thin operator over ``asiswalk.core.build_environment`` on an
imported scan, and the sidebar panel listing the model's surfaces, flights and ramps."""
import os
import threading
import types

import bpy
from bpy.app.handlers import persistent
from bpy.props import BoolProperty, FloatProperty

from ..core.errors import AsiswalkError
from .reporting import report_failure
from . import environment_display as display
from . import scan_import


def _set_status(context, text):
    workspace = getattr(context, "workspace", None)
    if workspace is not None:
        workspace.status_text_set(text)


def is_scan(obj):
    return obj is not None and obj.type == "MESH" and scan_import.ORIGIN_PROPERTY in obj


def build_with_progress(context, scan_object, options=None):
    """build_environment on the scan's world positions with its origin, showing progress."""
    from ..core.environment import build_environment
    wm = context.window_manager
    cloud = types.SimpleNamespace(positions=display.scan_positions(scan_object),
                                  origin=display.scan_origin(scan_object))
    wm.progress_begin(0, 1000)
    _set_status(context, "asiswalk: building the environment of %s..." % scan_object.name)

    def progress(fraction, stage):
        wm.progress_update(int(max(0.0, min(1.0, fraction)) * 1000))
        _set_status(context, "asiswalk: environment of %s: %s %d%%"
                    % (scan_object.name, stage, int(fraction * 100)))
        return True

    try:
        return build_environment(cloud, options, progress)
    finally:
        wm.progress_end()
        _set_status(context, None)


class BuildJob:
    """build_environment of a scan on a worker thread (the native build releases the GIL),
    so the UI stays live: the modal operator polls ``fraction``/``stage`` on a timer and
    ``cancel()`` makes the next progress call return False (CancelledError)."""

    def __init__(self, scan_object, options=None):
        self.scan_name = scan_object.name
        self.cloud = types.SimpleNamespace(positions=display.scan_positions(scan_object),
                                           origin=display.scan_origin(scan_object))
        self.options = options
        self.fraction, self.stage = 0.0, "starting"
        self.model, self.error = None, None
        self._cancel = False
        self.thread = threading.Thread(target=self._run, name="asiswalk environment",
                                       daemon=True)

    def _progress(self, fraction, stage):
        self.fraction, self.stage = float(fraction), str(stage)
        return not self._cancel

    def _run(self):
        from ..core.environment import build_environment
        try:
            self.model = build_environment(self.cloud, self.options, self._progress)
        except BaseException as exc:  # noqa: BLE001 - handed to the main thread
            self.error = exc

    def start(self):
        self.thread.start()
        return self

    def cancel(self):
        self._cancel = True

    @property
    def done(self):
        return not self.thread.is_alive()


class ASISWALK_OT_build_environment(bpy.types.Operator):
    """Build the environment model (walk surfaces, stairs, ramps, navigation graph) of the
    active scan and show it in a collection "asiswalk environment <scan>\""""
    bl_idname = "asiswalk.build_environment"
    bl_label = "Build Environment"
    bl_options = {"REGISTER", "UNDO"}

    save_model: BoolProperty(
        name="Save Model", default=True,
        description="Save the model in a folder beside the .blend (when the .blend is saved) "
                    "so routes can be found after reopening it")
    point_radius: FloatProperty(name="Point Radius", default=0.015, min=0.0001, max=1.0,
                                subtype="DISTANCE", unit="LENGTH",
                                description="Radius of the displayed walk-surface points, m")

    @classmethod
    def poll(cls, context):
        return is_scan(context.active_object)

    def _check(self, context):
        scan = context.active_object
        if not is_scan(scan):
            self.report({"ERROR"}, "Build Environment: the active object is not an imported scan")
            return None
        if len(scan.data.vertices) == 0:
            self.report({"ERROR"}, "Build Environment: scan %r has no points" % scan.name)
            return None
        return scan

    def execute(self, context):
        scan = self._check(context)
        if scan is None:
            return {"CANCELLED"}
        try:
            model = build_with_progress(context, scan)
        except Exception as exc:  # noqa: BLE001 - asiswalk errors and bugs alike: one line
            return report_failure(self, "Build Environment", exc)
        return self._finish(context, scan, model)

    # Interactive: the build runs on a thread, progress on a timer, Esc cancels.
    def invoke(self, context, event):
        if bpy.app.background or context.window is None:
            return self.execute(context)
        scan = self._check(context)
        if scan is None:
            return {"CANCELLED"}
        self._job = BuildJob(scan).start()
        wm = context.window_manager
        wm.progress_begin(0, 1000)
        self._timer = wm.event_timer_add(0.1, window=context.window)
        wm.modal_handler_add(self)
        return {"RUNNING_MODAL"}

    def _end_modal(self, context):
        wm = context.window_manager
        wm.event_timer_remove(self._timer)
        wm.progress_end()
        _set_status(context, None)

    def modal(self, context, event):
        job = self._job
        if event.type == "ESC":
            job.cancel()
        if event.type != "TIMER":
            return {"PASS_THROUGH"}
        if not job.done:
            context.window_manager.progress_update(int(max(0.0, min(1.0, job.fraction)) * 1000))
            _set_status(context, "asiswalk: environment of %s: %s %d%% (Esc cancels)"
                        % (job.scan_name, job.stage, int(job.fraction * 100)))
            return {"RUNNING_MODAL"}
        self._end_modal(context)
        scan = bpy.data.objects.get(job.scan_name)
        if isinstance(job.error, AsiswalkError):
            self.report({"ERROR"}, str(job.error))
            return {"CANCELLED"}
        if job.error is not None:
            self.report({"ERROR"}, "Build Environment failed unexpectedly (%s: %s)"
                        % (type(job.error).__name__, job.error))
            return {"CANCELLED"}
        if scan is None:
            self.report({"ERROR"}, "Build Environment: scan %r was removed during the build"
                        % job.scan_name)
            return {"CANCELLED"}
        return self._finish(context, scan, job.model)

    def _finish(self, context, scan, model):
        try:
            path = display.default_model_path(scan) if self.save_model else ""
            if path:
                model.save(bpy.path.abspath(path))
        except Exception as exc:  # noqa: BLE001 - asiswalk errors and bugs alike: one line
            return report_failure(self, "Build Environment", exc)
        display.remember_model(scan, model, path)
        collection = display.show_environment(context.scene, scan, model, self.point_radius)
        counts = model.summary()["counts"]
        self.report({"INFO"}, "Environment of \"%s\": %d walk surfaces, %d nodes, %d edges, "
                    "%d stair flights, %d ramps in \"%s\"%s"
                    % (scan.name, counts["surfaces"], counts["nodes"], counts["edges"],
                       counts["flights"], counts["ramps"], collection.name,
                       "; model saved to %s" % path if path else ""))
        return {"FINISHED"}


def draw_summary(layout, summary):
    """Labels for a model summary: counts, flights and ramps with their dimensions."""
    counts = summary["counts"]
    col = layout.column(align=True)
    col.label(text="%d walk surfaces, %d points" % (counts["surfaces"], counts["walk_points"]))
    col.label(text="Graph: %d nodes, %d edges, %d part(s)"
              % (counts["nodes"], counts["edges"], counts["graph_components"]))
    for m, f in enumerate(summary["flights"], start=1):
        box = layout.box().column(align=True)
        risers = f["riser_heights_m"]
        box.label(text="Flight %d: %d steps, width %.2f m" % (m, f["step_count"], f["width_m"]),
                  icon="MOD_ARRAY")
        box.label(text="Rise %.2f m, run %.2f m" % (f["rise_m"], f["run_m"]))
        if risers:
            box.label(text="Risers %.3f-%.3f m" % (min(risers), max(risers)))
        treads = f["tread_depths_m"]
        if treads:
            box.label(text="Treads %.3f-%.3f m" % (min(treads), max(treads)))
    for m, r in enumerate(summary["ramps"], start=1):
        box = layout.box().column(align=True)
        box.label(text="Ramp %d: %.1f\u00b0, width %.2f m" % (m, r["angle_deg"], r["width_m"]),
                  icon="IPO_LINEAR")
        box.label(text="Length %.2f m, rise %.2f m" % (r["length_m"], r["rise_m"]))
    if not summary["flights"] and not summary["ramps"]:
        layout.label(text="No stairs or ramps found")


class ASISWALK_PT_environment(bpy.types.Panel):
    bl_idname = "ASISWALK_PT_environment"
    bl_label = "Environment"
    bl_space_type = "VIEW_3D"
    bl_region_type = "UI"
    bl_category = "asiswalk"

    def draw(self, context):
        layout = self.layout
        layout.operator(ASISWALK_OT_build_environment.bl_idname, icon="MOD_BUILD")
        obj = context.active_object
        summary = display.summary_of(obj) if is_scan(obj) else None
        if summary is None:
            scans = display.environment_scans(context.scene)
            obj = scans[0] if scans else None
            summary = display.summary_of(obj)
        if summary is None:
            return
        layout.label(text=obj.name, icon="OUTLINER_COLLECTION")
        draw_summary(layout, summary)
        path = obj.get(display.MODEL_PATH_PROPERTY)
        if path:
            layout.label(text="Model: " + os.path.basename(path))


@persistent
def _forget_models(*_args):
    display.forget_models()   # another .blend: its scans' models come from their folders


def register_extra():
    bpy.app.handlers.load_post.append(_forget_models)


def unregister_extra():
    if _forget_models in bpy.app.handlers.load_post:
        bpy.app.handlers.load_post.remove(_forget_models)


CLASSES = (ASISWALK_OT_build_environment, ASISWALK_PT_environment)
