"""python -m asiswalk info SCAN... prints counts, bounds, units, origin and fields."""
import json
import os
import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]


def _run(*args):
    env = dict(os.environ, PYTHONPATH=str(ROOT / "addon"))
    return subprocess.run([sys.executable, "-m", "asiswalk", "info", *map(str, args)],
                          capture_output=True, text=True, env=env, cwd=ROOT)


def test_info_json(tmp_path):
    path = tmp_path / "a.xyz"
    path.write_text("1000.5 2 3 10 20 30\n1001.5 4 5 1 2 3\n")
    out = _run(path, "--json")
    assert out.returncode == 0, out.stderr
    info = json.loads(out.stdout)
    assert info["points"] == 2 and info["units"] == "m"
    assert info["origin"] == [1001.0, 0.0, 0.0]  # first point in whole metres; y, z < 1000 m stay
    assert info["bounds_min"] == [1000.5, 2.0, 3.0] and info["bounds_max"] == [1001.5, 4.0, 5.0]
    assert info["fields"] == ["positions", "colors"]


def test_info_text_and_error_exit(tmp_path):
    path = tmp_path / "a.xyz"
    path.write_text("1 2 3\n")
    out = _run(path, "--units", "ft")
    assert out.returncode == 0 and "points:     1" in out.stdout and "ft" in out.stdout
    bad = _run(tmp_path / "missing.ply")
    assert bad.returncode == 2 and "missing.ply: no such file" in bad.stderr
