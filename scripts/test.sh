#!/usr/bin/env bash
# The README's second command: installs what is missing, builds, and runs every
# test — C++ unit tests (ctest), pytest for the Python layer, the add-on in the
# bpy wheel (Blender 5.x) and in Debian's `blender -b` (3.4), and a bounded
# fuzz run of every file reader. Exits non-zero on any failure.
set -euo pipefail
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cd "$ROOT"
BUILD="${ASISWALK_BUILD_DIR:-$ROOT/build}"
ASISWALK_LINK_ADDON=0 ASISWALK_CMAKE_ARGS="-DASISWALK_BUILD_TESTS=ON ${ASISWALK_CMAKE_ARGS:-}" \
  bash scripts/bootstrap.sh

status=0
echo "== C++ unit tests (ctest)"
ctest --test-dir "$BUILD" --output-on-failure -j2 || status=1

echo "== Python and Blender tests (pytest)"
set +e
"$ROOT/.venv/bin/python" -m pytest "$ROOT/tests" -q -ra "$@"
rc=$?
set -e
if [ $rc -ne 0 ]; then status=1; fi

if [ -x "$ROOT/scripts/fuzz.sh" ]; then
  echo "== fuzzing the file readers (bounded)"
  bash "$ROOT/scripts/fuzz.sh" --seconds "${ASISWALK_FUZZ_SECONDS:-20}" || status=1
fi
exit $status
