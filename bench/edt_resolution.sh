#!/usr/bin/env bash
# edt-build's resolution control (issue 17): bench_resolution on real-like grains, the table
# behind the default of edt_build.max_voxels_per_diameter.
# Usage: bench/edt_resolution.sh BIN_DIR OUT_DIR           -> OUT_DIR/edt_resolution.csv
# Inputs (made once, cached in OUT_DIR/real-work; FRESH=1 remakes them):
#   - scan/: the real-like 300³ scan of configs/synth_real.yaml (shared with real_scan.sh). It
#     holds only ~6 complete grains of 60 voxels or more across (most large grains touch the border),
#     so beside it
#   - coarse_SEED/ for each of COARSE_SEEDS (default "18 19 20"): the same configuration (shells,
#     pores, blur, noise) with large grains only, 360³, 60 grains, median 75 voxels
#     (mean_diameter 0.75 mm, spread 0.3, at least 50 voxels), no dust: ~11 complete grains of
#     60+ voxels each.
# Variables: N (40), SAMPLE_N (25), CLASS_N (20), TARGETS ("16 24 32 40 48 64 80"), DEFAULT (40),
# REPEAT (1): passed to bench_resolution (columns in its header, bench/bench_resolution.cpp).
# Per-grain rows go to OUT_DIR/real-work/edt_resolution_grains.csv, the log to edt_resolution.log.
set -euo pipefail
BIN=$1
OUT=$2
ROOT=$(cd "$(dirname "$0")/.." && pwd)
CONFIG=${CONFIG:-$ROOT/configs/synth_real.yaml}
COARSE_SEEDS=${COARSE_SEEDS:-"18 19 20"}
work="$OUT/real-work"
mkdir -p "$work"
[ "${FRESH:-0}" = 1 ] && rm -rf "$work/scan" "$work"/coarse_*
[ -f "$work/scan/truth.h5" ] || "$BIN/synth-ct" -q -c "$CONFIG" -o "$work/scan"
inputs=("$work/scan/truth.h5")
for s in $COARSE_SEEDS; do
  d="$work/coarse_$s"
  [ -f "$d/truth.h5" ] || "$BIN/synth-ct" -q -c "$CONFIG" --set synth_ct.seed="$s" --set 'synth_ct.size=[360,360,360]' \
    --set synth_ct.grain_count=60 --set synth_ct.mean_diameter=0.75e-3 --set synth_ct.diameter_spread=0.3 \
    --set synth_ct.min_diameter=0.5e-3 --set synth_ct.dust_count=0 -o "$d"
  inputs+=("$d/truth.h5")
done
"$BIN/bench_resolution" "${inputs[@]}" -o "$OUT/edt_resolution.csv" --n "${N:-40}" --sample-n "${SAMPLE_N:-25}" \
  --class-n "${CLASS_N:-20}" --targets "${TARGETS:-16 24 32 40 48 64 80}" --default "${DEFAULT:-40}" \
  --repeat "${REPEAT:-1}" --grains-csv "$OUT/real-work/edt_resolution_grains.csv" 2> "$OUT/edt_resolution.log"
grep -v '^  input' "$OUT/edt_resolution.log" >&2 || true
cat "$OUT/edt_resolution.csv"
