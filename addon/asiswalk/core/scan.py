"""Reading laser scans into a :class:`PointCloud`.

PLY, PCD, XYZ/PTS/TXT/CSV and LAS are read by the native reader (C++,
streaming); LAZ and E57 are read here with laspy (+lazrs) and pye57 when those
packages are installed, and otherwise raise a ScanFormatError that says what
to install or convert to. Several files merge into one cloud with one local
origin: world coordinates = ``positions + origin``.
"""
from __future__ import annotations

import math
import os
from dataclasses import dataclass, field
from typing import Callable, Optional, Sequence, Union

import numpy as np

from .errors import CancelledError, InputFileError, ParameterError, ScanFormatError

UNITS = ("auto", "m", "ft", "us-ft")
METRES_PER_UNIT = {"m": 1.0, "ft": 0.3048, "us-ft": 1200.0 / 3937.0}
PYTHON_FORMATS = (".laz", ".e57")

Progress = Callable[[float, str], Optional[bool]]


@dataclass
class PointCloud:
    """A scan in local float32 metres plus the float64 origin of the local frame.

    positions: (N, 3) float32, world metres minus ``origin``; origin: (3,) float64;
    normals (N, 3) float32, colors (N, 3) uint8, intensity (N,) float32 (as in the
    file), classification (N,) uint8 — each None when absent (or absent from one of
    the merged files); viewpoints: (S, 3) float64 scanner positions in world metres;
    units: the unit the input was in ("m", "ft", "us-ft", or "mixed"), always
    converted to metres; dropped_nonfinite: points with a NaN/inf coordinate that
    were left out; sources: the files read, in order.
    """

    positions: np.ndarray
    origin: np.ndarray
    normals: Optional[np.ndarray] = None
    colors: Optional[np.ndarray] = None
    intensity: Optional[np.ndarray] = None
    classification: Optional[np.ndarray] = None
    viewpoints: np.ndarray = field(default_factory=lambda: np.zeros((0, 3), np.float64))
    units: str = "m"
    dropped_nonfinite: int = 0
    sources: list = field(default_factory=list)
    source_units: list = field(default_factory=list)

    def __len__(self) -> int:
        return int(self.positions.shape[0])

    def world_positions(self) -> np.ndarray:
        """(N, 3) float64 world metres."""
        return self.positions.astype(np.float64) + self.origin

    def fields(self) -> list:
        """Names of the attributes present besides positions."""
        return [name for name in ("normals", "colors", "intensity", "classification")
                if getattr(self, name) is not None]

    def bounds(self) -> tuple:
        """(min, max) world metres, each (3,) float64; zeros for an empty cloud."""
        if len(self) == 0:
            return np.zeros(3), np.zeros(3)
        lo = self.positions.min(axis=0).astype(np.float64) + self.origin
        hi = self.positions.max(axis=0).astype(np.float64) + self.origin
        return lo, hi


def _as_paths(paths) -> list:
    if isinstance(paths, (str, bytes, os.PathLike)):
        paths = [paths]
    try:
        out = [os.fsdecode(os.fspath(p)) for p in paths]
    except TypeError as exc:
        raise ParameterError(f"paths: expected a path or a sequence of paths ({exc})",
                             parameter="paths") from None
    if not out:
        raise ParameterError("paths: no scan file given", parameter="paths")
    return out


def _check_origin(origin):
    if origin is None:
        return None
    try:
        values = [float(v) for v in origin]
    except (TypeError, ValueError):
        raise ParameterError("origin: expected (x, y, z) in world metres or None",
                             parameter="origin") from None
    if len(values) != 3 or not all(math.isfinite(v) for v in values):
        raise ParameterError("origin: expected three finite numbers (x, y, z) in world metres",
                             parameter="origin")
    return tuple(values)


def _auto_origin_axis(v: float) -> float:
    # Same rule as the native reader: whole metres, 0 where |v| < 1000 m (round half away).
    if abs(v) < 1000.0:
        return 0.0
    return math.copysign(math.floor(abs(v) + 0.5), v)


def _check_readable(path: str):
    if not os.path.exists(path):
        raise InputFileError(f"{path}: no such file", path=path)
    if os.path.isdir(path):
        raise InputFileError(f"{path}: is a directory, not a scan file", path=path)
    if not os.access(path, os.R_OK):
        raise InputFileError(f"{path}: cannot open: permission denied", path=path)


def _format_error(path: str, problem: str) -> ScanFormatError:
    return ScanFormatError(f"{path}: {problem}", path=path, problem=problem)


# ---------------------------------------------------------------- LAZ (laspy)

def _wkt_units(wkt: str) -> Optional[str]:
    low = wkt.lower()
    at = low.rfind("unit[")
    if at < 0:
        return None
    q1 = low.find('"', at)
    q2 = low.find('"', q1 + 1) if q1 >= 0 else -1
    if q2 < 0:
        return None
    name = low[q1 + 1:q2]
    factor = 0.0
    rest = low[q2 + 1:].lstrip(",").split("]")[0].split(",")[0]
    try:
        factor = float(rest)
    except ValueError:
        pass
    if "us survey" in name or "foot_us" in name or "us_survey" in name or \
            abs(factor - 1200.0 / 3937.0) < 1e-9:
        return "us-ft"
    if "foot" in name or "feet" in name or abs(factor - 0.3048) < 1e-9:
        return "ft"
    if "met" in name or factor == 1.0:
        return "m"
    return None


def _las_header_units(header) -> Optional[str]:
    geokey = wkt = None
    vlrs = list(header.vlrs) + list(getattr(header, "evlrs", None) or [])
    for vlr in vlrs:
        for key in getattr(vlr, "geo_keys", None) or []:
            if key.id == 3076 and key.tiff_tag_location == 0:
                geokey = {9001: "m", 9002: "ft", 9003: "us-ft"}.get(key.value_offset)
        text = getattr(vlr, "string", None)
        if isinstance(text, str) and getattr(vlr, "record_id", None) == 2112:
            wkt = _wkt_units(text)
    return geokey or wkt


def _read_laz(path: str) -> dict:
    try:
        import laspy
    except ImportError:
        raise _format_error(
            path, "reading LAZ needs the Python packages laspy and lazrs (pip install laspy "
                  "lazrs), which this Python does not have; convert the file to LAS (e.g. "
                  "`pdal translate in.laz out.las` or `las2las -i in.laz -o out.las`)") from None
    try:
        las = laspy.read(path)
    except laspy.errors.LaspyException as exc:
        text = str(exc)
        if "backend" in text.lower() or "lazrs" in text.lower():
            raise _format_error(
                path, "reading LAZ needs the Python package lazrs (pip install lazrs); or "
                      f"convert the file to LAS (`pdal translate in.laz out.las`): {text}") from None
        raise _format_error(path, f"cannot read LAZ: {text}") from None
    except (ValueError, OSError, EOFError) as exc:
        raise _format_error(path, f"cannot read LAZ: {exc}") from None
    xyz = np.column_stack([np.asarray(las.x, np.float64), np.asarray(las.y, np.float64),
                           np.asarray(las.z, np.float64)])
    part = {"xyz": xyz, "units": _las_header_units(las.header),
            "intensity": np.asarray(las.intensity, np.float32),
            "classification": np.asarray(las.classification, np.uint8),
            "normals": None, "colors": None, "viewpoints": np.zeros((0, 3))}
    dims = set(las.point_format.dimension_names)
    if {"red", "green", "blue"} <= dims:
        rgb = np.column_stack([np.asarray(las.red), np.asarray(las.green), np.asarray(las.blue)])
        # As the native reader: 16-bit colour unless the records of its first read
        # buffer (128 KiB) stay within 0-255.
        first = max(1, (128 << 10) // las.header.point_format.size)
        shift = 8 if len(rgb) and int(rgb[:first].max()) > 255 else 0
        part["colors"] = np.minimum(rgb.astype(np.uint32) >> shift, 255).astype(np.uint8)
    return part


# ---------------------------------------------------------------- E57 (pye57)

def _read_e57(path: str) -> dict:
    try:
        import pye57
    except ImportError:
        raise _format_error(
            path, "reading E57 needs the Python package pye57 (pip install pye57), which this "
                  "Python does not have; convert the file to LAS, PLY or PCD (e.g. with "
                  "CloudCompare or `pdal translate in.e57 out.las`)") from None
    try:
        e57 = pye57.E57(path)
    except Exception as exc:  # libE57 raises its own exception types
        raise _format_error(path, f"cannot read E57: {exc}") from None
    try:
        xyz, intensity, colors, viewpoints = [], [], [], []
        have_i = have_c = True
        for index in range(e57.scan_count):
            data = e57.read_scan(index, intensity=True, colors=True, ignore_missing_fields=True)
            xyz.append(np.column_stack([data["cartesianX"], data["cartesianY"],
                                        data["cartesianZ"]]).astype(np.float64))
            if "intensity" in data:
                intensity.append(np.asarray(data["intensity"], np.float32))
            else:
                have_i = False
            if all(k in data for k in ("colorRed", "colorGreen", "colorBlue")):
                colors.append(np.column_stack([data["colorRed"], data["colorGreen"],
                                               data["colorBlue"]]).astype(np.uint8))
            else:
                have_c = False
            header = e57.get_header(index)
            if header.has_pose():
                viewpoints.append(np.asarray(header.translation, np.float64))
    except Exception as exc:
        raise _format_error(path, f"cannot read E57: {exc}") from None
    finally:
        e57.close()
    if not xyz:
        raise _format_error(path, "empty cloud: the E57 file holds no scans")
    return {"xyz": np.concatenate(xyz), "units": "m",
            "intensity": np.concatenate(intensity) if have_i and intensity else None,
            "colors": np.concatenate(colors) if have_c and colors else None,
            "normals": None, "classification": None,
            "viewpoints": np.array(viewpoints, np.float64).reshape(-1, 3)}


def _python_part(path: str, units: str, origin) -> tuple:
    """Reads a LAZ/E57 file; returns (native-like dict, origin used)."""
    _check_readable(path)
    raw = _read_laz(path) if path.lower().endswith(".laz") else _read_e57(path)
    unit = units if units != "auto" else (raw["units"] or "m")
    scale = METRES_PER_UNIT[unit]
    xyz = raw["xyz"] * scale
    finite = np.isfinite(xyz).all(axis=1)
    dropped = int(len(xyz) - finite.sum())
    if not finite.any():
        if dropped:
            raise _format_error(path, f"all {dropped} points have non-finite (NaN/inf) "
                                      "coordinates; no points left")
        raise _format_error(path, "empty cloud: the file holds no points")
    if origin is None:
        first = xyz[np.argmax(finite)]
        origin = tuple(_auto_origin_axis(float(v)) for v in first)
    o = np.asarray(origin, np.float64)
    keep = None if dropped == 0 else finite
    sel = (lambda a: a) if keep is None else (lambda a: a[keep])
    part = {
        "positions": (sel(xyz) - o).astype(np.float32),
        "origin": o,
        "normals": None if raw["normals"] is None else sel(raw["normals"]),
        "colors": None if raw["colors"] is None else sel(raw["colors"]),
        "intensity": None if raw["intensity"] is None else sel(raw["intensity"]),
        "classification": None if raw["classification"] is None else sel(raw["classification"]),
        "viewpoints": raw["viewpoints"] * scale,
        "units": unit, "source_units": [unit], "dropped_nonfinite": dropped, "sources": [path],
    }
    return part, tuple(o)


def _cloud_from_parts(parts: list) -> PointCloud:
    if len(parts) == 1:
        p = parts[0]
        return PointCloud(positions=p["positions"], origin=np.asarray(p["origin"], np.float64),
                          normals=p["normals"], colors=p["colors"], intensity=p["intensity"],
                          classification=p["classification"],
                          viewpoints=np.asarray(p["viewpoints"], np.float64).reshape(-1, 3),
                          units=p["units"], dropped_nonfinite=int(p["dropped_nonfinite"]),
                          sources=list(p["sources"]), source_units=list(p["source_units"]))

    def merged(name):
        arrays = [p[name] for p in parts]
        return None if any(a is None for a in arrays) else np.concatenate(arrays)

    source_units = [u for p in parts for u in p["source_units"]]
    units = source_units[0] if len(set(source_units)) == 1 else "mixed"
    return PointCloud(
        positions=np.concatenate([p["positions"] for p in parts]),
        origin=np.asarray(parts[0]["origin"], np.float64),
        normals=merged("normals"), colors=merged("colors"), intensity=merged("intensity"),
        classification=merged("classification"),
        viewpoints=np.concatenate([np.asarray(p["viewpoints"], np.float64).reshape(-1, 3)
                                   for p in parts]),
        units=units, dropped_nonfinite=sum(int(p["dropped_nonfinite"]) for p in parts),
        sources=[s for p in parts for s in p["sources"]], source_units=source_units)


def read_scan(paths: Union[str, os.PathLike, Sequence], *, units: str = "auto",
              origin=None, progress: Optional[Progress] = None) -> PointCloud:
    """Reads one scan file or merges several into one :class:`PointCloud`.

    paths: a path or a sequence of paths (PLY, PCD, XYZ/PTS/TXT/CSV, LAS, LAZ, E57).
    units: "auto" (what the file says — LAS/LAZ CRS — else metres), "m", "ft", "us-ft".
    origin: None (the first file's first finite point, whole metres, 0 on axes under
    1000 m) or (x, y, z) world metres.
    progress: callable(fraction, stage); returning False cancels (CancelledError).
    Raises InputFileError (missing/unreadable path), ScanFormatError (malformed file,
    unsupported format), ParameterError.
    """
    path_list = _as_paths(paths)
    if units not in UNITS:
        raise ParameterError(f"units: expected one of {', '.join(UNITS)}, got {units!r}",
                             parameter="units")
    origin = _check_origin(origin)
    if progress is not None and not callable(progress):
        raise ParameterError("progress: expected a callable(fraction, stage) or None",
                             parameter="progress")
    from .native import native  # here, so that importing asiswalk never needs the build
    python_side = [p.lower().endswith(PYTHON_FORMATS) for p in path_list]
    if not any(python_side):
        return _cloud_from_parts([native.read_scan(path_list, units, origin, progress)])

    sizes = [os.path.getsize(p) if os.path.isfile(p) else 0 for p in path_list]
    total = float(sum(sizes)) or 1.0
    done = 0.0
    parts = []
    for path, size, in_python in zip(path_list, sizes, python_side):
        base = done

        def scaled(fraction, stage, base=base, size=size):
            return progress(min(1.0, (base + fraction * size) / total), stage)

        if in_python:
            if progress is not None and progress(base / total, "read " + os.path.basename(path)) is False:
                raise CancelledError("cancelled")
            part, used = _python_part(path, units, origin)
        else:
            part = native.read_scan([path], units, origin, scaled if progress else None)
            used = tuple(float(v) for v in part["origin"])
        if origin is None:
            origin = used
        parts.append(part)
        done += size
    if progress is not None and progress(1.0, "read") is False:
        raise CancelledError("cancelled")
    return _cloud_from_parts(parts)
