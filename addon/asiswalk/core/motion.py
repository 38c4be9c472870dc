"""Motion capture clips: BVH read/write and forward kinematics (Blender-free).

``read_bvh`` converts at the reader to the project's frame: Z up, metres
(Y-up files are turned as Blender's importer does with forward -Z; the unit is
an option, guessed from the figure's height when not given). Malformed files
raise :class:`MotionFormatError` naming the file, line and problem.
"""
from __future__ import annotations

import os

import numpy as np

from .errors import ParameterError
from .native import native

__all__ = ["Motion", "read_bvh", "write_bvh", "forward_kinematics"]

_UNITS = ("auto", "m", "cm", "mm", "inch", "cmu")


class Motion:
    """A skeletal clip: joints in depth-first order (``parents[j] < j``), End Sites
    included (``is_end_site``), local rotations (F, J, 4) w-x-y-z and translations
    (F, J, 3) in metres, Z up."""

    def __init__(self, native_motion):
        self._m = native_motion

    names = property(lambda self: list(self._m.names))
    parents = property(lambda self: self._m.parents)
    is_end_site = property(lambda self: self._m.is_end_site)
    offsets = property(lambda self: self._m.offsets)
    channels = property(lambda self: list(self._m.channels))
    rotations = property(lambda self: self._m.rotations)
    translations = property(lambda self: self._m.translations)
    frames = property(lambda self: int(self._m.frames))
    frame_time = property(lambda self: float(self._m.frame_time))
    metres_per_unit = property(lambda self: float(self._m.metres_per_unit))
    up_axis = property(lambda self: self._m.up_axis)
    source = property(lambda self: self._m.source)

    def index(self, name: str) -> int:
        try:
            return self.names.index(name)
        except ValueError:
            raise ParameterError(f"joint {name!r} is not in {self.source}", "name") from None

    def world_positions(self, first_frame: int = 0, frame_count: int = -1) -> np.ndarray:
        """(F, J, 3) float32 world joint positions, metres, Z up."""
        return native.forward_kinematics(self._m, first_frame, frame_count, False)[0]

    def world_transforms(self, first_frame: int = 0, frame_count: int = -1):
        """((F, J, 3) positions, (F, J, 4) w-x-y-z rotations), float32."""
        return native.forward_kinematics(self._m, first_frame, frame_count, True)

    @classmethod
    def from_arrays(cls, names, parents, offsets, rotations, translations, frame_time,
                    is_end_site=None, source="motion") -> "Motion":
        return cls(native.make_motion(list(names), np.asarray(parents, np.int32),
                                      np.asarray(offsets, np.float64), np.asarray(rotations, np.float64),
                                      np.asarray(translations, np.float64), float(frame_time),
                                      [] if is_end_site is None else [bool(x) for x in is_end_site],
                                      source))

    def __repr__(self):
        return (f"Motion({os.path.basename(self.source)!r}, {len(self.names)} joints, "
                f"{self.frames} frames at {1.0 / self.frame_time:.1f} fps)")


def read_bvh(path, units: str = "auto", metres_per_unit: float | None = None, up_axis: str = "auto",
             stature_hint_m: float = 1.70) -> Motion:
    """Reads a BVH file. ``units``: auto, m, cm, mm, inch, cmu (1 unit = 0.056444 m);
    ``metres_per_unit`` overrides it; ``up_axis``: auto, y or z."""
    if units not in _UNITS:
        raise ParameterError(f"units: must be one of {', '.join(_UNITS)}, got {units!r}", "units")
    return Motion(native.read_bvh(os.fspath(path), units, float(metres_per_unit or 0.0), up_axis,
                                  float(stature_hint_m)))


def parse_bvh(data: bytes, name: str = "<bytes>", **options) -> Motion:
    """As read_bvh, from the bytes of a BVH file."""
    units = options.get("units", "auto")
    return Motion(native.parse_bvh(bytes(data), name, units, float(options.get("metres_per_unit") or 0.0),
                                   options.get("up_axis", "auto"), float(options.get("stature_hint_m", 1.70))))


def write_bvh(motion, path, up_axis: str = "y", metres_per_unit: float = 0.01,
              rotation_order: str = "ZXY", precision: int = 6) -> None:
    """Writes a Motion (or a DhmMotion) as BVH, by default Y up in centimetres."""
    m = motion.to_motion() if hasattr(motion, "to_motion") else motion
    native.write_bvh(m._m, os.fspath(path), up_axis, float(metres_per_unit), rotation_order, int(precision))


def forward_kinematics(motion: Motion) -> np.ndarray:
    """(F, J, 3) world joint positions of every frame."""
    return motion.world_positions()
