"""Runs pytest inside Blender: blender -b --factory-startup -P this.py -- PYTEST_ARGS...

Debian's Blender runs the system Python, whose pytest (python3-pytest) it uses.
The exit code is pytest's, so the outer test (test_in_blender_binary.py) sees failures.
"""
import os
import sys

import pytest

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
sys.path.insert(0, os.path.join(ROOT, "addon"))
args = sys.argv[sys.argv.index("--") + 1:] if "--" in sys.argv else []
code = pytest.main(["-p", "no:cacheprovider", "--rootdir", ROOT] + args)
sys.stdout.flush()
os._exit(int(code))  # leave without Blender's own shutdown noise deciding the code
