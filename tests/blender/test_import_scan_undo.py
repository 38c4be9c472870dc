"""Undo after Import Scan removes the scan: needs Blender with a window (undo is not
initialised in `blender -b`), so Debian's Blender runs under Xvfb (xvfb-run)."""
import shutil
import subprocess
from pathlib import Path

import pytest

from tests_blender_paths import CASES  # noqa: F401  (puts cases/ on sys.path)
from scan_files import stairs_scan, write_ply

SCRIPT = Path(__file__).parent / "scripts" / "undo_import_scan.py"


def test_undo_removes_the_imported_scan(blender_binary, tmp_path):
    xvfb = shutil.which("xvfb-run")
    if xvfb is None:
        pytest.fail("xvfb-run is missing (Debian package xvfb, installed by scripts/bootstrap.sh)")
    positions, colors, _, _ = stairs_scan(2000)
    scan = write_ply(tmp_path / "undo_me.ply", positions, colors)
    proc = subprocess.run([xvfb, "-a", blender_binary, "--factory-startup", "--python",
                           str(SCRIPT), "--", str(scan)],
                          capture_output=True, text=True, timeout=300)
    assert proc.returncode == 0, proc.stdout[-3000:] + proc.stderr[-3000:]
    assert "UNDO-CHECK {'FINISHED'}" in proc.stdout
