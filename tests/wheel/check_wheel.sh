#!/usr/bin/env bash
# The wheel on its own (issue 17): installed into a fresh venv, its compiled module must need no SUNDIALS shared
# library (readelf's NEEDED entries, ldd's whole tree) and must import and simulate while every SUNDIALS shared
# library of the machine is hidden: an empty file bind-mounted over each, in a private mount namespace.
# Usage: tests/wheel/check_wheel.sh WHEEL [PYTHON]    (PYTHON builds the venv; it must match the wheel's tag)
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
self=$here/$(basename "$0")
examples=$(cd "$here/../../examples" && pwd)

# The part that runs inside the namespace: hide, prove the hiding, then run the examples from the venv.
if [ "${1:-}" = --hidden ]; then
  venv=$2 out=$3 empty=$4; shift 4
  for lib in "$@"; do mount --bind "$empty" "$lib"; done
  for lib in "$@"; do [ ! -s "$lib" ] || { echo "FAIL: $lib is still visible"; exit 1; }; done
  if "$venv/bin/python" -c "import ctypes; ctypes.CDLL('libsundials_cvodes.so.6')" 2>/dev/null; then
    echo "FAIL: libsundials_cvodes.so.6 still loads, the hiding did not work"; exit 1
  fi
  echo "hidden: $# SUNDIALS shared libraries (loading libsundials_cvodes.so.6 now fails)"
  cd "$out"
  env -u LD_LIBRARY_PATH "$venv/bin/python" "$examples/demo_5r.py" | tail -n 2
  env -u LD_LIBRARY_PATH "$venv/bin/nrplanar" run --example line5r --no-figure --animation none --out "$out"
  exit 0
fi

wheel=$(realpath "$1")
python=${2:-python3}
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
echo "== $(basename "$wheel"): $(du -k "$wheel" | cut -f1) kB"
"$python" -m venv "$tmp/venv"
"$tmp/venv/bin/python" -m pip install -q --disable-pip-version-check "$wheel"
so=$(echo "$tmp"/venv/lib/python*/site-packages/nrplanar/_nrplanar*.so)
echo "== readelf -d ${so#"$tmp"/venv/}"
readelf -d "$so" | grep NEEDED
echo "== ldd"
ldd "$so"
if readelf -d "$so" | grep NEEDED | grep -q libsundials || ldd "$so" | grep -q libsundials; then
  echo "FAIL: the module needs a SUNDIALS shared library"; exit 1
fi

# Every SUNDIALS shared object the loader could find: the cache's and the multiarch directory's, as real files.
mapfile -t libs < <({ ldconfig -p | awk '/libsundials_/ {print $NF}'; ls /usr/lib/*/libsundials_*.so* 2>/dev/null; } |
                    xargs -r -n1 readlink -f | sort -u)
: > "$tmp/empty"
mkdir "$tmp/out"
for unshare in "unshare --mount --propagation private" "unshare --user --map-root-user --mount"; do
  if $unshare true 2>/dev/null; then
    echo "== run with SUNDIALS hidden ($unshare)"
    $unshare "$self" --hidden "$tmp/venv" "$tmp/out" "$tmp/empty" "${libs[@]}"
    echo "wheel OK: no SUNDIALS shared library needed, examples ran with them hidden"
    exit 0
  fi
done
# No mount namespace here (an unprivileged container): the weaker check, a run that maps no SUNDIALS library.
echo "== WEAKER CHECK: no mount namespace available, the SUNDIALS shared libraries stay visible;"
echo "   checking instead that a simulating process maps none of them"
cd "$tmp/out"
"$tmp/venv/bin/python" -c "
import sys, nrplanar.cli
nrplanar.cli.main(['run', '--example', 'line5r', '--no-figure', '--animation', 'none', '--out', '.'])
mapped = [line for line in open('/proc/self/maps') if 'libsundials' in line]
sys.exit('FAIL: the run mapped ' + mapped[0] if mapped else 0)"
echo "wheel OK (weaker check): no SUNDIALS shared library needed or mapped"
