"""blender_scripts/checkout_addon.py: a headless script loads its own checkout's add-on even
when another ``asiswalk`` (a user add-on link to another checkout) is earlier on sys.path
and already imported, with its own ``asiswalk._native``."""
import json
import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]

PROBE = r"""
import json, sys
sys.path.insert(0, sys.argv[1])           # the 'other checkout', as Blender's addons path
import asiswalk, asiswalk._native        # the stale package and its native module
assert asiswalk.STALE
sys.path.insert(0, sys.argv[2])
from checkout_addon import import_checkout_asiswalk
mod = import_checkout_asiswalk()
import asiswalk as again
from asiswalk.core.native import native
print("PROBE" + json.dumps({"file": mod.__file__, "same": mod is again,
                            "stale": hasattr(mod, "STALE"), "path0": sys.path[0],
                            "native": native.__file__,
                            "unregistered": sys.modules.get("stale_log") is not None}))
"""


def test_own_checkout_wins_over_an_imported_other_asiswalk(tmp_path):
    other = tmp_path / "addons" / "asiswalk"
    other.mkdir(parents=True)
    (other / "__init__.py").write_text(
        "import sys, types\nSTALE = True\n"
        "def unregister():\n    sys.modules['stale_log'] = types.ModuleType('stale_log')\n")
    (other / "_native.py").write_text("STALE = True\n")
    proc = subprocess.run([sys.executable, "-c", PROBE, str(other.parent),
                           str(ROOT / "blender_scripts")],
                          capture_output=True, text=True, timeout=120)
    assert proc.returncode == 0, proc.stderr[-3000:]
    line = next(l for l in proc.stdout.splitlines() if l.startswith("PROBE"))
    info = json.loads(line[len("PROBE"):])
    assert Path(info["file"]).resolve() == (ROOT / "addon" / "asiswalk" / "__init__.py").resolve()
    assert info["same"] and not info["stale"]
    assert info["path0"] == str(ROOT / "addon")
    assert not info["native"].endswith("_native.py")      # the stale native module was dropped
    assert info["unregistered"]                            # the other add-on was unregistered
