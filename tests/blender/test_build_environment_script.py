"""blender_scripts/build_environment.py run as a user runs it: Debian's `blender -b`."""
import json
import subprocess
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]
SCRIPT = ROOT / "blender_scripts" / "build_environment.py"
SAMPLE = ROOT / "assets" / "sample_scan.ply"


def run_script(blender, *args, timeout=300):
    cmd = [blender, "-b", "--factory-startup", "-P", str(SCRIPT), "--"] + [str(a) for a in args]
    return subprocess.run(cmd, capture_output=True, text=True, timeout=timeout)


def test_sample_scan_environment_route_and_preview(blender_binary, tmp_path):
    out, png = tmp_path / "site.blend", tmp_path / "site.png"
    proc = run_script(blender_binary, "--scan", SAMPLE, "--out", out, "--render", png,
                      "--start", "0.6,0.8,0", "--goal", "6.2,9.24,1.66",
                      "--resolution", "320x180")
    assert proc.returncode == 0, proc.stdout[-3000:] + proc.stderr[-3000:]
    assert "1 flights, 1 ramps" in proc.stdout
    assert png.is_file() and out.is_file() and not (tmp_path / "site.blend1").exists()
    assert (tmp_path / "site_sample_scan.asiswalk_env" / "model.json").is_file()
    probe = ("import bpy, json\n"
             "print('PROBE' + json.dumps({c.name: sorted(o.name for o in c.objects)"
             " for c in bpy.data.collections}))\n")
    check = subprocess.run([blender_binary, "-b", str(out), "--python-expr", probe],
                           capture_output=True, text=True, timeout=120)
    line = next(l for l in check.stdout.splitlines() if l.startswith("PROBE"))
    collections = json.loads(line[len("PROBE"):])
    assert collections["asiswalk environment sample_scan"] == [
        "sample_scan flight 1 treads", "sample_scan nav graph", "sample_scan walk surfaces"]
    route = collections["asiswalk route sample_scan"]
    assert "route trajectory" in route and any(n.startswith("route path (cost") for n in route)


def test_unreachable_goal_exits_6_with_the_blend_written(blender_binary, tmp_path):
    out = tmp_path / "x.blend"
    proc = run_script(blender_binary, "--scan", SAMPLE, "--out", out,
                      "--start", "0.6,0.8,0", "--goal", "60,90,0")
    assert proc.returncode == 6, proc.stderr[-3000:]
    (line,) = [l for l in proc.stderr.splitlines() if l.startswith("build_environment:")]
    assert "goal" in line and "Traceback" not in proc.stderr
    assert out.is_file()


def test_start_without_goal_exits_2(blender_binary, tmp_path):
    proc = run_script(blender_binary, "--scan", SAMPLE, "--out", tmp_path / "x.blend",
                      "--start", "0,0,0")
    assert proc.returncode == 2
    assert any("--start and --goal" in l for l in proc.stderr.splitlines())
    assert not (tmp_path / "x.blend").exists()
