"""Box scenes with known geometry for the scanner simulator (issue 3 item 8).

Each builder returns a :class:`Scene`: the primitives (oriented boxes), scanner stations and
``truth``, a dict of the dimensions the tests assert (riser heights, tread depths, ramp
angles, clear widths, threshold position and height, bin footprint, ...). Metres, degrees,
Z up; every floor top is at the stated z. Walls are 0.1 m thick and stand outside the clear
width, so a corridor's ``clear_width`` is wall face to wall face.
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

__all__ = ["Scene", "SceneBuilder", "l_corridor", "ramps", "stairs", "furnished_room",
           "sample_building"]

WALL = 0.1   # wall thickness, metres
SLAB = 0.2   # floor slab thickness, metres


@dataclass
class Scene:
    box_center: np.ndarray          # (B, 3) float32
    box_half: np.ndarray            # (B, 3) float32, half extents along the box axes
    box_axes: np.ndarray            # (B, 9) float32, row-major rotation, columns = box axes
    box_names: list
    stations: np.ndarray            # (S, 3) float32
    truth: dict = field(default_factory=dict)

    def box(self, name):
        """(center, half, axes(3,3)) of the first box called ``name``."""
        i = self.box_names.index(name)
        return self.box_center[i], self.box_half[i], self.box_axes[i].reshape(3, 3)


class SceneBuilder:
    def __init__(self):
        self._c, self._h, self._r, self._n, self._s = [], [], [], [], []

    def box(self, xmin, ymin, zmin, xmax, ymax, zmax, name="box"):
        lo, hi = np.array([xmin, ymin, zmin], float), np.array([xmax, ymax, zmax], float)
        if np.any(hi <= lo):
            raise ValueError(f"box {name}: max must exceed min")
        self._c.append((lo + hi) / 2)
        self._h.append((hi - lo) / 2)
        self._r.append(np.eye(3))
        self._n.append(name)
        return self

    def slab(self, foot, head, width, thickness=SLAB, name="ramp"):
        """A slab whose top face's centre line runs from ``foot`` to ``head`` (3-D points),
        ``width`` across; a ramp when head is higher than foot."""
        foot, head = np.asarray(foot, float), np.asarray(head, float)
        ax = head - foot
        length = float(np.linalg.norm(ax))
        ax /= length
        ay = np.array([-ax[1], ax[0], 0.0])
        ay /= np.linalg.norm(ay)
        az = np.cross(ax, ay)
        if az[2] < 0:
            ay, az = -ay, -az
        rot = np.stack([ax, ay, az], axis=1)   # columns = local axes
        top_mid = (foot + head) / 2
        self._c.append(top_mid - az * thickness / 2)
        self._h.append(np.array([length / 2, width / 2, thickness / 2]))
        self._r.append(rot)
        self._n.append(name)
        return self

    def floor(self, xmin, ymin, xmax, ymax, z=0.0, name="floor"):
        return self.box(xmin, ymin, z - SLAB, xmax, ymax, z, name)

    def wall_x(self, x0, x1, y, z0, z1, side=+1, name="wall"):
        """Wall along x whose face is at ``y``; ``side`` +1 puts the wall body at y..y+0.1."""
        ya, yb = (y, y + WALL) if side > 0 else (y - WALL, y)
        return self.box(x0, ya, z0, x1, yb, z1, name)

    def wall_y(self, y0, y1, x, z0, z1, side=+1, name="wall"):
        xa, xb = (x, x + WALL) if side > 0 else (x - WALL, x)
        return self.box(xa, y0, z0, xb, y1, z1, name)

    def station(self, x, y, z):
        self._s.append([x, y, z])
        return self

    def build(self, truth=None) -> Scene:
        return Scene(box_center=np.asarray(self._c, np.float32).reshape(-1, 3),
                     box_half=np.asarray(self._h, np.float32).reshape(-1, 3),
                     box_axes=np.asarray([r.reshape(9) for r in self._r],
                                         np.float32).reshape(-1, 9),
                     box_names=list(self._n),
                     stations=np.asarray(self._s, np.float32).reshape(-1, 3),
                     truth=dict(truth or {}))


def _stairs_along(b, axis, start, y0, width, z0, n_steps, riser, tread, landing, name="stairs"):
    """Straight stairs rising along +``axis`` ('x' or 'y') from ``start`` at floor height z0.
    n_steps treads of depth ``tread`` at z0 + i*riser (i = 1..n), then a top landing of
    depth ``landing`` at z0 + (n+1)*riser: n+1 risers. ``y0`` and ``width`` give the
    extent across. Returns the truth dict of the flight."""
    treads = []
    for i in range(1, n_steps + 2):
        a0 = start + (i - 1) * tread
        a1 = a0 + (tread if i <= n_steps else landing)
        top = z0 + i * riser
        lo = z0 - SLAB
        if axis == "x":
            b.box(a0, y0, lo, a1, y0 + width, top, f"{name}_tread{i}" if i <= n_steps
                  else f"{name}_top_landing")
        else:
            b.box(y0, a0, lo, y0 + width, a1, top, f"{name}_tread{i}" if i <= n_steps
                  else f"{name}_top_landing")
        if i <= n_steps:
            treads.append({"start": a0, "end": a1, "z": top, "depth": tread})
    return {"axis": axis, "start": start, "end": start + n_steps * tread,
            "across": (y0, y0 + width), "width": width, "tread_count": n_steps,
            "riser_count": n_steps + 1, "riser": riser, "tread": tread,
            "risers": [riser] * (n_steps + 1), "tread_depths": [tread] * n_steps,
            "treads": treads, "bottom_z": z0, "top_z": z0 + (n_steps + 1) * riser,
            "direction": [1.0, 0.0, 0.0] if axis == "x" else [0.0, 1.0, 0.0]}


def l_corridor(leg_a=8.0, leg_b=7.0, width=1.5, height=2.5, ceiling=True, threshold_height=0.02,
               bin_size=(0.4, 0.4, 0.6)) -> Scene:
    """An L-shaped corridor: leg A along +x (y in [0, width]), leg B along +y at its far
    end (x in [leg_a - width, leg_a]). A dust bin stands against leg A's north wall; a
    door threshold (0.1 m deep, ``threshold_height`` high) crosses leg B."""
    b = SceneBuilder()
    w = width
    b.floor(-WALL, -WALL, leg_a + WALL, w + WALL)
    b.floor(leg_a - w - WALL, w, leg_a + WALL, leg_b + WALL)
    b.wall_x(-WALL, leg_a + WALL, 0.0, -SLAB, height, side=-1)
    b.wall_x(-WALL, leg_a - w, w, -SLAB, height, side=+1)
    b.wall_y(-WALL, w + WALL, 0.0, -SLAB, height, side=-1)
    b.wall_y(-WALL, leg_b + WALL, leg_a, -SLAB, height, side=+1)
    b.wall_y(w, leg_b + WALL, leg_a - w, -SLAB, height, side=-1)
    b.wall_x(leg_a - w - WALL, leg_a + WALL, leg_b, -SLAB, height, side=+1)
    if ceiling:
        b.box(-WALL, -WALL, height, leg_a + WALL, w + WALL, height + WALL, "ceiling")
        b.box(leg_a - w - WALL, w, height, leg_a + WALL, leg_b + WALL, height + WALL, "ceiling")
    bx, by, bz = bin_size
    bin_x0, bin_y1 = 0.5 * leg_a - bx / 2, w - 0.05
    b.box(bin_x0, bin_y1 - by, 0.0, bin_x0 + bx, bin_y1, bz, "bin")
    thr_y0 = 0.55 * leg_b
    b.box(leg_a - w, thr_y0, 0.0, leg_a, thr_y0 + 0.1, threshold_height, "threshold")
    for x, y in [(1.2, 0.75), (0.5 * leg_a + 1.0, 0.75), (leg_a - 0.75, 1.0),
                 (leg_a - 0.75, thr_y0 - 1.2), (leg_a - 0.75, leg_b - 1.0)]:
        b.station(x, y, 1.5)
    truth = {
        "clear_width": w, "floor_z": 0.0, "ceiling_z": height if ceiling else None,
        "bin_footprint": (bin_x0, bin_y1 - by, bin_x0 + bx, bin_y1), "bin_height": bz,
        "threshold": {"y0": thr_y0, "y1": thr_y0 + 0.1, "x0": leg_a - w, "x1": leg_a,
                      "height": threshold_height},
        "leg_a": {"x0": 0.0, "x1": leg_a, "y0": 0.0, "y1": w},
        "leg_b": {"x0": leg_a - w, "x1": leg_a, "y0": 0.0, "y1": leg_b},
        "start": (0.6, 0.5 * w, 0.0), "goal": (leg_a - 0.5 * w, leg_b - 0.6, 0.0),
    }
    return b.build(truth)


def ramps(angles=(3.0, 6.0), ramp_length=3.0, landing=2.0, width=1.5, height=2.5) -> Scene:
    """Landings and ramps in a row along +x: landing, ramp angles[0], landing, ramp
    angles[1], landing. ``ramp_length`` is each ramp's horizontal run."""
    b = SceneBuilder()
    x, z = 0.0, 0.0
    truth_ramps, landings = [], []
    for i, ang in enumerate(list(angles) + [None]):
        b.floor(x, 0.0, x + landing, width, z, name=f"landing{i}")
        landings.append({"x0": x, "x1": x + landing, "z": z})
        b.station(x + landing / 2, width / 2, z + 1.5)
        x += landing
        if ang is None:
            break
        rise = ramp_length * math.tan(math.radians(ang))
        b.slab((x, width / 2, z), (x + ramp_length, width / 2, z + rise), width, name=f"ramp{i}")
        truth_ramps.append({"angle_deg": ang, "x0": x, "x1": x + ramp_length, "z0": z,
                            "z1": z + rise, "rise": rise, "run": ramp_length,
                            "length": math.hypot(ramp_length, rise), "width": width,
                            "direction": [1.0, 0.0, 0.0]})
        x += ramp_length
        z += rise
    top = z + height
    b.wall_x(0.0, x, 0.0, -SLAB - 0.5, top, side=-1)
    b.wall_x(0.0, x, width, -SLAB - 0.5, top, side=+1)
    b.wall_y(-WALL, width + WALL, 0.0, -SLAB - 0.5, top, side=-1)
    b.wall_y(-WALL, width + WALL, x, -SLAB - 0.5, top, side=+1)
    for r in truth_ramps:
        b.station(0.5 * (r["x0"] + r["x1"]), width / 2, 0.5 * (r["z0"] + r["z1"]) + 1.5)
    return b.build({"ramps": truth_ramps, "landings": landings, "clear_width": width,
                    "start": (0.5, width / 2, 0.0), "goal": (x - 0.5, width / 2, z)})


def stairs(n_steps=10, riser=0.17, tread=0.28, width=1.2, landing=2.0, height=2.5) -> Scene:
    """Straight stairs rising along +x: a bottom landing x in [-landing, 0] at z = 0,
    ``n_steps`` treads, a top landing; side walls at y = 0 and y = width."""
    if not (1 <= n_steps <= 40):
        raise ValueError("n_steps must be in [1, 40]")
    b = SceneBuilder()
    b.floor(-landing, 0.0, 0.0, width, 0.0, name="bottom_landing")
    flight = _stairs_along(b, "x", 0.0, 0.0, width, 0.0, n_steps, riser, tread, landing)
    x1 = flight["end"] + landing
    top = flight["top_z"] + height
    b.wall_x(-landing, x1, 0.0, -SLAB, top, side=-1)
    b.wall_x(-landing, x1, width, -SLAB, top, side=+1)
    b.wall_y(-WALL, width + WALL, -landing, -SLAB, top, side=-1)
    b.wall_y(-WALL, width + WALL, x1, -SLAB, top, side=+1)
    b.station(-landing + 0.4, width / 2, 1.5)
    b.station(-0.3, width * 0.3, 1.6)
    b.station(flight["end"] + landing - 0.4, width / 2, flight["top_z"] + 1.5)
    b.station(flight["end"] / 2, width * 0.7, flight["top_z"] / 2 + 1.5)
    return b.build({"flights": [flight], "clear_width": width,
                    "start": (-landing + 0.5, width / 2, 0.0),
                    "goal": (x1 - 0.5, width / 2, flight["top_z"])})


def furnished_room(size=(6.0, 5.0), height=2.6) -> Scene:
    """A room with a table (top 0.75 m, four legs), a tall cabinet (2.0 m) and a low
    platform step (0.15 m, climbable)."""
    sx, sy = size
    b = SceneBuilder()
    b.floor(-WALL, -WALL, sx + WALL, sy + WALL)
    b.wall_x(-WALL, sx + WALL, 0.0, -SLAB, height, side=-1)
    b.wall_x(-WALL, sx + WALL, sy, -SLAB, height, side=+1)
    b.wall_y(0.0, sy, 0.0, -SLAB, height, side=-1)
    b.wall_y(0.0, sy, sx, -SLAB, height, side=+1)
    b.box(-WALL, -WALL, height, sx + WALL, sy + WALL, height + WALL, "ceiling")
    t = (1.5, 1.5, 2.7, 2.3)   # table footprint x0 y0 x1 y1
    b.box(t[0], t[1], 0.72, t[2], t[3], 0.75, "table_top")
    for lx, ly in [(t[0], t[1]), (t[2] - 0.05, t[1]), (t[0], t[3] - 0.05), (t[2] - 0.05, t[3] - 0.05)]:
        b.box(lx, ly, 0.0, lx + 0.05, ly + 0.05, 0.72, "table_leg")
    c = (4.8, 3.8, 5.8, 4.4)
    b.box(c[0], c[1], 0.0, c[2], c[3], 2.0, "cabinet")
    p = (0.3, 3.6, 1.5, 4.7)
    b.box(p[0], p[1], 0.0, p[2], p[3], 0.15, "platform")
    for x, y in [(1.0, 1.0), (4.5, 1.2), (3.5, 3.0), (0.8, 3.2)]:
        b.station(x, y, 1.5)
    return b.build({"table_top": t, "table_height": 0.75, "cabinet": c, "cabinet_height": 2.0,
                    "platform": p, "platform_height": 0.15, "ceiling_z": height,
                    "room": (0.0, 0.0, sx, sy)})


def sample_building() -> Scene:
    """The embedded sample (assets/sample_scan.ply): an L-shaped route. Leg 1 runs along +x
    (y in [0, 1.6]) with a 2 cm door threshold and a dust bin; at its end leg 2 turns to +y
    (x in [5.4, 7.0]): a flat stretch, a 5 degree ramp, a landing and 8 steps
    (riser 0.16, tread 0.28) up to a top landing. No ceiling (easy to view)."""
    b = SceneBuilder()
    w, xa = 1.6, 7.0                 # corridor clear width, leg 1 length
    x0b = xa - w                      # leg 2's west face
    ramp_y0, ramp_run, ang = 2.6, 2.5, 5.0
    rise = ramp_run * math.tan(math.radians(ang))
    land_y0, land_y1 = ramp_y0 + ramp_run, ramp_y0 + ramp_run + 1.2
    b.floor(-WALL, -WALL, xa + WALL, w)
    b.floor(x0b - WALL, w, xa + WALL, ramp_y0)
    b.slab((x0b + w / 2, ramp_y0, 0.0), (x0b + w / 2, ramp_y0 + ramp_run, rise), w + 2 * WALL,
           name="ramp")
    b.floor(x0b - WALL, land_y0, xa + WALL, land_y1, rise, name="landing")
    flight = _stairs_along(b, "y", land_y1, x0b, w, rise, 8, 0.16, 0.28, 1.2)
    y_end = flight["end"] + 1.2
    top = flight["top_z"] + 2.5
    # Walls: leg 1 south and west, leg 1 north up to the corner, leg 2 east and west, end.
    b.wall_x(-WALL, xa + WALL, 0.0, -SLAB, 2.5, side=-1)
    b.wall_y(-WALL, w, 0.0, -SLAB, 2.5, side=-1)
    b.wall_x(-WALL, x0b, w, -SLAB, 2.5, side=+1)
    b.wall_y(0.0, y_end, xa, -SLAB - 0.3, top, side=+1)
    b.wall_y(w, y_end, x0b, -SLAB - 0.3, top, side=-1)
    b.wall_x(x0b - WALL, xa + WALL, y_end, -SLAB - 0.3, top, side=+1)
    thr_x0 = 2.5
    b.box(thr_x0, 0.0, 0.0, thr_x0 + 0.1, w, 0.02, "threshold")
    bin_fp = (4.0, w - 0.45, 4.4, w - 0.05)
    b.box(bin_fp[0], bin_fp[1], 0.0, bin_fp[2], bin_fp[3], 0.6, "bin")
    for x, y, z in [(1.2, 0.8, 1.5), (4.2, 0.6, 1.5), (x0b + 0.8, 1.2, 1.5),
                    (x0b + 0.8, ramp_y0 + 1.2, rise / 2 + 1.5),
                    (x0b + 0.8, flight["end"] + 0.6, flight["top_z"] + 1.5)]:
        b.station(x, y, z)
    truth = {
        "clear_width": w, "floor_z": 0.0,
        "threshold": {"x0": thr_x0, "x1": thr_x0 + 0.1, "y0": 0.0, "y1": w, "height": 0.02},
        "bin_footprint": bin_fp, "bin_height": 0.6,
        "ramps": [{"angle_deg": ang, "y0": ramp_y0, "y1": ramp_y0 + ramp_run, "z0": 0.0,
                   "z1": rise, "rise": rise, "run": ramp_run,
                   "length": math.hypot(ramp_run, rise), "width": w,
                   "direction": [0.0, 1.0, 0.0]}],
        "landing": {"y0": land_y0, "y1": land_y1, "z": rise},
        "flights": [flight],
        "start": (0.6, w / 2, 0.0), "goal": (x0b + w / 2, y_end - 0.5, flight["top_z"]),
    }
    return b.build(truth)
