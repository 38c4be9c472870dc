"""blender_scripts/import_scan.py run as a user runs it: Debian's `blender -b` in a subprocess."""
import json
import subprocess
from pathlib import Path

import matplotlib.image
import numpy as np
import pytest

ROOT = Path(__file__).resolve().parents[2]
SCRIPT = ROOT / "blender_scripts" / "import_scan.py"
from tests_blender_paths import CASES  # noqa: F401,E402  (puts cases/ on sys.path)
from scan_files import stairs_scan, write_ply  # noqa: E402


def run_script(blender, *args, timeout=300):
    cmd = [blender, "-b", "--factory-startup", "-P", str(SCRIPT), "--"] + [str(a) for a in args]
    return subprocess.run(cmd, capture_output=True, text=True, timeout=timeout)


def error_lines(proc):
    return [line for line in proc.stderr.splitlines() if line.startswith("import_scan:")]


@pytest.fixture(scope="module")
def imported(blender_binary, tmp_path_factory):
    """One run of the script on two scans with --render; shared by the checks below."""
    folder = tmp_path_factory.mktemp("import_scan")
    positions, colors, normals, intensity = stairs_scan(20000)
    write_ply(folder / "stairs.ply", positions, colors, normals, intensity)
    write_ply(folder / "more.ply", positions[:2000] + [0.0, 0.0, 2.5], colors[:2000],
              normals[:2000], intensity[:2000])
    out, png = folder / "out" / "scene.blend", folder / "out" / "preview.png"
    proc = run_script(blender_binary, "--scan", folder / "stairs.ply", folder / "more.ply",
                      "--out", out, "--render", png, "--resolution", "480x270")
    return proc, out, png, positions


def test_script_writes_blend_and_png(imported):
    proc, out, png, _ = imported
    assert proc.returncode == 0, proc.stdout[-3000:] + proc.stderr[-3000:]
    assert error_lines(proc) == []
    assert out.is_file() and png.is_file()
    assert "22000 points from 2 file(s)" in proc.stdout


def test_preview_shows_the_points_where_the_camera_frames_them(imported):
    proc, _, png, _ = imported
    assert proc.returncode == 0, proc.stderr[-3000:]
    pixels = matplotlib.image.imread(str(png))[:, :, :3].astype(np.float64)    # sRGB in [0, 1]
    assert pixels.shape == (270, 480, 3)
    background = np.median(pixels.reshape(-1, 3), axis=0)           # the world colour
    assert np.all(background < 0.35)
    points = np.abs(pixels - background).sum(axis=2) > 0.15
    assert points.mean() > 0.05                                     # points are visible
    cols = np.nonzero(points.any(axis=0))[0]
    rows = np.nonzero(points.any(axis=1))[0]
    # the camera frames the cloud: it fills the width or the height, and is not cut off
    assert cols[-1] - cols[0] > 0.85 * 480 or rows[-1] - rows[0] > 0.85 * 270
    assert cols[0] > 0 and cols[-1] < 479 and rows[0] > 0 and rows[-1] < 269
    # coloured by the scan: red grows with x, which runs left to right in this view
    red = np.where(points, pixels[:, :, 0], np.nan)
    middle = (cols[0] + cols[-1]) // 2
    left, right = np.nanmean(red[:, cols[0]:middle - 40]), np.nanmean(red[:, middle + 40:])
    assert right > left + 0.3


def test_reopened_blend_has_the_scan_object(imported, blender_binary):
    proc, out, _, positions = imported
    assert proc.returncode == 0, proc.stderr[-3000:]
    probe = ("import bpy, json, numpy as np\n"
             "o = bpy.data.objects['stairs']\n"
             "co = np.empty(len(o.data.vertices) * 3, np.float32)\n"
             "o.data.vertices.foreach_get('co', co)\n"
             "print('PROBE' + json.dumps({'n': len(o.data.vertices), 'first': co[:3].tolist(),"
             " 'origin': list(o['asiswalk_origin']), 'attrs': sorted(a.name for a in"
             " o.data.attributes if not a.name.startswith('.')),"
             " 'camera': bpy.context.scene.camera.name if bpy.context.scene.camera else None,"
             " 'objects': sorted(x.name for x in bpy.data.objects)}))\n")
    check = subprocess.run([blender_binary, "-b", str(out), "--python-expr", probe],
                           capture_output=True, text=True, timeout=120)
    line = next(l for l in check.stdout.splitlines() if l.startswith("PROBE"))
    info = json.loads(line[len("PROBE"):])
    assert info["n"] == 22000
    np.testing.assert_allclose(info["first"], positions[0], atol=1e-6)
    assert info["origin"] == [0.0, 0.0, 0.0]
    assert {"color", "intensity", "scan_normal"} <= set(info["attrs"])
    assert info["camera"] == "asiswalk preview camera"
    assert info["objects"] == ["asiswalk preview camera", "stairs"]   # no leftovers


def test_existing_output_is_kept_without_overwrite(imported, blender_binary, tmp_path):
    proc, out, _, _ = imported
    assert proc.returncode == 0
    before = out.stat().st_mtime_ns
    again = run_script(blender_binary, "--scan", out.parent.parent / "stairs.ply", "--out", out)
    assert again.returncode == 3
    (line,) = error_lines(again)
    assert "exists" in line and "--overwrite" in line and str(out) in line
    assert out.stat().st_mtime_ns == before


def test_missing_scan_exits_1_with_one_line_naming_it(blender_binary, tmp_path):
    proc = run_script(blender_binary, "--scan", tmp_path / "absent.ply", "--out",
                      tmp_path / "x.blend")
    assert proc.returncode == 1
    (line,) = error_lines(proc)
    assert "absent.ply" in line
    assert "Traceback" not in proc.stderr
    assert not (tmp_path / "x.blend").exists()


def test_bad_scan_exits_1_with_one_line_naming_it(blender_binary, tmp_path):
    bad = tmp_path / "broken.ply"
    bad.write_bytes(b"ply\nformat binary_little_endian 1.0\nelement vertex 50\n"
                    b"property float x\nproperty float y\nproperty float z\nend_header\n"
                    + bytes(100))
    proc = run_script(blender_binary, "--scan", bad, "--out", tmp_path / "x.blend")
    assert proc.returncode == 1
    (line,) = error_lines(proc)
    assert "broken.ply" in line
    assert "Traceback" not in proc.stderr
    assert not (tmp_path / "x.blend").exists()


def test_bad_arguments_exit_2_with_one_line(blender_binary, tmp_path):
    proc = run_script(blender_binary, "--out", tmp_path / "x.blend")
    assert proc.returncode == 2
    (line,) = error_lines(proc)
    assert "--scan" in line
