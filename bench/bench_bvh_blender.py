"""Benchmark: parse + FK of a 10,000-frame CMU-size BVH with asiswalk vs Blender's
own BVH importer (io_anim_bvh, bpy wheel) on the same file.

The clip is generated in a temporary directory (never in the repo) by repeating
the frames of ../shared/data/mocap/cmu_114_13_walk.bvh (311 frames, 31 joints +
7 End Sites, 120 Hz), each repeat moved on by the walk's own root travel so the
clip keeps walking forward.

Run:  ASISWALK_NATIVE_DIR=<build>/pkg .venv/bin/python bench/bench_bvh_blender.py [--frames N]
"""
import argparse
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "addon"))

import numpy as np  # noqa: E402

SOURCE = ROOT.parent / "shared" / "data" / "mocap" / "cmu_114_13_walk.bvh"


def make_clip(path, frames):
    text = SOURCE.read_text()
    head, motion = text.split("MOTION", 1)
    lines = [l for l in motion.strip().splitlines()[2:] if l.strip()]
    rows = np.array([[float(v) for v in l.split()] for l in lines])
    travel = rows[-1, :3] - rows[0, :3]
    travel[1] = 0.0  # keep the height
    out = []
    k = 0
    while len(out) < frames:
        block = rows.copy()
        block[:, :3] += k * travel
        out.extend(block)
        k += 1
    out = np.array(out[:frames])
    with open(path, "w") as f:
        f.write(head + "MOTION\nFrames: %d\nFrame Time: 0.0083333\n" % frames)
        for r in out:
            f.write(" ".join("%.5f" % v for v in r) + "\n")


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--frames", type=int, default=10000)
    ap.add_argument("--repeats", type=int, default=5)
    args = ap.parse_args()
    import asiswalk.core as core
    with tempfile.TemporaryDirectory() as tmp:
        path = Path(tmp) / "cmu_10k.bvh"
        make_clip(path, args.frames)
        size_mb = path.stat().st_size / 1e6
        best = float("inf")
        for _ in range(args.repeats):
            t0 = time.perf_counter()
            m = core.read_bvh(path)
            p = m.world_positions()
            best = min(best, time.perf_counter() - t0)
        print(f"file: {args.frames} frames x {len(m.names)} joints, {size_mb:.1f} MB")
        print(f"asiswalk read_bvh + FK (all frames, all joints): best of {args.repeats}: {best * 1000:.1f} ms "
              f"(positions {p.shape})")
        import bpy
        bpy.ops.wm.read_factory_settings(use_empty=True)
        t0 = time.perf_counter()
        bpy.ops.import_anim.bvh(filepath=str(path), global_scale=m.metres_per_unit, update_scene_fps=False,
                                update_scene_duration=False)
        t_import = time.perf_counter() - t0
        print(f"Blender {bpy.app.version_string} bpy.ops.import_anim.bvh (import only, no pose evaluation): "
              f"{t_import:.2f} s")
        print(f"speed-up: {t_import / best:.0f}x")


if __name__ == "__main__":
    main()
