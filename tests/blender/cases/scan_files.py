"""Writes small scan files with known content for the Blender import tests."""
import numpy as np


def write_ply(path, positions, colors=None, normals=None, intensity=None, dtype="<f4"):
    """A binary little-endian PLY with x y z (float, or double with dtype "<f8")
    [nx ny nz] [red green blue] [intensity]."""
    kind = {"<f4": "float", "<f8": "double"}[dtype]
    fields = [("x", dtype), ("y", dtype), ("z", dtype)]
    header = ["ply", "format binary_little_endian 1.0", "element vertex %d" % len(positions),
              "property %s x" % kind, "property %s y" % kind, "property %s z" % kind]
    if normals is not None:
        fields += [("nx", "<f4"), ("ny", "<f4"), ("nz", "<f4")]
        header += ["property float nx", "property float ny", "property float nz"]
    if colors is not None:
        fields += [("red", "u1"), ("green", "u1"), ("blue", "u1")]
        header += ["property uchar red", "property uchar green", "property uchar blue"]
    if intensity is not None:
        fields += [("intensity", "<f4")]
        header += ["property float intensity"]
    header.append("end_header")
    rows = np.zeros(len(positions), dtype=fields)
    rows["x"], rows["y"], rows["z"] = np.asarray(positions, dtype=np.float64).T
    if normals is not None:
        rows["nx"], rows["ny"], rows["nz"] = np.asarray(normals).T
    if colors is not None:
        rows["red"], rows["green"], rows["blue"] = np.asarray(colors).T
    if intensity is not None:
        rows["intensity"] = intensity
    with open(path, "wb") as f:
        f.write(("\n".join(header) + "\n").encode("ascii"))
        f.write(rows.tobytes())
    return path


def stairs_scan(n=3000, seed=0):
    """Points of a 6 m corridor: 2 m level floor, 8 steps (0.17 m rise, 0.25 m going)
    up to a landing; returns positions (n,3), colours (n,3) uint8, normals, intensity."""
    rng = np.random.default_rng(seed)
    x = rng.uniform(0.0, 6.0, n)
    y = rng.uniform(0.0, 1.5, n)
    step = np.clip(np.floor((x - 2.0) / 0.25) + 1, 0, 8)
    z = np.where(x < 2.0, 0.0, step * 0.17)
    positions = np.stack([x, y, z], axis=1)
    colors = np.stack([x / 6 * 255, y / 1.5 * 255, np.full(n, 40.0)], axis=1).astype(np.uint8)
    normals = np.tile(np.array([0.0, 0.0, 1.0], dtype=np.float32), (n, 1))
    intensity = rng.uniform(0.0, 1.0, n).astype(np.float32)
    return positions, colors, normals, intensity
