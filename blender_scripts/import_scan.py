"""Imports laser scans into a new .blend, headless, and optionally renders a preview PNG.

    blender -b --factory-startup -P blender_scripts/import_scan.py -- \
        --scan FILE [FILE ...] --out scene.blend [--render preview.png] \
        [--units auto|m|ft|us-ft] [--origin auto|none|X,Y,Z] [--radius M] \
        [--resolution WxH] [--cutaway M] [--name NAME] [--overwrite]

Several FILEs are registered scans of one site and merge into one point cloud
object. The .blend holds an empty scene with that object (vertex-only mesh with
its attributes, a "Mesh to Points" modifier to show it, custom property
``asiswalk_origin`` = the local origin: georeferenced = vertex + origin) and,
with --render, the preview camera.

Existing outputs are never replaced unless --overwrite is given: a .blend may
hold someone's work. Both outputs are checked before anything is read.

Exit codes (the reason is one line on stderr, "import_scan: error: ..."):
0 done; 1 a scan could not be read (missing, unreadable or malformed: the
message names the file and the problem); 2 bad arguments; 3 an output exists
or cannot be written; 4 the preview render failed (the .blend is written);
5 unexpected internal error (set ASISWALK_DEBUG=1 for the traceback).
"""
import argparse
import os
import sys
import time

EXIT_SCAN, EXIT_USAGE, EXIT_OUTPUT, EXIT_RENDER, EXIT_INTERNAL = 1, 2, 3, 4, 5
PROG = "import_scan"


class Failure(Exception):
    def __init__(self, code, message):
        super().__init__(message)
        self.code = code


class _Parser(argparse.ArgumentParser):
    def error(self, message):  # one line, not argparse's usage block
        raise Failure(EXIT_USAGE, message + " (see --help)")


def parse_args(argv):
    p = _Parser(prog="blender -b --factory-startup -P blender_scripts/import_scan.py --",
                description="Import laser scans into a .blend (and render a preview PNG).")
    p.add_argument("--scan", nargs="+", required=True, metavar="FILE",
                   help="scan files (.ply .pcd .xyz .pts .txt .csv .las .laz .e57); several merge")
    p.add_argument("--out", required=True, metavar="BLEND", help="the .blend to write")
    p.add_argument("--render", metavar="PNG", help="also render a Workbench preview to this PNG")
    p.add_argument("--units", default="auto", choices=("auto", "m", "ft", "us-ft"),
                   help="input units (default: what the file says, else metres)")
    p.add_argument("--origin", default="auto",
                   help="local origin: auto (default), none, or X,Y,Z in metres")
    p.add_argument("--radius", type=float, default=0.01,
                   help="radius of the displayed points in the .blend, metres (default 0.01)")
    p.add_argument("--resolution", default="960x540", help="preview size WxH (default 960x540)")
    p.add_argument("--cutaway", type=float, metavar="M",
                   help="preview only what is less than M metres above the local floor "
                        "(walls cut away so floors, ramps and stairs show)")
    p.add_argument("--name", help="object name (default: the first file's name)")
    p.add_argument("--overwrite", action="store_true", help="replace existing outputs")
    args = p.parse_args(argv)
    args.origin_value = _parse_origin(args.origin)
    try:
        w, h = (int(v) for v in args.resolution.lower().split("x"))
        if not (16 <= w <= 8192 and 16 <= h <= 8192):
            raise ValueError
    except ValueError:
        raise Failure(EXIT_USAGE, "--resolution: expected WxH with 16..8192 pixels, got %r"
                      % args.resolution)
    args.resolution_value = (w, h)
    if args.cutaway is not None and not args.cutaway > 0:
        raise Failure(EXIT_USAGE, "--cutaway: must be > 0 metres, got %r" % args.cutaway)
    if not args.radius > 0:
        raise Failure(EXIT_USAGE, "--radius: must be > 0 metres, got %r" % args.radius)
    return args


def _parse_origin(text):
    if text == "auto":
        return None
    if text == "none":
        return (0.0, 0.0, 0.0)
    try:
        values = tuple(float(v) for v in text.split(","))
        if len(values) == 3:
            return values
    except ValueError:
        pass
    raise Failure(EXIT_USAGE, "--origin: expected auto, none or X,Y,Z, got %r" % text)


def check_output(path, overwrite, what):
    path = os.path.abspath(path)
    if os.path.isdir(path):
        raise Failure(EXIT_OUTPUT, "%s %s is a directory" % (what, path))
    if os.path.exists(path) and not overwrite:
        raise Failure(EXIT_OUTPUT, "%s %s exists; pass --overwrite to replace it" % (what, path))
    folder = os.path.dirname(path)
    try:
        os.makedirs(folder, exist_ok=True)
    except OSError as exc:
        raise Failure(EXIT_OUTPUT, "cannot create the folder of %s %s: %s"
                      % (what, path, exc.strerror))
    if not os.access(folder, os.W_OK):
        raise Failure(EXIT_OUTPUT, "%s %s: folder %s is not writable" % (what, path, folder))
    return path


def import_asiswalk():
    """This checkout's asiswalk, even when a user add-on link points at another one."""
    sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
    from checkout_addon import import_checkout_asiswalk
    return import_checkout_asiswalk()


def run(argv):
    args = parse_args(argv)
    out = check_output(args.out, args.overwrite, "--out")
    png = check_output(args.render, args.overwrite, "--render") if args.render else None
    if png and os.path.splitext(png)[1].lower() != ".png":
        raise Failure(EXIT_USAGE, "--render: expected a .png path, got %s" % png)

    import bpy
    bpy.ops.wm.read_factory_settings(use_empty=True)
    try:
        asiswalk = import_asiswalk()
    except Exception as exc:  # the native module missing or not loadable
        raise Failure(EXIT_SCAN, "cannot load asiswalk: %s" % exc)
    asiswalk.register()
    from asiswalk.blender import scan_import, preview

    started = time.perf_counter()
    reported = [-1]

    def progress(fraction, stage):  # every 10 %, once a read takes more than a second
        tenth = int(fraction * 10)
        if tenth > reported[0] and time.perf_counter() - started > 1.0:
            reported[0] = tenth
            print("asiswalk: %s %3d%%" % (stage, tenth * 10), flush=True)
        return True

    try:
        cloud = asiswalk.read_scan(args.scan, units=args.units, origin=args.origin_value,
                                   progress=progress)
    except asiswalk.AsiswalkError as exc:
        raise Failure(EXIT_SCAN, str(exc))
    read_seconds = time.perf_counter() - started

    scene = bpy.context.scene
    name = args.name or os.path.splitext(os.path.basename(args.scan[0]))[0] or "Scan"
    obj = scan_import.create_point_cloud_object(scene.collection, cloud, name)
    scan_import.add_point_display(obj, args.radius)
    print("asiswalk: %d points from %d file(s) in %.2f s; local origin %s m; %d non-finite dropped"
          % (len(cloud.positions), len(args.scan), read_seconds,
             ", ".join("%.3f" % v for v in cloud.origin), cloud.dropped_nonfinite), flush=True)

    render_error = None
    if png:
        try:
            preview.render_preview(scene, obj, png, resolution=args.resolution_value,
                                   cutaway_height=args.cutaway)
        except (RuntimeError, ValueError) as exc:
            render_error = str(exc).strip().splitlines()[-1] if str(exc).strip() else repr(exc)
        else:
            if not os.path.isfile(png):
                render_error = "Blender wrote no image"

    try:
        bpy.ops.wm.save_as_mainfile(filepath=out, check_existing=False)
    except RuntimeError as exc:
        raise Failure(EXIT_OUTPUT, "cannot write --out %s: %s"
                      % (out, str(exc).strip().splitlines()[-1]))
    print("asiswalk: wrote %s" % out, flush=True)
    if render_error:
        raise Failure(EXIT_RENDER, "preview render to %s failed: %s" % (png, render_error))
    if png:
        print("asiswalk: wrote %s" % png, flush=True)
    return 0


def main():
    argv = sys.argv[sys.argv.index("--") + 1:] if "--" in sys.argv else []
    try:
        code = run(argv)
    except Failure as exc:
        sys.stderr.write("%s: error: %s\n" % (PROG, " ".join(str(exc).split())))
        code = exc.code
    except SystemExit as exc:  # --help
        code = exc.code if isinstance(exc.code, int) else 0
    except Exception as exc:  # noqa: BLE001 - one line, never a traceback (unless asked)
        if os.environ.get("ASISWALK_DEBUG"):
            import traceback
            traceback.print_exc()
        sys.stderr.write("%s: error: internal error: %s: %s\n"
                         % (PROG, type(exc).__name__, " ".join(str(exc).split())))
        code = EXIT_INTERNAL
    sys.stdout.flush()
    sys.stderr.flush()
    sys.exit(code)


if __name__ == "__main__":
    main()
