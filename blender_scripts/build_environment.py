"""Builds the environment model of a scan into a new .blend, headless, optionally with a
route and a Workbench preview PNG.

    blender -b --factory-startup -P blender_scripts/build_environment.py -- \
        --scan FILE [FILE ...] --out scene.blend [--render view.png] \
        [--start X,Y,Z --goal X,Y,Z] [--resolution WxH] [--overwrite]

The .blend holds the scan object, the collection "asiswalk environment <scan>" (walk
surfaces, navigation graph, tread boundaries; see asiswalk.blender.environment_display)
and, with --start/--goal (metres, local frame of the scan), the route collection. The
model is saved beside the .blend (<blend>_<scan>.asiswalk_env) so routes can be found
after reopening it.

Exit codes (the reason is one line on stderr, "build_environment: error: ..."):
0 done; 1 a scan could not be read or the model not built; 2 bad arguments; 3 an output
exists or cannot be written; 4 the preview render failed (the .blend is written);
5 unexpected internal error; 6 no route between start and goal (the .blend is written).
"""
import os
import sys
import types

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import import_scan as base  # noqa: E402  (arguments, output checks, exit codes)

EXIT_ROUTE = 6
base.PROG = "build_environment"


def _point(text, what):
    try:
        values = tuple(float(v) for v in text.split(","))
        if len(values) == 3:
            return values
    except ValueError:
        pass
    raise base.Failure(base.EXIT_USAGE, "%s: expected X,Y,Z in metres, got %r" % (what, text))


def parse_args(argv):
    p = base._Parser(prog="blender -b --factory-startup -P blender_scripts/build_environment.py --",
                     description="Build a scan's environment model into a .blend.")
    p.add_argument("--scan", nargs="+", required=True, metavar="FILE")
    p.add_argument("--out", required=True, metavar="BLEND")
    p.add_argument("--render", metavar="PNG")
    p.add_argument("--start", help="route start X,Y,Z (m)")
    p.add_argument("--goal", help="route goal X,Y,Z (m)")
    p.add_argument("--resolution", default="960x540")
    p.add_argument("--overwrite", action="store_true")
    args = p.parse_args(argv)
    if (args.start is None) != (args.goal is None):
        raise base.Failure(base.EXIT_USAGE, "--start and --goal go together")
    args.start_value = _point(args.start, "--start") if args.start else None
    args.goal_value = _point(args.goal, "--goal") if args.goal else None
    try:
        w, h = (int(v) for v in args.resolution.lower().split("x"))
        if not (16 <= w <= 8192 and 16 <= h <= 8192):
            raise ValueError
    except ValueError:
        raise base.Failure(base.EXIT_USAGE, "--resolution: expected WxH with 16..8192 pixels, "
                           "got %r" % args.resolution)
    args.resolution_value = (w, h)
    return args


def run(argv):
    args = parse_args(argv)
    out = base.check_output(args.out, args.overwrite, "--out")
    png = base.check_output(args.render, args.overwrite, "--render") if args.render else None
    import bpy
    bpy.ops.wm.read_factory_settings(use_empty=True)
    bpy.context.preferences.filepaths.save_version = 0   # no .blend1 beside the output
    try:
        asiswalk = base.import_asiswalk()
    except Exception as exc:  # the native module missing or not loadable
        raise base.Failure(base.EXIT_SCAN, "cannot load asiswalk: %s" % exc)
    asiswalk.register()
    from asiswalk.blender import environment_display as display
    from asiswalk.blender import operators_route, scan_import
    try:
        cloud = asiswalk.read_scan(args.scan)
    except asiswalk.AsiswalkError as exc:
        raise base.Failure(base.EXIT_SCAN, str(exc))
    scene = bpy.context.scene
    name = os.path.splitext(os.path.basename(args.scan[0]))[0] or "Scan"
    scan = scan_import.create_point_cloud_object(scene.collection, cloud, name)
    scan_import.add_point_display(scan)
    try:
        bpy.ops.wm.save_as_mainfile(filepath=out, check_existing=False)  # "//" paths work
    except RuntimeError as exc:
        raise base.Failure(base.EXIT_OUTPUT, "cannot write --out %s: %s"
                           % (out, str(exc).strip().splitlines()[-1]))
    try:
        model = asiswalk.build_environment(types.SimpleNamespace(
            positions=display.scan_positions(scan), origin=display.scan_origin(scan)))
        path = display.default_model_path(scan)
        model.save(bpy.path.abspath(path))
    except asiswalk.AsiswalkError as exc:
        raise base.Failure(base.EXIT_SCAN, str(exc))
    display.remember_model(scan, model, path)
    display.show_environment(scene, scan, model)
    c = model.summary()["counts"]
    print("asiswalk: %d walk surfaces, %d nodes, %d edges, %d flights, %d ramps"
          % (c["surfaces"], c["nodes"], c["edges"], c["flights"], c["ramps"]), flush=True)
    route, route_error = None, None
    if args.start_value is not None:
        try:
            route = asiswalk.find_route(model, args.start_value, args.goal_value)
            operators_route.show_route(scene, scan, model, route)
            print("asiswalk: route %.2f m among %d path(s)" % (route.path_length_m,
                                                              route.path_count), flush=True)
        except asiswalk.RouteError as exc:
            route_error = str(exc)
    render_error = None
    if png:
        try:
            display.render_environment_preview(
                scene, model, png, args.resolution_value,
                extra_lines=[route.positions] if route is not None else ())
        except (RuntimeError, ValueError) as exc:
            render_error = str(exc).strip().splitlines()[-1] if str(exc).strip() else repr(exc)
    bpy.ops.wm.save_mainfile()
    print("asiswalk: wrote %s" % out, flush=True)
    if route_error:
        raise base.Failure(EXIT_ROUTE, route_error)
    if render_error:
        raise base.Failure(base.EXIT_RENDER, "preview render to %s failed: %s"
                           % (png, render_error))
    return 0


if __name__ == "__main__":
    base.run = run
    base.main()
