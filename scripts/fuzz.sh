#!/usr/bin/env bash
# Builds every libFuzzer target (native/fuzz/fuzz_*.cpp) with clang + ASan in
# build-fuzz/ and runs each for a bounded time. Seeds are taken at run time
# from ../shared/data (where present; never copied into the repo) plus small
# generated files. Exits non-zero if any target crashes.
#   bash scripts/fuzz.sh [--seconds N]   (default 20 per target)
set -euo pipefail
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
SECONDS_PER=20
while [ $# -gt 0 ]; do
  case "$1" in
    --seconds) SECONDS_PER="$2"; shift 2 ;;
    --seconds=*) SECONDS_PER="${1#*=}"; shift ;;
    *) echo "fuzz.sh: unknown argument $1" >&2; exit 2 ;;
  esac
done
BUILD="${ASISWALK_FUZZ_BUILD_DIR:-$ROOT/build-fuzz}"
SHARED="$ROOT/../shared/data"
CXX_BIN="$(command -v clang++-14 || command -v clang++ || true)"
if [ -z "$CXX_BIN" ]; then
  echo "fuzz.sh: clang++ not found (apt-get install clang-14 libclang-rt-14-dev)" >&2
  exit 1
fi

echo "== fuzz: building with $CXX_BIN in $BUILD"
mkdir -p "$BUILD"
cmake -S "$ROOT" -B "$BUILD" -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCMAKE_CXX_COMPILER="$CXX_BIN" \
  -DASISWALK_BUILD_FUZZ=ON -DASISWALK_BUILD_TESTS=OFF -DASISWALK_BUILD_PYTHON=OFF \
  -DASISWALK_BUILD_BENCH=OFF \
  -DCMAKE_CXX_FLAGS="-fsanitize=address,fuzzer-no-link -fno-omit-frame-pointer" \
  > "$BUILD/configure.log" 2>&1 || { cat "$BUILD/configure.log" >&2; exit 1; }
cmake --build "$BUILD" -j2 --target asiswalk_fuzz_all > "$BUILD/build.log" 2>&1 \
  || { tail -50 "$BUILD/build.log" >&2; exit 1; }

# Small generated seeds, one folder per target (regenerated each run).
SEEDS="$BUILD/seeds"
rm -rf "$SEEDS"
mkdir -p "$SEEDS"
python3 - "$SEEDS" <<'PY'
import os, struct, sys
root = sys.argv[1]
def put(target, name, data):
    os.makedirs(os.path.join(root, target), exist_ok=True)
    with open(os.path.join(root, target, name), "wb") as f:
        f.write(data if isinstance(data, bytes) else data.encode())
hdr = "element vertex 2\nproperty float x\nproperty float y\nproperty float z\nproperty uchar red\nproperty uchar green\nproperty uchar blue\nelement face 1\nproperty list uchar int vertex_indices\n"
put("ply", "ascii.ply", "ply\nformat ascii 1.0\n" + hdr + "end_header\n1 2 3 4 5 6\n7 8 9 1 2 3\n3 0 1 1\n")
body = struct.pack("<fffBBB", 1, 2, 3, 4, 5, 6) + struct.pack("<fffBBB", 7, 8, 9, 1, 2, 3) + struct.pack("<Biii", 3, 0, 1, 1)
put("ply", "le.ply", ("ply\nformat binary_little_endian 1.0\n" + hdr + "end_header\n").encode() + body)
bodyb = struct.pack(">dddBBB", 1, 2, 3, 4, 5, 6) + struct.pack(">dddBBB", 7, 8, 9, 1, 2, 3) + struct.pack(">Biii", 3, 0, 1, 1)
put("ply", "be.ply", ("ply\nformat binary_big_endian 1.0\n" + hdr.replace("float", "double") + "end_header\n").encode() + bodyb)
ph = "VERSION 0.7\nFIELDS x y z rgb intensity\nSIZE 4 4 4 4 4\nTYPE F F F U F\nCOUNT 1 1 1 1 1\nWIDTH 2\nHEIGHT 1\nVIEWPOINT 1 2 3 1 0 0 0\nPOINTS 2\n"
put("pcd", "ascii.pcd", ph + "DATA ascii\n1 2 3 16711680 5\nnan nan nan 0 0\n")
pts = [(1.0, 2.0, 3.0, 0xFF0000, 5.0), (4.0, 5.0, 6.0, 0x00FF00, 6.0)]
aos = b"".join(struct.pack("<fffIf", *p) for p in pts)
put("pcd", "binary.pcd", (ph + "DATA binary\n").encode() + aos)
soa = b"".join(aos[i * 20 + f * 4: i * 20 + f * 4 + 4] for f in range(5) for i in range(2))
lz = b"".join(bytes([len(soa[i:i + 32]) - 1]) + soa[i:i + 32] for i in range(0, len(soa), 32))
put("pcd", "compressed.pcd", (ph + "DATA binary_compressed\n").encode() + struct.pack("<II", len(lz), len(soa)) + lz)
put("text", "a.xyz", "1 2 3\n4 5 6\n")
put("text", "a.pts", "2\n1 2 3 -100 255 0 10\n4 5 6 200 1 2 3\n")
put("text", "a.csv", "x,y,z,intensity\n1,2,3,4\n5,6,7,nan\n")
def las(minor, fmt, n):
    rec = [20, 28, 26, 34, 57, 63, 30, 36, 38, 59, 67][fmt]
    hs = 375 if minor >= 4 else 227
    h = bytearray(hs)
    h[0:4] = b"LASF"; h[24] = 1; h[25] = minor
    struct.pack_into("<HIIBHI", h, 94, hs, hs, 0, fmt, rec, 0 if fmt >= 6 else n)
    struct.pack_into("<ddd", h, 131, 0.01, 0.01, 0.01)
    if minor >= 4:
        struct.pack_into("<Q", h, 247, n)
    body = b"".join(struct.pack("<iiiH", i * 100, i * 200, i * 3, i) + bytes(rec - 14) for i in range(n))
    return bytes(h) + body
put("las", "f3.las", las(2, 3, 3))
put("las", "f7.las", las(4, 7, 3))
put("las", "f0.las", las(0, 0, 2))
PY

# Seeds from the shared data: files whose extension matches the target.
link_seeds() {  # target ext...
  local target="$1"; shift
  mkdir -p "$SEEDS/$target"
  [ -d "$SHARED" ] || return 0
  for ext in "$@"; do
    while IFS= read -r -d '' f; do
      ln -sf "$f" "$SEEDS/$target/shared_$(basename "$f")"
    done < <(find "$SHARED" -type f -iname "*.$ext" -print0)
  done
}

status=0
ran=0
for exe in "$BUILD"/native/fuzz/fuzz_*; do
  [ -x "$exe" ] && [ -f "$exe" ] || continue
  name="$(basename "$exe")"; target="${name#fuzz_}"
  case "$target" in
    text) link_seeds text xyz pts txt csv ;;
    *) link_seeds "$target" "$target" ;;
  esac
  corpus="$BUILD/corpus/$target"
  mkdir -p "$corpus"
  log="$BUILD/$name.log"
  echo "== fuzz: $name for ${SECONDS_PER}s"
  set +e
  (cd "$BUILD" && "$exe" -max_total_time="$SECONDS_PER" -max_len=65536 -timeout=10 \
      -rss_limit_mb=2048 -print_final_stats=1 "$corpus" "$SEEDS/$target") > "$log" 2>&1
  rc=$?
  set -e
  ran=$((ran + 1))
  if [ $rc -ne 0 ]; then
    echo "fuzz.sh: $name FAILED (exit $rc); log $log" >&2
    tail -40 "$log" >&2
    status=1
  else
    grep -E "stat::number_of_executed_units|Done [0-9]+ runs" "$log" | tail -1 || true
  fi
done
if [ $ran -eq 0 ]; then
  echo "fuzz.sh: no fuzz targets were built" >&2
  exit 1
fi
exit $status
