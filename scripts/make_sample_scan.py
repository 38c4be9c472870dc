"""Writes assets/sample_scan.ply, the embedded sample scan, from the scanner simulator.

The scene is asiswalk.core.scenes.sample_building(): an L-shaped corridor with a 2 cm door
threshold and a dust bin, a 5 degree ramp, a landing and 8 steps (riser 0.16 m, tread
0.28 m). Five stations scan it at 0.25 degree steps with 2.5 mm range noise (seed 1); the
merged scan is thinned to the first raw point of each 3 cm cell (points stay raw, noisy
scanner points, not voxel centroids) so the file stays under 3 MB.

Output: binary little-endian PLY, vertex properties float x, y, z (metres, Z up) and
uchar station; one `comment station i x y z` line per scanner position.

    ASISWALK_NATIVE_DIR=build/pkg python scripts/make_sample_scan.py [-o assets/sample_scan.ply]
"""
from __future__ import annotations

import argparse
import os
import sys

import numpy as np

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "addon"))

from asiswalk.core import scenes  # noqa: E402
from asiswalk.core.scanner_sim import ScanOptions, simulate_scan  # noqa: E402

THIN_CELL = 0.03  # metres


def make_sample():
    scene = scenes.sample_building()
    scan = simulate_scan(scene, options=ScanOptions(
        horizontal_step_deg=0.25, vertical_step_deg=0.25, max_elevation_deg=40.0,
        max_range=12.0, range_noise_sigma=0.0025, seed=1))
    keys = np.floor(scan.positions.astype(np.float64) / THIN_CELL).astype(np.int64)
    keys -= keys.min(axis=0)          # pack (kx, ky, kz) into one sortable 63-bit key
    packed = (keys[:, 0] << 42) | (keys[:, 1] << 21) | keys[:, 2]
    _, first = np.unique(packed, return_index=True)
    first.sort()   # keep scan order
    return scene, scan.positions[first], scan.station[first]


def write_ply(path, positions, station, stations):
    header = ["ply", "format binary_little_endian 1.0",
              "comment asiswalk sample scan: simulated by scripts/make_sample_scan.py",
              "comment units metres, Z up"]
    header += [f"comment station {i} {s[0]:.4f} {s[1]:.4f} {s[2]:.4f}"
               for i, s in enumerate(stations)]
    header += [f"element vertex {len(positions)}", "property float x", "property float y",
               "property float z", "property uchar station", "end_header"]
    rec = np.zeros(len(positions), dtype=[("x", "<f4"), ("y", "<f4"), ("z", "<f4"),
                                          ("station", "u1")])
    rec["x"], rec["y"], rec["z"] = positions[:, 0], positions[:, 1], positions[:, 2]
    rec["station"] = station.astype(np.uint8)
    with open(path, "wb") as f:
        f.write(("\n".join(header) + "\n").encode("ascii"))
        f.write(rec.tobytes())


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("-o", "--output", default=os.path.join(
        os.path.dirname(os.path.abspath(__file__)), "..", "assets", "sample_scan.ply"))
    args = ap.parse_args(argv)
    scene, pos, st = make_sample()
    write_ply(args.output, pos, st, scene.stations)
    print(f"{args.output}: {len(pos)} points, {os.path.getsize(args.output) / 1e6:.2f} MB")


if __name__ == "__main__":
    main()
