"""The preview helpers: cutaway, subsample, height colours, camera framing."""
import numpy as np

import bpy

from asiswalk.blender import preview


def test_cutaway_keeps_floors_and_steps_and_drops_walls():
    x = np.repeat(np.arange(0.25, 6.0, 0.5), 20)
    floor = np.stack([x, np.full_like(x, 0.25), np.where(x < 3, 0.0, 0.17 * (x // 0.5 - 5))], 1)
    rise = np.tile(np.linspace(0.1, 2.5, 20), 12)          # a wall over every floor cell
    wall = np.stack([x, np.full_like(x, 0.25), floor[:, 2] + rise], 1)
    points = np.vstack([floor, wall])
    keep = preview.cutaway(points, 0.6)
    kept = points[keep]
    assert set(keep[keep < len(floor)]) == set(range(len(floor)))        # every floor point
    kept_walls = keep[keep >= len(floor)] - len(floor)
    assert np.all(rise[kept_walls] < 0.6) and set(np.nonzero(rise < 0.6)[0]) == set(kept_walls)


def test_subsample_is_even_and_bounded():
    assert list(preview.subsample(5, 10)) == [0, 1, 2, 3, 4]
    pick = preview.subsample(1_000_001, 1000)
    assert len(pick) == 1000 and pick[0] == 0 and pick[-1] == 1_000_000


def test_height_colours_run_from_blue_to_red():
    colors = preview.height_colors(np.array([[0, 0, 0.0], [0, 0, 1.0]], dtype=np.float32))
    assert colors[0, 2] > colors[0, 0] and colors[1, 0] > colors[1, 2]


def test_camera_frames_every_point():
    points = np.random.default_rng(0).uniform([-3, 2, 0], [9, 5, 3], (500, 3))
    cam = preview.frame_camera(bpy.context.scene, points, (400, 200))
    inverse = np.array(cam.matrix_world.inverted())
    local = points @ inverse[:3, :3].T + inverse[:3, 3]
    half_w = cam.data.ortho_scale / 2
    assert np.all(local[:, 2] < -cam.data.clip_start)                  # in front of it
    assert np.all(-local[:, 2] < cam.data.clip_end)
    assert np.all(np.abs(local[:, 0]) <= half_w) and np.all(np.abs(local[:, 1]) <= half_w / 2)
    assert np.abs(local[:, 0]).max() > 0.9 * half_w or np.abs(local[:, 1]).max() > 0.9 * half_w / 2
