#!/usr/bin/env bash
# Installs the trajfuse Python module from a build tree into a fresh prefix and
# imports it from there alone (PYTHONPATH = the installed site-packages), as a
# user of an installed trajfuse would.
# Usage: test_install_python.sh CMAKE BUILD_DIR WORK_DIR PYTHON
set -euo pipefail
cmake_bin=$1 build_dir=$2 work=$3 python=$4

rm -rf "$work"
mkdir -p "$work"
"$cmake_bin" --install "$build_dir" --prefix "$work/prefix" --component trajfuse_python >"$work/install.log" 2>&1 ||
  { cat "$work/install.log" >&2; echo "test_install_python: install failed" >&2; exit 1; }
module=$(find "$work/prefix" -name 'trajfuse*.so' | head -n 1)
if [ -z "$module" ]; then
  echo "test_install_python: no trajfuse module under $work/prefix" >&2
  exit 1
fi
site=$(dirname "$module")
# Run from an empty folder so that nothing but the installed module can be imported.
mkdir -p "$work/empty"
cd "$work/empty"
PYTHONPATH="$site" "$python" - "$site" <<'PY'
import sys
import numpy as np
import trajfuse

site = sys.argv[1]
assert trajfuse.__file__.startswith(site), f"imported {trajfuse.__file__}, not the installed module under {site}"
# A vehicle driving straight at 10 m/s along +x, 8 points 0.5 s apart.
h = np.stack([np.arange(8) * 5.0, np.zeros(8)], axis=1)[None, :, :]
out = trajfuse.candidates(h)
cands = out["candidates"]
assert cands.shape == (1, 5, 6, 2), cands.shape
assert abs(out["mode_probs"].sum() - 1.0) < 1e-12
# Straight, level history: every candidate's last step stays ahead of "now" (x > 35).
assert (cands[0, :, -1, 0] > 35.0).all(), cands[0, :, -1]
print("installed module OK:", trajfuse.__file__)
PY
