"""Runs every test file of tests/blender/cases inside Debian's `blender -b` (3.4).

One Blender process per file; the test fails with Blender's pytest output.
"""
import subprocess
from pathlib import Path

import pytest

CASES = sorted((Path(__file__).parent / "cases").glob("test_*.py"))


@pytest.mark.parametrize("case", CASES, ids=[c.stem for c in CASES])
def test_case_file_in_blender_binary(case, blender_binary, tmp_path):
    runner = Path(__file__).parent / "run_pytest_in_blender.py"
    cmd = [blender_binary, "-b", "--factory-startup", "--python-exit-code", "3",
           "-P", str(runner), "--", str(case), "-q", "-ra", "--basetemp", str(tmp_path / "t")]
    proc = subprocess.run(cmd, capture_output=True, text=True, timeout=900)
    out = proc.stdout[-20000:] + proc.stderr[-5000:]
    assert proc.returncode == 0, f"{case.name} failed in {blender_binary}:\n{out}"
    assert " passed" in proc.stdout, out
