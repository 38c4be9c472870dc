"""Gait-cycle analysis of a reference clip on the DHM (method §4.3.2-4.3.4).

A clip with no complete step raises MotionFormatError ("no detectable gait
cycle: ...") naming the clip.
"""
from __future__ import annotations

from .native import native
from .retarget import DhmMotion

__all__ = ["analyse_gait", "GaitAnalysis"]

LEG_ANGLES = ("hip_flexion", "hip_adduction", "hip_rotation", "knee_flexion",
              "ankle_dorsiflexion", "ankle_inversion", "toe_extension")


class GaitAnalysis:
    """Events, spatio-temporal parameters and the phase-normalised steps.

    ``heel_strikes``/``toe_offs``: (left frames, right frames); ``strides``,
    ``steps`` (native GaitStride/GaitStep: stance_angles theta_DB(phi), swing_ankle
    f_A(phi), pelvis f_P(phi), elevation_stance/swing theta_E(phi),
    initial_posture F_i, in the step frame), ``reference_step``.
    """

    def __init__(self, result, dhm_motion: DhmMotion):
        self._r = result
        self.motion = dhm_motion

    def __getattr__(self, name):
        return getattr(self._r, name)

    @property
    def step(self):
        """The reference step."""
        return self._r.steps[self._r.reference_step]

    def summary(self) -> dict:
        r = self._r
        return {"strides": len(r.strides), "steps": len(r.steps), "stride_length_m": r.stride_length,
                "stride_time_s": r.stride_time, "cadence_steps_per_min": r.cadence, "speed_m_s": r.speed,
                "double_support": r.double_support,
                "heel_strikes": [list(x) for x in r.heel_strikes], "toe_offs": [list(x) for x in r.toe_offs]}


def analyse_gait(dhm_motion: DhmMotion, contact_height: float = 0.04, contact_speed: float = 0.6,
                 min_contact_time: float = 0.1, min_gap_time: float = 0.12, min_step_time: float = 0.25,
                 max_step_time: float = 1.5, phase_samples: int = 101) -> GaitAnalysis:
    r = native.analyse_gait(dhm_motion.body._d, dhm_motion.dofs, dhm_motion.frame_time, dhm_motion.source,
                            contact_height, contact_speed, min_contact_time, min_gap_time, min_step_time,
                            max_step_time, int(phase_samples))
    return GaitAnalysis(r, dhm_motion)
