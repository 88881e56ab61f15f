#!/usr/bin/env bash
# EDT benchmark (issue 3): idem's exact EDT on 1 and 2 threads against SciPy's
# distance_transform_edt (one thread) on the same volumes, in the same run.
# Usage: bench/edt_vs_scipy.sh BIN_DIR OUT_DIR      -> OUT_DIR/edt.csv
set -euo pipefail
BIN=$1
OUT=$2
ROOT=$(cd "$(dirname "$0")/.." && pwd)
mkdir -p "$OUT"
csv="$OUT/edt.csv"
work="$OUT/edt-work"
mkdir -p "$work"
# Volumes: the shipped sample (128³) and a generated 256³ pack of 1600 grains.
[ -f "$work/big/truth.h5" ] || "$BIN/synth-ct" -q --set 'synth_ct.size=[256,256,256]' --set synth_ct.grain_count=1600 -o "$work/big"
echo "tool,case,voxels,threads,best_s,median_s,mvoxels_per_s,max_abs_diff_vs_idem" > "$csv"
for case in sample big; do
  labels="$ROOT/data_samples/sand_ct/truth.h5"
  [ "$case" = big ] && labels="$work/big/truth.h5"
  for t in 1 2; do
    row=$("$BIN/bench_edt" "$labels" --threads $t --repeat 5 --case "$case" --save "$work/$case.h5")
    echo "$row,0" >> "$csv"
  done
  if /usr/bin/python3 -c 'import scipy, h5py' 2>/dev/null; then
    /usr/bin/python3 "$ROOT/bench/scipy_edt.py" "$work/$case.h5" "$case" 3 >> "$csv"
  else
    echo "edt_vs_scipy: python3-scipy/h5py not installed; SciPy row skipped" >&2
  fi
done
cat "$csv"
