#!/bin/bash
# mpi_scaling.sh GRAINS.h5 [OUT_DIR]: the decomposed DEM's scaling on this machine and its cost
# model (issue 8; target bench-mpi in pipelines/Makefile). Writes into OUT_DIR (default out/bench):
#
#   mpi_scaling.csv     bench_mpi rows (bench/bench_mpi.cpp): strong scaling, the COLUMNS x LAYERS
#                       column (default 40 x 125 = 5,000 grains) on 1 and 2 ranks; weak scaling,
#                       half its columns on 1 rank beside the whole on 2; the 2-rank rows twice,
#                       blocks (the default bisection) and x-slabs (`strong_x_slabs`,
#                       `weak_x_slabs`: --axes x); each row's
#                       max_position_error_m against the 1-rank run of its column (0: bit for bit)
#   mpi_cost_model.csv  the model fitted to the strong-scaling rows, projected to 64 and 512 ranks
#                       (strong: the same column; weak: the 1-rank column's grains per rank)
#   mpi_wet_scaling.csv with WET_ASSEMBLY set: wet runs on 1 and 2 ranks (bench/mpi_wet_scaling.sh)
#   mpi_poisson.csv     the wet tank's pressure solve (480 x 12 x 515 cells): serial on 1 and 2
#                       threads, distributed (cfd/poisson_mpi.hpp) on 2 ranks, with its difference
#                       from the serial solve
#
# The columns start from a mid-collapse state (bench_dem prepare to PREP_TIME, default 0.1 s: grains
# falling, sliding and crossing block boundaries). Variables: BIN, MPIRUN (mpirun), STEPS (2000),
# THREADS (1: threads per rank; 1 rank x 1 thread against 2 ranks x 1 thread), COLUMNS (40),
# LAYERS (125), PREP_TIME, REPEAT (3: each row the median run of REPEAT), WORK (OUT_DIR/mpi_work,
# kept; FRESH=1 remakes it). The 2-rank rows are only meaningful with two cores free.
set -euo pipefail
HERE=$(cd "$(dirname "$0")" && pwd)
ROOT=$(cd "$HERE/.." && pwd)
BIN=${BIN:-$ROOT/build/bin}
GRAINS=${1:?usage: mpi_scaling.sh GRAINS.h5 [OUT_DIR]}
OUT=${2:-$ROOT/out/bench}
WORK=${WORK:-$OUT/mpi_work}
MPIRUN=${MPIRUN:-mpirun}
STEPS=${STEPS:-2000}
THREADS=${THREADS:-1}
COLUMNS=${COLUMNS:-40}
LAYERS=${LAYERS:-125}
PREP_TIME=${PREP_TIME:-0.1}
REPEAT=${REPEAT:-3}
export OMPI_ALLOW_RUN_AS_ROOT=${OMPI_ALLOW_RUN_AS_ROOT:-1} OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=${OMPI_ALLOW_RUN_AS_ROOT_CONFIRM:-1}
mkdir -p "$OUT" "$WORK"
[ -z "${FRESH:-}" ] || rm -rf "$WORK"/*
log() { echo "mpi_scaling: $*" >&2; }

HALF=$((COLUMNS / 2))
for c in $COLUMNS $HALF; do
  A="$WORK/col${c}x${LAYERS}"
  if [ ! -f "$A/prep.h5" ]; then
    log "assembling and preparing the ${c} x ${LAYERS} column (to t = $PREP_TIME s; once, kept in $A)"
    "$BIN/assemble-column" -q "$GRAINS" --set 'assemble.morphologies=[1]' --set assemble.columns=$c \
      --set assemble.layers=$LAYERS -o "$A"
    "$BIN/bench_dem" prepare "$A/M01.h5" "$A/prep.h5" --time "$PREP_TIME" --threads "$THREADS"
  fi
done

# One configuration REPEAT times; the row of the median wall time.
median_row() {  # ranks assembly label reference
  local rows=() row
  for r in $(seq 1 "$REPEAT"); do
    row=$("$MPIRUN" -n "$1" "$BIN/bench_mpi" run "$2" --steps "$STEPS" --threads "$THREADS" --label "$3" \
      ${4:+--reference "$4"} ${5:+--state-out "$5"} ${AXES:+--axes "$AXES"})
    rows+=("$row")
  done
  printf '%s\n' "${rows[@]}" | sort -t, -k7,7g | sed -n "$(( (REPEAT + 1) / 2 ))p"
}

T="$OUT/.mpi_scaling.csv.part"
HEADER=$("$MPIRUN" -n 1 "$BIN/bench_mpi" run "$WORK/col${HALF}x${LAYERS}/prep.h5" --steps 1 --header | head -1)
echo "scaling,$HEADER" > "$T"
FULL="$WORK/col${COLUMNS}x${LAYERS}/prep.h5"
HALFP="$WORK/col${HALF}x${LAYERS}/prep.h5"
N=$((COLUMNS * LAYERS))
log "strong: $N grains on 1 and 2 ranks, $STEPS steps, $THREADS thread(s) per rank"
R=$(median_row 1 "$FULL" "column_${N}" "" "$WORK/full_1rank.bin"); echo "strong,$R" >> "$T"
R=$(median_row 2 "$FULL" "column_${N}" "$WORK/full_1rank.bin"); echo "strong,$R" >> "$T"
R=$(AXES=x median_row 2 "$FULL" "column_${N}_x_slabs" "$WORK/full_1rank.bin"); echo "strong_x_slabs,$R" >> "$T"
log "weak: $((HALF * LAYERS)) grains on 1 rank, $N on 2"
R=$(median_row 1 "$HALFP" "column_$((HALF * LAYERS))" "" "$WORK/half_1rank.bin"); echo "weak,$R" >> "$T"
echo "weak,$(grep '^strong,' "$T" | tail -1 | cut -d, -f2-)" >> "$T"
echo "weak_x_slabs,$(grep '^strong_x_slabs,' "$T" | tail -1 | cut -d, -f2-)" >> "$T"
mv "$T" "$OUT/mpi_scaling.csv"

M="$OUT/.mpi_cost_model.csv.part"
grep -v '^weak\|^strong_x_slabs\|^weak_x_slabs' "$OUT/mpi_scaling.csv" | cut -d, -f2- > "$WORK/strong.csv"
"$BIN/bench_mpi" model "$WORK/strong.csv" --ranks 1,2,64,512 --grains-per-rank $((HALF * LAYERS)) > "$M"
mv "$M" "$OUT/mpi_cost_model.csv"
# The wet box's pressure solve (the part of the fluid decomposed so far): the tank's 480 x 12 x 515
# cells by the serial solver on 1 and 2 threads and by the z-slab solver on 2 ranks.
P="$OUT/.mpi_poisson.csv.part"
"$MPIRUN" -n 1 "$BIN/bench_mpi" poisson --threads 1 --header > "$P"
"$MPIRUN" -n 1 "$BIN/bench_mpi" poisson --threads 2 >> "$P"
"$MPIRUN" -n 2 "$BIN/bench_mpi" poisson --threads 1 >> "$P"
mv "$P" "$OUT/mpi_poisson.csv"
# Wet runs: the DEM in blocks and the fluid in z-slabs (bench/mpi_wet_scaling.sh), on the tank of
# the first assembly of the sample (WET_ASSEMBLY; skipped when unset).
if [ -n "${WET_ASSEMBLY:-}" ]; then
  BIN="$BIN" MPIRUN="$MPIRUN" WORK="$OUT/mpi_wet_work" bash "$HERE/mpi_wet_scaling.sh" "$WET_ASSEMBLY" "$OUT"
fi
log "wrote $OUT/mpi_scaling.csv, $OUT/mpi_cost_model.csv and $OUT/mpi_poisson.csv"
column -s, -t < "$OUT/mpi_scaling.csv" | cut -c1-220 >&2
