#!/usr/bin/env bash
# Render benchmark on the GPU machine: the full render sweep (accuracy vs time), scaling, effect cost and
# the done-when figure "teapot penink 1920x1080 vs a flat-colour shader of the same mesh", written to $OUT.
#
# Run from the project root after the GUIDE section 5 setup (GL loader .debs unpacked, wheels installed into
# /tmp/site, __EGL_VENDOR_LIBRARY_FILENAMES set):
#     OUT=/some/dir bash bench/bench_gpu.sh
# Writes $OUT/render_bench_gpu.csv, .md, .png, _headline.csv, _scaling.csv, _effects.csv and .log, and prints
#     teapot penink 1920x1080: X ms (Y fps) vs flat Z ms: ratio R (...)
# No pip install, no network: needs numpy, Pillow, scipy, scikit-image, opencv, matplotlib (there) and the carried
# moderngl, glcontext, trimesh, PyOpenGL, click, tqdm, imageio. pyrender is not there: the peer row is skipped.
set -euo pipefail
: "${OUT:?set OUT to the output directory}"
mkdir -p "$OUT"
export PYTHONPATH="${PYTHONPATH:-/tmp/site:$PWD}"
export HATCHGEN_CACHE="${HATCHGEN_CACHE:-/tmp/hatchgen-cache}"
export PYOPENGL_PLATFORM=egl
PY="${PYTHON:-python3}"
nvidia-smi --query-gpu=name,driver_version --format=csv,noheader >"$OUT/render_bench_gpu.log" 2>&1 || true
"$PY" -c 'import sys; from renderer.cli import main; sys.exit(main(sys.argv[1:]))' \
    bench --out "$OUT" --name render_bench_gpu --headline-size 1920x1080 --no-peer "$@" 2>&1 \
    | tee -a "$OUT/render_bench_gpu.log"
grep '^teapot penink 1920x1080' "$OUT/render_bench_gpu.log"
