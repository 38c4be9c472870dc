"""Find Route: start/goal empties and the thin operator over ``asiswalk.core.find_route``
(method §4.2) on the environment built for a scan; the sidebar panel with the options.

The chosen path, its ranked alternatives and the smoothed pelvis trajectory S^O are
drawn as curves in the collection "asiswalk route <scan>" (replaced on each run); each
path curve carries its costs as custom properties (``asiswalk_weighted_cost``,
``asiswalk_length_m``, ``asiswalk_narrow_length_m``, ``asiswalk_cost`` = [d_i, b_i]).
"""

import bpy
import numpy as np
from bpy.props import (BoolProperty, EnumProperty, FloatProperty, IntProperty,
                       PointerProperty)

from .reporting import report_failure
from . import environment_display as display

ROUTE_PREFIX = "asiswalk route "
START_NAME = "asiswalk start"
GOAL_NAME = "asiswalk goal"
PATH_BEVEL = 0.02         # m
TRAJECTORY_BEVEL = 0.01   # m


def _is_environment_scan(self, obj):
    return obj.type == "MESH" and display.SUMMARY_PROPERTY in obj


class ASISWALK_RouteSettings(bpy.types.PropertyGroup):
    scan: PointerProperty(type=bpy.types.Object, poll=_is_environment_scan, name="Scan",
                          description="Scan whose environment is used (default: the first "
                                      "scan with an environment)")
    start: PointerProperty(type=bpy.types.Object, name="Start",
                           description="Object whose location is the route's start")
    goal: PointerProperty(type=bpy.types.Object, name="Goal",
                          description="Object whose location is the route's goal")
    beta1: FloatProperty(name="Distance Weight", default=1.0, min=0.0, max=1.0,
                         description="β1: weight of the path length (Eq. 1)")
    beta2: FloatProperty(name="Narrowness Weight", default=0.0, min=0.0, max=1.0,
                         description="β2: weight of the metres walked in narrow places (Eq. 1)")
    step_free: BoolProperty(name="Step-Free", default=False,
                            description="No stairs and no step above a sill")
    max_slope_deg: FloatProperty(name="Max Slope", default=90.0, min=0.0, max=90.0,
                                 description="Nodes steeper than this are excluded, degrees")
    min_clear_width_m: FloatProperty(name="Min Clear Width", default=0.0, min=0.0, max=10.0,
                                     subtype="DISTANCE", unit="LENGTH",
                                     description="Nodes narrower than this are excluded, m")
    k_alternatives: IntProperty(name="Alternatives", default=3, min=0, max=99,
                                description="Ranked alternatives drawn besides the chosen path")

    def route_options(self):
        from ..core.route import RouteOptions
        return RouteOptions(beta=(self.beta1, self.beta2), step_free=self.step_free,
                            max_slope_deg=self.max_slope_deg,
                            min_clear_width_m=self.min_clear_width_m,
                            k_alternatives=self.k_alternatives)


def route_scan(scene):
    """The scan whose environment routes use: the settings' scan, else the first one."""
    settings = scene.asiswalk_route
    if settings.scan is not None and display.SUMMARY_PROPERTY in settings.scan:
        return settings.scan
    scans = display.environment_scans(scene)
    return scans[0] if scans else None


class ASISWALK_OT_add_route_point(bpy.types.Operator):
    """Add an empty at the 3D cursor as the route's start or goal (drag it where you want)"""
    bl_idname = "asiswalk.add_route_point"
    bl_label = "Add Route Point"
    bl_options = {"REGISTER", "UNDO"}

    which: EnumProperty(items=(("START", "Start", "The route's start"),
                               ("GOAL", "Goal", "The route's goal")), name="Which")

    def execute(self, context):
        start = self.which == "START"
        obj = bpy.data.objects.new(START_NAME if start else GOAL_NAME, None)
        obj.empty_display_type = "SINGLE_ARROW" if start else "CONE"
        obj.empty_display_size = 0.5
        obj.location = context.scene.cursor.location
        (context.collection or context.scene.collection).objects.link(obj)
        settings = context.scene.asiswalk_route
        if start:
            settings.start = obj
        else:
            settings.goal = obj
        for other in context.view_layer.objects:
            other.select_set(False)
        obj.select_set(True)
        context.view_layer.objects.active = obj
        return {"FINISHED"}


def _curve_object(collection, name, points, bevel, props):
    curve = display.poly_curve(name, [points], cyclic=False, bevel=bevel)
    obj = bpy.data.objects.new(name, curve)
    for key, value in props.items():
        obj[key] = value
    collection.objects.link(obj)
    return obj


def _path_props(path):
    return {"asiswalk_weighted_cost": float(path.weighted_cost),
            "asiswalk_length_m": float(path.length_m),
            "asiswalk_narrow_length_m": float(path.narrow_length_m),
            "asiswalk_cost": [float(c) for c in path.cost]}


def show_route(scene, scan, model, route):
    """The collection "asiswalk route <scan>" with the chosen path ("route path"), the
    alternatives ("route alternative N") and the trajectory ("route trajectory")."""
    from ..core.route import RoutePath
    name = ROUTE_PREFIX + scan.name
    display.remove_collection(name)
    collection = bpy.data.collections.new(name)
    scene.collection.children.link(collection)
    best = RoutePath(nodes=route.path, cost=route.cost, length_m=route.path_length_m,
                     narrow_length_m=route.narrow_length_m, weighted_cost=route.weighted_cost)
    chosen = _curve_object(collection, "route path (cost %.2f)" % best.weighted_cost,
                           best.points(model), PATH_BEVEL, _path_props(best))
    chosen["asiswalk_rank"] = 0
    for n, alt in enumerate(route.alternatives, start=1):
        obj = _curve_object(collection, "route alternative %d (cost %.2f)"
                            % (n, alt.weighted_cost), alt.points(model), PATH_BEVEL / 2,
                            _path_props(alt))
        obj["asiswalk_rank"] = n
        obj.hide_render = True   # the render shows the choice; the viewport shows all
    if len(route.positions) >= 2:
        traj = _curve_object(collection, "route trajectory", route.positions, TRAJECTORY_BEVEL,
                             {"asiswalk_length_m": float(route.length_m),
                              "asiswalk_min_clearance_m": float(route.min_clearance_m)})
        traj["asiswalk_tight_samples"] = int(route.tight_samples)
    collection["asiswalk_path_count"] = int(route.path_count)
    collection["asiswalk_method"] = str(route.method)
    return collection


class ASISWALK_OT_find_route(bpy.types.Operator):
    """Find the walking route from the start to the goal object on the scan's environment"""
    bl_idname = "asiswalk.find_route"
    bl_label = "Find Route"
    bl_options = {"REGISTER", "UNDO"}

    def execute(self, context):
        from ..core.route import find_route
        scene = context.scene
        settings = scene.asiswalk_route
        scan = route_scan(scene)
        if scan is None:
            self.report({"ERROR"}, "Find Route: no scan with an environment; run Build "
                        "Environment on an imported scan first")
            return {"CANCELLED"}
        if settings.start is None or settings.goal is None:
            self.report({"ERROR"}, "Find Route: set a start and a goal object (Add Start, "
                        "Add Goal)")
            return {"CANCELLED"}
        try:
            model = display.model_for(scan)
            if model is None:
                self.report({"ERROR"}, "Find Route: the environment of %r is not in memory "
                            "and was not saved; run Build Environment again" % scan.name)
                return {"CANCELLED"}
            start = np.array(settings.start.matrix_world.translation, dtype=np.float64)
            goal = np.array(settings.goal.matrix_world.translation, dtype=np.float64)
            route = find_route(model, start, goal, settings.route_options())
        except Exception as exc:  # noqa: BLE001 - asiswalk errors and bugs alike: one line
            return report_failure(self, "Find Route", exc)
        collection = show_route(scene, scan, model, route)
        self.report({"INFO"}, "Route of %.2f m (cost %.2f) among %d path(s), %d alternative(s) "
                    "in \"%s\"" % (route.path_length_m, route.weighted_cost, route.path_count,
                                   len(route.alternatives), collection.name))
        return {"FINISHED"}


class ASISWALK_PT_route(bpy.types.Panel):
    bl_idname = "ASISWALK_PT_route"
    bl_label = "Route"
    bl_space_type = "VIEW_3D"
    bl_region_type = "UI"
    bl_category = "asiswalk"

    def draw(self, context):
        layout = self.layout
        settings = context.scene.asiswalk_route
        layout.prop(settings, "scan")
        for prop, which, text in (("start", "START", "Add Start"), ("goal", "GOAL", "Add Goal")):
            row = layout.row(align=True)
            row.prop(settings, prop)
            row.operator(ASISWALK_OT_add_route_point.bl_idname, text=text,
                         icon="EMPTY_ARROWS").which = which
        col = layout.column(align=True)
        col.prop(settings, "beta1")
        col.prop(settings, "beta2")
        col.prop(settings, "step_free")
        col.prop(settings, "max_slope_deg")
        col.prop(settings, "min_clear_width_m")
        col.prop(settings, "k_alternatives")
        layout.operator(ASISWALK_OT_find_route.bl_idname, icon="TRACKING")
        scan = route_scan(context.scene)
        routes = bpy.data.collections.get(ROUTE_PREFIX + scan.name) if scan else None
        if routes is None:
            return
        box = layout.box().column(align=True)
        for obj in sorted(routes.objects, key=lambda o: o.get("asiswalk_rank", 999)):
            if "asiswalk_weighted_cost" in obj:
                box.label(text="%s: %.2f m" % (obj.name, obj["asiswalk_length_m"]))


def register_properties():
    bpy.utils.register_class(ASISWALK_RouteSettings)
    bpy.types.Scene.asiswalk_route = PointerProperty(type=ASISWALK_RouteSettings)


def unregister_properties():
    del bpy.types.Scene.asiswalk_route
    bpy.utils.unregister_class(ASISWALK_RouteSettings)


CLASSES = (ASISWALK_OT_add_route_point, ASISWALK_OT_find_route, ASISWALK_PT_route)
