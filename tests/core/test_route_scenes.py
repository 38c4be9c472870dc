"""Routes end to end: simulated scans of box scenes -> build_environment -> find_route, and
the ``python -m asiswalk route`` command on a saved model."""
import json
import os
import subprocess
import sys

import numpy as np
import pytest

import asiswalk
from asiswalk.core.native import native

environment = pytest.importorskip("asiswalk.core.environment",
                                  reason="the environment model builder (issue 4) has not landed")
if not hasattr(native, "build_environment_model"):
    pytest.skip("the native module has no build_environment_model (issue 4 not built)",
                allow_module_level=True)

from asiswalk.core import scenes  # noqa: E402
from asiswalk.core.scanner_sim import ScanOptions, simulate_scan  # noqa: E402

from test_route import band_clearance, bending, resample  # noqa: E402

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
COARSE = ScanOptions(horizontal_step_deg=0.4, vertical_step_deg=0.4)


def true_floor(flight, x):
    """z of the stairs scene's floor under plan x (bottom landing, treads, top landing)."""
    z = np.where(x < flight["start"], flight["bottom_z"], flight["top_z"])
    for tread in flight["treads"]:
        z = np.where((x >= tread["start"]) & (x < tread["end"]), tread["z"], z)
    return z


def model_of(scene):
    return asiswalk.build_environment(simulate_scan(scene, options=COARSE).positions)


@pytest.fixture(scope="module")
def corridor():
    scene = scenes.l_corridor()
    return scene, model_of(scene)


@pytest.fixture(scope="module")
def stairs():
    scene = scenes.stairs()
    return scene, model_of(scene)


def test_l_corridor_with_bin_scan_to_route(corridor):
    scene, model = corridor
    t = scene.truth
    r = asiswalk.find_route(model, t["start"], t["goal"])
    assert r.path_count >= 1 and not r.bound_hit
    # Through both legs: from leg A's start to leg B's end.
    np.testing.assert_allclose(r.positions[0, :2], t["start"][:2], atol=0.4)
    np.testing.assert_allclose(r.positions[-1, :2], t["goal"][:2], atol=0.4)
    np.testing.assert_allclose(r.surface_height, 0.0, atol=0.05)
    # Clear of the scanned walls and the bin by half width + margin (0.35 m).
    clear = band_clearance(r.positions, r.surface_height, model.obstacle_points)
    assert clear >= 0.35 - 0.01
    x0, y0, x1, y1 = t["bin_footprint"]
    beside = (r.positions[:, 0] > x0) & (r.positions[:, 0] < x1)
    assert beside.any() and np.all(r.positions[beside, 1] <= y0 - 0.35 + 0.01)
    assert bending(r.positions) < bending(resample(r.initial_points, 0.1))


def test_stairs_scan_climbs_and_step_free_refuses(stairs):
    scene, model = stairs
    t = scene.truth
    r = asiswalk.find_route(model, t["start"], t["goal"])
    top = t["flights"][0]["top_z"]
    assert r.surface_height[0] == pytest.approx(0.0, abs=0.05)
    assert r.surface_height[-1] == pytest.approx(top, abs=0.05)
    assert np.all(np.diff(r.surface_height) >= -0.01)
    np.testing.assert_allclose(r.positions[:, 2] - r.surface_height, 0.9, atol=1e-4)
    assert np.any(model.nav_graph.node_kind[r.path] == 2)   # over stair treads
    # Clear of the side walls by half width + margin (0.35 m), judged against the scene's
    # true floor under each point: the flight's own treads and risers, up to a riser above
    # a sample on the pitch line, are walk surface, not obstacles.
    obstacles = np.asarray(model.obstacle_points)
    clear = band_clearance(r.positions, r.surface_height, obstacles,
                           under=true_floor(t["flights"][0], obstacles[:, 0]))
    assert clear >= 0.35 - 0.01
    assert r.min_clearance_m >= 0.35 and r.tight_samples == 0
    walls = obstacles[(obstacles[:, 1] < 0.02) | (obstacles[:, 1] > t["clear_width"] - 0.02)]
    assert r.min_clearance_m <= band_clearance(r.positions, r.surface_height, walls) + 1e-3
    with pytest.raises(asiswalk.RouteError) as info:
        asiswalk.find_route(model, t["start"], t["goal"], {"step_free": True})
    assert info.value.reason == "disconnected" and info.value.separated_by_constraints


def test_ramps_scan_is_step_free():
    scene = scenes.ramps()
    model = model_of(scene)
    t = scene.truth
    r = asiswalk.find_route(model, t["start"], t["goal"], {"step_free": True})
    assert np.any(model.nav_graph.node_kind[r.path] == 1)   # over ramp nodes
    assert r.surface_height[-1] == pytest.approx(t["goal"][2], abs=0.05)
    with pytest.raises(asiswalk.RouteError) as info:          # 3 and 6 degree ramps
        asiswalk.find_route(model, t["start"], t["goal"], {"max_slope_deg": 2.0})
    assert info.value.reason in ("disconnected", "start_excluded", "goal_excluded")


def run_cli(*args):
    env = dict(os.environ)
    env["PYTHONPATH"] = os.path.join(ROOT, "addon") + os.pathsep + env.get("PYTHONPATH", "")
    return subprocess.run([sys.executable, "-m", "asiswalk", "route", *args], env=env,
                          capture_output=True, text=True, timeout=120)


def test_route_command_prints_json(corridor, tmp_path):
    scene, model = corridor
    folder = str(tmp_path / "corridor_model")
    model.save(folder)
    s = ",".join(str(v) for v in scene.truth["start"])
    g = ",".join(str(v) for v in scene.truth["goal"])
    done = run_cli(folder, "--start", s, "--goal", g, "--beta", "0.7,0.3", "--k", "2")
    assert done.returncode == 0, done.stderr
    out = json.loads(done.stdout)
    assert out["path"][0] == out["start_node"] and out["path"][-1] == out["goal_node"]
    assert len(out["cost"]) == 2 and 0 <= out["cost"][0] <= 1 and 0 <= out["cost"][1] <= 1
    assert out["path_count"] >= 1 and out["bound_hit"] is False
    assert len(out["positions"]) == out["sample_count"] > 50
    assert out["options"]["beta"] == [0.7, 0.3]
    # The same route as in-process.
    r = asiswalk.find_route(model, scene.truth["start"], scene.truth["goal"], {"beta": (0.7, 0.3)})
    assert out["path"] == [int(v) for v in r.path]
    far = run_cli(folder, "--start", "50,50,0", "--goal", g, "--summary")
    assert far.returncode == 2 and far.stderr.startswith("asiswalk: start")
    bad = run_cli(folder, "--start", s, "--goal", g, "--beta", "2,0")
    assert bad.returncode == 2 and "beta" in bad.stderr
