#!/bin/bash
# dem_cross_code.sh [OUT_DIR]: the same collapse in idem and in LIGGGHTS (issue 20's cross-code
# check; target bench-cross in pipelines/Makefile). The 288-grain column of ASSEMBLY (default
# the pipeline's M20, whose grains are spheres) without damping (GAMMA, 1/s, default 0, on both
# translation and rotation): idem with its analytic sphere contact (simulate.analytic_spheres)
# and LIGGGHTS 3.8 on the scene bench_dem export-spheres writes (each grain as the sphere of its
# volume at idem's positions; idem's k_n, k_t, friction, walls and time step; the gate open at
# t = 0; bench/liggghts_column.sh's deck), both to END_TIME (0.45 s). Writes into OUT_DIR:
#   dem_cross_code.csv  a row per code (x_disp mean, median, 90th percentile, largest; z_disp
#                       mean; in d) and their ratio, with the goal: median x_disp within 5 %
#   dem_cross_code.png  each grain's x_disp in both codes, and both distributions (matplotlib)
# Needs liggghts (scripts/peer-packages.txt) and Python with h5py and NumPy (PYTHON, default
# /usr/bin/python3); without LIGGGHTS it says so and writes nothing.
set -euo pipefail
HERE=$(cd "$(dirname "$0")" && pwd)
BIN=${BIN:-$HERE/../build/bin}
OUT=${1:-out/bench}
WORK=${WORK:-$OUT/cross_work}
ASSEMBLY=${ASSEMBLY:?give ASSEMBLY=out/assemblies/M20.h5 (assemble-column)}
END_TIME=${END_TIME:-0.45}
GAMMA=${GAMMA:-0}
PYTHON=${PYTHON:-/usr/bin/python3}
log() { echo "dem_cross_code: $*" >&2; }
command -v liggghts > /dev/null || { log "liggghts not installed (apt-get install liggghts): no cross-code rows"; exit 0; }
mkdir -p "$OUT" "$WORK"
"$BIN/bench_dem" export-spheres "$ASSEMBLY" "$WORK/spheres"
STEPS=$(awk -v t="$END_TIME" '$1 == "time_step" { printf "%d", t / $2 + 0.5 }' "$WORK/spheres/meta.txt")
log "idem: analytic spheres, global damping $GAMMA 1/s, $END_TIME s"
/usr/bin/time -f "%e" -o "$WORK/idem_wall.txt" "$BIN/simulate" -q --threads 1 "$ASSEMBLY" \
  --set simulate.analytic_spheres=true --set scene.material.global_damping="$GAMMA" \
  --set simulate.end_time="$END_TIME" -o "$WORK/idem.h5"
log "LIGGGHTS: the same scene, $STEPS steps"
GAMMA="$GAMMA" POSITIONS="$WORK/liggghts_positions.dump" bash "$HERE/liggghts_column.sh" "$WORK/spheres" "$STEPS" 1 0 M20 \
  > "$WORK/liggghts_row.csv"
"$PYTHON" "$HERE/dem_cross_code.py" "$WORK/idem.h5" "$WORK/liggghts_positions.dump" "$WORK/spheres/meta.txt" "$GAMMA" \
  "$OUT/dem_cross_code.csv.tmp" "$OUT/dem_cross_code.png"
mv "$OUT/dem_cross_code.csv.tmp" "$OUT/dem_cross_code.csv"
log "wrote $OUT/dem_cross_code.csv and dem_cross_code.png (idem $(cat "$WORK/idem_wall.txt") s, LIGGGHTS $(cut -d, -f8 "$WORK/liggghts_row.csv") s of loop)"
