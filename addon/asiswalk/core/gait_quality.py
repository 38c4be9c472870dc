"""Quality metrics of a walk on the DHM: stance-foot slide and sole penetration.

The slide is measured on the sole point that carries the foot, not on "the
lowest point" (which jumps between heel and toe and mixes rolling with
sliding): from the start of a stance to heel-off the heel point, from heel-off
to the end of the stance the forefoot: the ball (midpoint of ball_medial and
ball_lateral), or the toe tip in the frames where it is lower than the ball
(toes flat on the floor with the MTP joint extended).
Heel-off is the first stance frame from which on the heel stays higher than the
ball by more than ``heel_off_margin``. The slide of a stance is the horizontal
path length of those points over their part of the stance (metres), so any
back-and-forth counts, not only the net displacement.

Foot points are the DHM's 6 per foot in ``Body.foot_point_names`` order (heel,
heel_medial, heel_lateral, ball_medial, ball_lateral, toe), left then right:
an array (F, 12, 3) as ``Body.pose`` / ``DhmMotion.joint_positions`` return.
"""
from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from .errors import ParameterError

__all__ = ["Stance", "SlideResult", "stance_slide", "foot_contact", "sole_penetration", "mask_runs"]

HEEL, BALL_MEDIAL, BALL_LATERAL, TOE = 0, 3, 4, 5
SIDES = ("left", "right")


@dataclass
class Stance:
    side: str            # "left" or "right"
    start: int           # first frame with the foot down
    end: int             # one past the last frame
    heel_off: int        # first frame carried by the ball (== end if the heel never rises)
    heel_slide: float    # m, horizontal path of the heel point over [start, heel_off)
    ball_slide: float    # m, horizontal path of the forefoot point over [heel_off, end)

    @property
    def slide(self) -> float:
        """Total slide of the contact point over the stance, m."""
        return self.heel_slide + self.ball_slide


@dataclass
class SlideResult:
    stances: list = field(default_factory=list)   # Stance, in frame order per side

    def per_side(self, side: str) -> list:
        return [s for s in self.stances if s.side == side]

    @property
    def max_slide(self) -> float:
        return max((s.slide for s in self.stances), default=0.0)

    @property
    def mean_slide(self) -> float:
        return float(np.mean([s.slide for s in self.stances])) if self.stances else 0.0

    def summary(self) -> dict:
        out = {}
        for side in SIDES:
            sl = [s.slide for s in self.per_side(side)]
            out[side] = {"stances": len(sl), "max_slide_m": max(sl, default=0.0),
                         "mean_slide_m": float(np.mean(sl)) if sl else 0.0}
        return out


def _check_points(foot_points) -> np.ndarray:
    p = np.asarray(foot_points, dtype=np.float64)
    if p.ndim == 2 and p.shape[1] == 36:
        p = p.reshape(-1, 12, 3)
    if p.ndim != 3 or p.shape[1:] != (12, 3) or p.shape[0] < 1:
        raise ParameterError(f"foot_points: expected shape (F, 12, 3), got {p.shape}", "foot_points")
    if not np.all(np.isfinite(p)):
        raise ParameterError("foot_points: contains non-finite values", "foot_points")
    return p.reshape(-1, 2, 6, 3)


def _floor(floor, frames: int) -> np.ndarray:
    """Ground height under each foot per frame, (F, 2)."""
    f = np.asarray(floor, dtype=np.float64)
    if f.ndim == 0:
        return np.full((frames, 2), float(f))
    if f.shape != (frames, 2):
        raise ParameterError(f"floor: expected a number or shape ({frames}, 2), got {f.shape}", "floor")
    return f


def foot_contact(foot_points, floor=0.0, contact_tolerance: float = 0.002,
                 min_frames: int = 3) -> np.ndarray:
    """(F, 2) bool: a foot is down while its heel, ball midpoint or toe tip is within
    ``contact_tolerance`` (m) of the floor; runs shorter than ``min_frames`` are dropped."""
    if contact_tolerance < 0:
        raise ParameterError("contact_tolerance: must be >= 0 (metres)", "contact_tolerance")
    p = _check_points(foot_points)
    fl = _floor(floor, p.shape[0])
    heel = p[:, :, HEEL, 2] - fl
    ball = 0.5 * (p[:, :, BALL_MEDIAL, 2] + p[:, :, BALL_LATERAL, 2]) - fl
    toe = p[:, :, TOE, 2] - fl
    down = np.minimum(np.minimum(heel, ball), toe) <= contact_tolerance
    for s in range(2):
        for a, b in mask_runs(down[:, s]):
            if b - a < min_frames:
                down[a:b, s] = False
    return down


def stance_slide(foot_points, contact=None, floor=0.0, contact_tolerance: float = 0.002,
                 heel_off_margin: float = 0.002) -> SlideResult:
    """Slide of the contact point per stance (see the module docstring).

    contact: (F, 2) bool foot-down mask (e.g. a Walk's contact states or
    ``GaitAnalysis.contact``); None -> ``foot_contact(foot_points, floor, contact_tolerance)``.
    floor: ground height, a number or (F, 2) per foot and frame (m).
    """
    p = _check_points(foot_points)
    n = p.shape[0]
    fl = _floor(floor, n)
    if contact is None:
        contact = foot_contact(p.reshape(n, 12, 3), fl, contact_tolerance)
    contact = np.asarray(contact, dtype=bool)
    if contact.shape != (n, 2):
        raise ParameterError(f"contact: expected shape ({n}, 2), got {contact.shape}", "contact")
    if heel_off_margin < 0:
        raise ParameterError("heel_off_margin: must be >= 0 (metres)", "heel_off_margin")
    result = SlideResult()
    for s in range(2):
        heel = p[:, s, HEEL]
        ball = 0.5 * (p[:, s, BALL_MEDIAL] + p[:, s, BALL_LATERAL])
        toe = p[:, s, TOE]
        for a, b in mask_runs(contact[:, s]):
            raised = heel[a:b, 2] > ball[a:b, 2] + heel_off_margin
            # first frame from which on the heel stays raised to the end of the stance
            k = b
            while k > a and raised[k - 1 - a]:
                k -= 1
            heel_path = np.linalg.norm(np.diff(heel[a:k, :2], axis=0), axis=1).sum() if k - a > 1 else 0.0
            ball_path = 0.0
            if b - k > 1:
                # forefoot: the ball, or the toe tip where it is lower (toes flat, MTP extended);
                # a change between them is rolling, not sliding, and is not counted
                fore = np.where((toe[k:b, 2] < ball[k:b, 2])[:, None], toe[k:b], ball[k:b])
                same = (toe[k:b, 2] < ball[k:b, 2])[1:] == (toe[k:b, 2] < ball[k:b, 2])[:-1]
                ball_path = np.linalg.norm(np.diff(fore[:, :2], axis=0), axis=1)[same].sum()
            result.stances.append(Stance(SIDES[s], a, b, k, float(heel_path), float(ball_path)))
    result.stances.sort(key=lambda st: (st.start, st.side))
    return result


def sole_penetration(foot_points, floor=0.0) -> float:
    """Deepest foot point below the floor, m (0 if none is below)."""
    p = _check_points(foot_points)
    fl = _floor(floor, p.shape[0])
    return float(max(0.0, -(p[..., 2] - fl[:, :, None]).min()))


def mask_runs(mask):
    """The runs of True in a 1-D mask as (start, stop) index pairs, stop exclusive."""
    out, start = [], None
    for i, v in enumerate(list(mask) + [False]):
        if v and start is None:
            start = i
        elif not v and start is not None:
            out.append((start, i))
            start = None
    return out
