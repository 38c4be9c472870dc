#!/usr/bin/env bash
# Installs what is missing (Debian packages, the project's .venv), builds the
# native module (Release, -j2) into addon/asiswalk/, and makes the add-on
# available to Debian's Blender. Safe to run again: each step is skipped when done.
set -euo pipefail
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cd "$ROOT"
say() { printf '\033[1m[asiswalk]\033[0m %s\n' "$*"; }

APT_PACKAGES=(build-essential cmake git pkg-config python3-dev python3-venv python3-numpy
  python3-pytest blender libopenvdb-dev libboost-iostreams-dev libtbb-dev libeigen3-dev
  libnanoflann-dev libpcl-dev doctest-dev clang libclang-rt-14-dev xvfb xauth ffmpeg)
missing=()
for p in "${APT_PACKAGES[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if ((${#missing[@]})); then
  say "installing Debian packages: ${missing[*]}"
  SUDO=""; [ "$(id -u)" = 0 ] || SUDO="sudo"
  $SUDO apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"
fi

VENV="$ROOT/.venv"
REQ="$ROOT/scripts/requirements.txt"
if [ ! -x "$VENV/bin/python" ]; then
  say "creating $VENV from /usr/bin/python3"
  /usr/bin/python3 -m venv "$VENV"
fi
stamp="$VENV/.requirements.sha256"
want="$(sha256sum "$REQ" | cut -d' ' -f1)"
if [ "$(cat "$stamp" 2>/dev/null)" != "$want" ]; then
  say "installing Python packages into .venv"
  "$VENV/bin/python" -m pip install -q --no-cache-dir --upgrade pip
  "$VENV/bin/python" -m pip install -q --no-cache-dir -r "$REQ"
  echo "$want" > "$stamp"
fi
# `python -m asiswalk` in the venv finds the package in addon/.
site="$("$VENV/bin/python" -c 'import sysconfig; print(sysconfig.get_paths()["purelib"])')"
echo "$ROOT/addon" > "$site/asiswalk-addon.pth"

BUILD="${ASISWALK_BUILD_DIR:-$ROOT/build}"
mkdir -p "$BUILD"
say "building native module (Release, -j2) in $BUILD"
cmake -S "$ROOT" -B "$BUILD" -DCMAKE_BUILD_TYPE=Release \
  -DPython3_EXECUTABLE="$VENV/bin/python" ${ASISWALK_CMAKE_ARGS:-} > "$BUILD/configure.log" 2>&1 \
  || { cat "$BUILD/configure.log"; exit 1; }
cmake --build "$BUILD" -j2

# Debian's Blender finds the add-on in its user add-on folder (a link to addon/asiswalk).
# A folder or a link of someone else's is left alone. The tests do not need it
# (they put addon/ on sys.path) and set ASISWALK_LINK_ADDON=0 to write nothing outside the clone.
if [ "${ASISWALK_LINK_ADDON:-1}" = 1 ] && command -v blender >/dev/null; then
  bver="$(blender --version 2>/dev/null | sed -n 's/^Blender \([0-9]*\.[0-9]*\).*/\1/p' | head -1)"
  if [ -n "$bver" ]; then
    addons="${XDG_CONFIG_HOME:-$HOME/.config}/blender/$bver/scripts/addons"
    link="$addons/asiswalk"
    mkdir -p "$addons"
    if [ ! -e "$link" ] && [ ! -L "$link" ]; then
      ln -s "$ROOT/addon/asiswalk" "$link"
      say "add-on linked into Blender $bver: $link"
    elif [ "$(readlink -f "$link")" != "$(readlink -f "$ROOT/addon/asiswalk")" ]; then
      say "note: $link exists and is not this checkout's add-on; left as it is"
    fi
  fi
fi
