"""Simulated scans of the known-geometry scenes, each modelled once per test session
(shared by the environment-model tests; coarse 0.4 degree scans keep them fast)."""
from __future__ import annotations

import functools

from asiswalk.core import scanner_sim, scenes
from asiswalk.core.environment import build_environment

STEP_DEG = 0.4


@functools.lru_cache(maxsize=None)
def scene_and_model(name: str, **kwargs):
    scene = getattr(scenes, name)(**kwargs)
    options = scanner_sim.ScanOptions(horizontal_step_deg=STEP_DEG, vertical_step_deg=STEP_DEG)
    scan = scanner_sim.simulate_scan(scene, options=options)
    return scene, build_environment(scan)


def stairs(n_steps=10, riser=0.17, tread=0.28):
    return scene_and_model("stairs", n_steps=n_steps, riser=riser, tread=tread)
