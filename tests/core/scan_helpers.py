"""Independent parsers and writers for the scan tests (numpy/struct only, no asiswalk)."""
from __future__ import annotations

import struct

import numpy as np


def lzf_decompress(data: bytes, out_size: int) -> bytes:
    """liblzf's format, in plain Python (a second, independent decoder)."""
    out = bytearray()
    i, n = 0, len(data)
    while i < n:
        ctrl = data[i]
        i += 1
        if ctrl < 32:
            out += data[i:i + ctrl + 1]
            i += ctrl + 1
        else:
            length = ctrl >> 5
            if length == 7:
                length += data[i]
                i += 1
            ref = len(out) - ((ctrl & 0x1F) << 8) - data[i] - 1
            i += 1
            for _ in range(length + 2):
                out.append(out[ref])
                ref += 1
    assert len(out) == out_size
    return bytes(out)


def parse_pcd(path) -> np.ndarray:
    """(N, 3) float64 x, y, z of a PCD file (ascii, binary or binary_compressed)."""
    raw = open(path, "rb").read()
    header, pos = {}, 0
    while True:
        end = raw.index(b"\n", pos)
        line = raw[pos:end].decode().strip()
        pos = end + 1
        if not line or line.startswith("#"):
            continue
        key, *vals = line.split()
        header[key] = vals
        if key == "DATA":
            break
    names, sizes, types = header["FIELDS"], [int(s) for s in header["SIZE"]], header["TYPE"]
    counts = [int(c) for c in header.get("COUNT", ["1"] * len(names))]
    n = int(header["POINTS"][0])
    kinds = {("F", 4): "<f4", ("F", 8): "<f8", ("U", 1): "u1", ("U", 2): "<u2", ("U", 4): "<u4",
             ("I", 1): "i1", ("I", 2): "<i2", ("I", 4): "<i4"}
    dtype = np.dtype([(nm, kinds[(t, s)], (c,)) if c > 1 else (nm, kinds[(t, s)])
                      for nm, s, t, c in zip(names, sizes, types, counts)])
    mode = header["DATA"][0]
    if mode == "ascii":
        table = np.loadtxt(raw[pos:].decode().splitlines(), ndmin=2)
        cols = {nm: i for i, nm in enumerate(names)}
        return table[:, [cols["x"], cols["y"], cols["z"]]].astype(np.float64)
    if mode == "binary":
        rec = np.frombuffer(raw, dtype, n, pos)
        return np.column_stack([rec["x"], rec["y"], rec["z"]]).astype(np.float64)
    csize, usize = struct.unpack_from("<II", raw, pos)
    soa = lzf_decompress(raw[pos + 8:pos + 8 + csize], usize)
    out, offset = {}, 0
    for nm, s, t, c in zip(names, sizes, types, counts):
        out[nm] = np.frombuffer(soa, kinds[(t, s)], n * c, offset)
        offset += n * s * c
    return np.column_stack([out["x"], out["y"], out["z"]]).astype(np.float64)


def parse_ply_vertices(path) -> np.ndarray:
    """(N, 3) float64 x, y, z of a binary PLY whose vertex element comes first."""
    raw = open(path, "rb").read()
    end = raw.index(b"end_header\n") + len(b"end_header\n")
    lines = raw[:end].decode().splitlines()
    fmt = [ln.split()[1] for ln in lines if ln.startswith("format")][0]
    order = "<" if fmt == "binary_little_endian" else ">"
    types = {"float": "f4", "float32": "f4", "double": "f8", "float64": "f8", "uchar": "u1",
             "uint8": "u1", "int": "i4", "int32": "i4", "ushort": "u2", "short": "i2"}
    props, count, in_vertex = [], 0, False
    for ln in lines:
        tok = ln.split()
        if tok[0] == "element":
            in_vertex = tok[1] == "vertex"
            if in_vertex:
                count = int(tok[2])
        elif tok[0] == "property" and in_vertex:
            props.append((tok[2], order + types[tok[1]]))
    rec = np.frombuffer(raw, np.dtype(props), count, end)
    return np.column_stack([rec["x"], rec["y"], rec["z"]]).astype(np.float64)


def las_header(path) -> dict:
    raw = open(path, "rb").read(375)
    return {
        "count": struct.unpack_from("<I", raw, 107)[0],
        "bounds": struct.unpack_from("<dddddd", raw, 179),  # max x, min x, max y, min y, max z, min z
    }


def write_ply_binary(path, xyz, colors=None, big_endian=False, extra_face=True):
    xyz = np.asarray(xyz, np.float32)
    order = ">" if big_endian else "<"
    fields = [("x", order + "f4"), ("y", order + "f4"), ("z", order + "f4")]
    head = ["ply", f"format binary_{'big' if big_endian else 'little'}_endian 1.0",
            f"element vertex {len(xyz)}", "property float x", "property float y", "property float z"]
    if colors is not None:
        fields += [("red", "u1"), ("green", "u1"), ("blue", "u1")]
        head += ["property uchar red", "property uchar green", "property uchar blue"]
    if extra_face:
        head += ["element face 1", "property list uchar int vertex_indices"]
    head.append("end_header")
    rec = np.zeros(len(xyz), np.dtype(fields))
    rec["x"], rec["y"], rec["z"] = xyz[:, 0], xyz[:, 1], xyz[:, 2]
    if colors is not None:
        c = np.asarray(colors, np.uint8)
        rec["red"], rec["green"], rec["blue"] = c[:, 0], c[:, 1], c[:, 2]
    face = struct.pack(order + "Biii", 3, 0, 1, 2) if extra_face else b""
    with open(path, "wb") as f:
        f.write(("\n".join(head) + "\n").encode() + rec.tobytes() + face)
