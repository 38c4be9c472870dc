#!/usr/bin/env bash
# The README's first command (the main job): installs what is missing and builds
# (scripts/bootstrap.sh), then runs headless Blender on the embedded sample —
# for now: imports the sample scan assets/sample_scan.ply into
# out/sample_scan.blend and renders out/sample_scan_preview.png — and prints
# where they are. Running it again replaces its own outputs in out/.
#   ASISWALK_SKIP_BOOTSTRAP=1  skip the install/build step (already done)
#   ASISWALK_BLENDER=PATH      another Blender than `blender` on PATH
set -euo pipefail
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cd "$ROOT"
say() { printf '\033[1m[asiswalk]\033[0m %s\n' "$*"; }

if [ "${ASISWALK_SKIP_BOOTSTRAP:-0}" != 1 ]; then
  bash scripts/bootstrap.sh
fi

BLENDER="${ASISWALK_BLENDER:-blender}"
SCAN="$ROOT/assets/sample_scan.ply"
OUT="$ROOT/out"
[ -f "$SCAN" ] || { echo "demo: error: the sample scan $SCAN is missing" >&2; exit 1; }
mkdir -p "$OUT"

say "importing the sample scan into Blender (headless)"
start=$(date +%s)
LOG="$OUT/sample_scan.log"   # Blender's own chatter (GL/EGL notes) goes here
if ! "$BLENDER" -b --factory-startup -P "$ROOT/blender_scripts/import_scan.py" -- \
    --scan "$SCAN" --out "$OUT/sample_scan.blend" --render "$OUT/sample_scan_preview.png" \
    --cutaway 0.6 --overwrite > "$LOG" 2>&1; then
  grep '^import_scan: error' "$LOG" >&2 || tail -n 20 "$LOG" >&2
  echo "demo: error: the headless import failed (full log: $LOG)" >&2
  exit 1
fi
grep '^asiswalk:' "$LOG" || true
say "building the environment model and a route over it (headless)"
LOG2="$OUT/sample_environment.log"
if ! "$BLENDER" -b --factory-startup -P "$ROOT/blender_scripts/build_environment.py" -- \
    --scan "$SCAN" --start 0.6,0.8,0 --goal 6.2,9.24,1.66 \
    --out "$OUT/sample_environment.blend" --render "$OUT/sample_environment.png" \
    --overwrite > "$LOG2" 2>&1; then
  grep '^build_environment: error' "$LOG2" >&2 || tail -n 20 "$LOG2" >&2
  echo "demo: error: the headless environment build failed (full log: $LOG2)" >&2
  exit 1
fi
say "done in $(( $(date +%s) - start )) s:"
say "  scene:   $OUT/sample_scan.blend   (open it in Blender; the scan is the object \"sample_scan\")"
say "  preview: $OUT/sample_scan_preview.png"
say "  model:   $OUT/sample_environment.blend   (walk surfaces, navigation graph, stair treads, route)"
say "  picture: $OUT/sample_environment.png"
