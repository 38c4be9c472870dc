"""Puts tests/blender/cases on sys.path so subprocess tests share its scan writers."""
import sys
from pathlib import Path

CASES = Path(__file__).parent / "cases"
if str(CASES) not in sys.path:
    sys.path.insert(0, str(CASES))
