"""Importing a scan into Blender, end to end: asiswalk's Import Scan vs Blender's own PLY importer.

    blender -b --factory-startup -P bench/bench_blender_import.py -- --points 10000000

Writes a binary little-endian PLY (x y z float32, red green blue uchar: 15 bytes a
point) to a temporary folder and times, in this one Blender process on the same
file: (1) asiswalk: ``bpy.ops.asiswalk.import_scan`` (native read + bulk mesh
creation + points display modifier) and the depsgraph update that follows;
(2) Blender's own importer (``import_mesh.ply`` in 3.x, ``wm.ply_import`` in 4.x+)
and the same update. Blender 3.4's importer is pure Python: when a 1 M-point
trial says the full file would take longer than --peer-limit seconds, it is
timed on the 1 M-point file and its rate is given instead (the output says so).
"""
import argparse
import os
import shutil
import sys
import tempfile
import time

import numpy as np

import bpy

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))


def write_ply(path, n, seed=1):
    rng = np.random.default_rng(seed)
    rows = np.empty(n, dtype=[("x", "<f4"), ("y", "<f4"), ("z", "<f4"),
                              ("red", "u1"), ("green", "u1"), ("blue", "u1")])
    block = 1 << 22
    for start in range(0, n, block):
        m = min(block, n - start)
        rows["x"][start:start + m] = rng.uniform(0, 60, m)
        rows["y"][start:start + m] = rng.uniform(0, 30, m)
        rows["z"][start:start + m] = rng.uniform(0, 3, m)
        rows["red"][start:start + m] = rng.integers(0, 256, m)
        rows["green"][start:start + m] = rng.integers(0, 256, m)
        rows["blue"][start:start + m] = rng.integers(0, 256, m)
    header = ("ply\nformat binary_little_endian 1.0\nelement vertex %d\n"
              "property float x\nproperty float y\nproperty float z\n"
              "property uchar red\nproperty uchar green\nproperty uchar blue\nend_header\n" % n)
    with open(path, "wb") as f:
        f.write(header.encode("ascii"))
        f.write(rows.tobytes())
    return os.path.getsize(path)


def clear_scene():
    for obj in list(bpy.data.objects):
        bpy.data.objects.remove(obj)
    for mesh in list(bpy.data.meshes):
        bpy.data.meshes.remove(mesh)


LAST_CPU = [0.0]


def timed(fn):
    """Wall seconds and vertex count of fn + the depsgraph update; the process CPU
    seconds (all threads) go to LAST_CPU: on a shared machine wall time counts others."""
    clear_scene()
    start, cpu = time.perf_counter(), time.process_time()
    fn()
    bpy.context.view_layer.update()   # what the user waits for before the first redraw
    seconds = time.perf_counter() - start
    LAST_CPU[0] = time.process_time() - cpu
    counts = [len(o.data.vertices) for o in bpy.data.objects if o.type == "MESH"]
    return seconds, sum(counts)


def blender_ply_importer():
    if bpy.app.version >= (3, 6, 0):                # the C++ importer (3.6+)
        return "bpy.ops.wm.ply_import", lambda p: bpy.ops.wm.ply_import(filepath=p)
    import addon_utils
    addon_utils.enable("io_mesh_ply", default_set=True)
    return "bpy.ops.import_mesh.ply", lambda p: bpy.ops.import_mesh.ply(filepath=p)


def main():
    argv = sys.argv[sys.argv.index("--") + 1:] if "--" in sys.argv else []
    parser = argparse.ArgumentParser(prog="bench_blender_import.py")
    parser.add_argument("--points", type=int, default=10_000_000)
    parser.add_argument("--peer-limit", type=float, default=180.0,
                        help="longest wait for Blender's importer on the full file, seconds")
    args = parser.parse_args(argv)

    try:
        import asiswalk
    except ImportError:
        sys.path.insert(0, os.path.join(ROOT, "addon"))
        import asiswalk
    asiswalk.register()
    from asiswalk.blender import scan_import

    folder = tempfile.mkdtemp(prefix="asiswalk_bench_")
    try:
        big = os.path.join(folder, "scan_%d.ply" % args.points)
        size = write_ply(big, args.points)
        print("Blender %s; %d points, %.0f MB binary PLY (xyz float, rgb uchar); "
              "load average %.1f on %d cores" % (bpy.app.version_string, args.points,
                                                size / 1e6, os.getloadavg()[0], os.cpu_count()),
              flush=True)

        # the stages one by one, then the operator end to end
        clear_scene()
        clock = time.perf_counter
        t0 = clock()
        cloud = asiswalk.read_scan([big])
        t1 = clock()
        obj = scan_import.create_point_cloud_object(bpy.context.scene.collection, cloud, "scan")
        t2 = clock()
        bpy.context.view_layer.update()
        t3 = clock()
        scan_import.add_point_display(obj)
        bpy.context.view_layer.update()
        t4 = clock()
        del cloud, obj
        print("  stages: read_scan %.2f s (%.0f MB/s); mesh + attributes (foreach_set) %.2f s; "
              "depsgraph update %.2f s; points display (Mesh to Points) + update %.2f s"
              % (t1 - t0, size / (t1 - t0) / 1e6, t2 - t1, t3 - t2, t4 - t3), flush=True)
        op_s, op_n = timed(lambda: bpy.ops.asiswalk.import_scan(filepath=big, origin="AUTO"))
        assert op_n == args.points, op_n
        print("asiswalk Import Scan (bpy.ops.asiswalk.import_scan), end to end: %.2f s "
              "(%.1f M points/s; process CPU %.2f s)"
              % (op_s, args.points / op_s / 1e6, LAST_CPU[0]), flush=True)

        name, importer = blender_ply_importer()
        small_n = min(1_000_000, args.points)
        small = os.path.join(folder, "scan_%d.ply" % small_n)
        write_ply(small, small_n)
        trial_s, trial_n = timed(lambda: importer(small))
        trial_cpu = LAST_CPU[0]
        projected = trial_s * args.points / small_n
        if small_n == args.points or projected <= args.peer_limit:
            peer_s, peer_n = (trial_s, trial_n) if small_n == args.points else \
                timed(lambda: importer(big))
            print("Blender's importer %s, end to end: %.2f s (%.2f M points/s)  [%d points]"
                  % (name, peer_s, peer_n / peer_s / 1e6, peer_n), flush=True)
            print("asiswalk is %.1fx faster" % (peer_s / op_s))
        else:
            rate = trial_n / trial_s
            print("Blender's importer %s: %.2f s on a %d-point subset (%.3f M points/s; "
                  "process CPU %.2f s); the full file would take about %.0f s "
                  "(> --peer-limit %.0f s), not run"
                  % (name, trial_s, trial_n, rate / 1e6, trial_cpu, projected, args.peer_limit))
            print("asiswalk is about %.0fx faster (by rate)" % (projected / op_s))
    finally:
        shutil.rmtree(folder, ignore_errors=True)
    sys.stdout.flush()
    os._exit(0)


main()
