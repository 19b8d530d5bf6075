#!/usr/bin/env bash
# docs/envmaps.md "Writing EXR": where the time of `s2l2 envmap convert` goes, in one run.
#
#   bench/exr_write.sh [SRC_WxH] [DST_WxH] [RUNS]     (default 256x128 6144x1024 1)
#
# 1. examples/exr_write.rs: resampling time (1, 2 threads), then write time and size for every
#    compression in f32 and f16 on 1 and 2 compression threads (1 thread = the write before
#    issue 18: exr's sequential path).
# 2. Wall time of the whole CLI (`envmap synth` of the target size, `envmap convert`, default
#    ZIP f32) on 1 and 2 threads; with S2L2_BEFORE=/path/to/old/s2l2 also the old binary.
# 3. With OPENEXR_PYTHON=/path/to/python (a Python with `pip install OpenEXR numpy`):
#    OpenEXR's own write of the same channels (bench/openexr_write.py).
set -euo pipefail
cd "$(dirname "$0")/.."
SRC=${1:-256x128}
DST=${2:-6144x1024}
RUNS=${3:-1}
cargo build --release -q -p s2l2 --features exr,rayon --example exr_write
cargo build --release -q -p s2l2-cli
S2L2=target/release/s2l2
TMP=$(mktemp -d)
trap 'rm -rf "$TMP"' EXIT

echo "## Writing EXR: $(nproc) cores, $(date -u +%Y-%m-%d)"
echo
target/release/examples/exr_write "$SRC" "$DST" "$RUNS"
echo
"$S2L2" envmap synth --mapping equirect --size "$SRC" "$TMP/sky.exr" >/dev/null
wall() { # label, command...
    local label=$1; shift
    local t0 t1
    t0=$(date +%s.%N); "$@" >/dev/null; t1=$(date +%s.%N)
    printf '| %s | %.2f |\n' "$label" "$(echo "$t1 - $t0" | bc)"
}
echo "| command (wall) | time (s) |"
echo "|---|---|"
for t in 1 2; do
    wall "envmap convert --filter nearest --threads $t (zip, f32)" \
        "$S2L2" envmap convert "$TMP/sky.exr" --to cube --size "$DST" --filter nearest --threads "$t" "$TMP/cube.exr"
    wall "envmap convert --filter nearest --threads $t --compression piz --half" \
        "$S2L2" envmap convert "$TMP/sky.exr" --to cube --size "$DST" --filter nearest --threads "$t" --compression piz --half "$TMP/cube_h.exr"
    if [ -n "${S2L2_BEFORE:-}" ]; then
        wall "before: envmap convert --filter nearest --threads $t (zip, f32)" \
            "$S2L2_BEFORE" envmap convert "$TMP/sky.exr" --to cube --size "$DST" --filter nearest --threads "$t" "$TMP/cube_b.exr"
    fi
    wall "envmap synth --size $DST --mapping cube --threads $t (zip, f32)" \
        "$S2L2" envmap synth --mapping cube --size "$DST" --threads "$t" "$TMP/synth.exr"
done
if [ -n "${OPENEXR_PYTHON:-}" ]; then
    echo
    "$OPENEXR_PYTHON" bench/openexr_write.py "$TMP/cube.exr" "$RUNS"
fi
