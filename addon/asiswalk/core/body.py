"""The 41-DOF digital human model (DHM) of the method (§4, Fig. 4).

DOF order, axes, ROM limits and their published sources: ``dof_table()``
(also docs/dhm.md). The DOF values are the clinical joint angles (Cardan
flexion -> ab/adduction -> rotation), degrees; pelvis translations in metres.
"""
from __future__ import annotations

import numpy as np

from .errors import ParameterError
from .native import native

__all__ = ["Body", "dof_table", "DOF_NAMES", "JOINT_NAMES"]


def dof_table() -> list[dict]:
    """The 41 DOFs: name, joint, kind, axis (signed joint-frame axis), min, max, unit,
    positive (what a positive value means), source (of the ROM figures)."""
    return native.dof_table()


DOF_NAMES = [d["name"] for d in native.dof_table()]
JOINT_NAMES = list(native.dhm_joint_names())
JOINT_PARENTS = native.dhm_joint_parents()


class Body:
    """A DHM with given body dimensions (metres)."""

    def __init__(self, native_dhm):
        self._d = native_dhm

    @classmethod
    def from_stature(cls, stature_m: float, sex: str = "male") -> "Body":
        """Segment lengths from stature by Drillis & Contini (1966) ratios."""
        return cls(native.dhm_from_stature(float(stature_m), sex))

    @classmethod
    def from_dimensions(cls, dimensions: dict, sex: str = "male") -> "Body":
        return cls(native.make_dhm({k: float(v) for k, v in dimensions.items()}, sex))

    @classmethod
    def from_motion(cls, motion, rig="auto", sex: str = "male") -> "Body":
        """The subject's own dimensions, measured on a motion-capture clip."""
        from .retarget import retarget
        return retarget(motion, rig=rig, sex=sex).body

    dimensions = property(lambda self: dict(self._d.dimensions))
    sex = property(lambda self: self._d.sex)
    stature = property(lambda self: float(self._d.dimensions["stature"]))
    offsets = property(lambda self: self._d.offsets)
    pelvis_height = property(lambda self: float(self._d.pelvis_height))
    foot_point_names = property(lambda self: list(self._d.foot_point_names))
    foot_length = property(lambda self: float(self._d.dimensions["foot_length"]))

    def pose(self, dofs):
        """World joint positions (F, 23, 3) and foot points (F, 12, 3) for DOF rows (F, 41)."""
        d = np.ascontiguousarray(np.atleast_2d(np.asarray(dofs, np.float64)))
        if d.shape[1] != 41:
            raise ParameterError("dofs: expected shape (F, 41)", "dofs")
        joints, feet, _ = self._d.pose(d, False)
        return joints, feet

    def rest_dofs(self) -> np.ndarray:
        """The rest pose: standing with the soles on z = 0."""
        d = np.zeros(41)
        d[2] = self.pelvis_height
        return d

    def __repr__(self):
        return f"Body(stature={self.stature:.3f} m, sex={self.sex!r})"
