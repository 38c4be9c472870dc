"""Simulated terrestrial laser scans of box scenes (issue 3 item 8), over the native core.

``simulate_scan(scene, stations=None, options=None)`` casts rays on fixed angular steps from
each station (so density falls with range), keeps the first hit (occlusion), adds Gaussian
range noise and a small angular jitter, and drops hits beyond ``max_range``. Same scene,
stations and seed -> the same points, whatever the thread count.
"""
from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from .native import native

__all__ = ["ScanOptions", "SimulatedScan", "simulate_scan"]


@dataclass
class ScanOptions:
    horizontal_step_deg: float = 0.2   # azimuth step, degrees, (0.005, 10]
    vertical_step_deg: float = 0.2     # elevation step, degrees, (0.005, 10]
    min_elevation_deg: float = -89.0   # degrees, [-90, max_elevation_deg)
    max_elevation_deg: float = 89.0    # degrees, (min_elevation_deg, 90]
    min_range: float = 0.3             # metres, nearer hits dropped
    max_range: float = 40.0            # metres, farther hits dropped
    range_noise_sigma: float = 0.0025  # metres (2.5 mm)
    angular_jitter: float = 0.1        # fraction of a step, [0, 0.5]
    seed: int = 1
    threads: int = 0                   # 0 = all cores


@dataclass
class SimulatedScan:
    positions: np.ndarray          # (N, 3) float32, metres
    station: np.ndarray            # (N,) int32, index into stations
    stations: np.ndarray           # (S, 3) float32, scanner positions
    rays_cast: int = 0
    options: ScanOptions = field(default_factory=ScanOptions)

    def __len__(self) -> int:
        return int(self.positions.shape[0])


def _f32(a, cols, name):
    a = np.ascontiguousarray(np.asarray(a, dtype=np.float32))
    if a.ndim == 1 and cols and a.size == cols:
        a = a.reshape(1, cols)
    return a


def simulate_scan(scene, stations=None, options: ScanOptions | None = None,
                  progress=None) -> SimulatedScan:
    """Scan ``scene`` (a :class:`asiswalk.core.scenes.Scene`, or anything with
    ``box_center`` (B,3), ``box_half`` (B,3), ``box_axes`` (B,9) and ``stations`` (S,3))
    from ``stations`` (default: the scene's own)."""
    options = options or ScanOptions()
    if stations is None:
        stations = scene.stations
    st = _f32(stations, 3, "stations")
    positions, station, rays = native.simulate_scan(
        _f32(scene.box_center, 3, "box_center"), _f32(scene.box_half, 3, "box_half"),
        _f32(scene.box_axes, 9, "box_axes"), st,
        horizontal_step_deg=options.horizontal_step_deg,
        vertical_step_deg=options.vertical_step_deg,
        min_elevation_deg=options.min_elevation_deg, max_elevation_deg=options.max_elevation_deg,
        min_range=options.min_range, max_range=options.max_range,
        range_noise_sigma=options.range_noise_sigma, angular_jitter=options.angular_jitter,
        seed=int(options.seed), threads=int(options.threads), progress=progress)
    return SimulatedScan(positions=positions, station=station, stations=st, rays_cast=int(rays),
                         options=options)
