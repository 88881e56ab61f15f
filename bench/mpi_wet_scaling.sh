#!/bin/bash
# mpi_wet_scaling.sh ASSEMBLY.h5 [OUT_DIR]: wet runs decomposed over MPI ranks (issue 8; the DEM in
# blocks, the fluid in z-slabs: coupling/coupled_run.hpp), timed on 1 and 2 ranks by the simulate tool itself,
# into OUT_DIR/mpi_wet_scaling.csv (default out/bench; part of mpi_scaling.sh / make bench-mpi):
#
#   strong  the wet collapse of ASSEMBLY (the paper's tank: 480 x 12 x 515 cells at 8 per diameter,
#           288 grains) from t = 0 to WET_TIME (default 0.01 s) on 1 and 2 ranks, the fluid step
#           fixed at TANK_SUBSTEPS (200) DEM steps (1.8e-4 s: 55 fluid steps)
#   fluid   the tank's water alone (480 x 12 x 515 cells, a lid at 0.05 m/s, Crank–Nicolson
#           diffusion, 20 steps of 2e-4 s) on 1 and 2 ranks: the solver's own scaling
#   weak    a closed box of water with settling spheres, 64 x 64 x 128 cells and 8 spheres on 1 rank,
#           stacked twice along z (64 x 64 x 256, 16 spheres) on 2; 20 DEM steps per fluid step to
#           0.02 s (143 fluid steps); and the stacked box on 1 rank beside 2 (strong)
#
# Columns: scaling, case, ranks, grains, cells, fluid_steps, dem_steps, wall_s (the run's own time
# loop, from its log), speedup and efficiency against the 1-rank row of the same scaling (weak:
# t1/tN), identical (1: /particles and /fields of the N-rank run bit for bit the 1-rank run's;
# weak rows compare nothing, their problems differ: -). Each row the median of REPEAT (3) runs.
# Variables: BIN, MPIRUN, WET_TIME, REPEAT, THREADS (1 per rank). Only meaningful with two free cores.
#
# And OUT_DIR/mpi_fluid_phases.csv: where the fluid-only tank's step time goes on 1 and 2 ranks
# (rank 0; FluidSolver::times()): steps_s, poisson_s (the pressure solves, the distributed
# transposes included), halo_s, z_lines_s (Crank–Nicolson along z, the pipeline included),
# reduce_s, compute_s (the rest: the kernels) and each per step; from the last of the REPEAT runs.
set -euo pipefail
HERE=$(cd "$(dirname "$0")" && pwd)
ROOT=$(cd "$HERE/.." && pwd)
BIN=${BIN:-$ROOT/build/bin}
ASSEMBLY=${1:?usage: mpi_wet_scaling.sh ASSEMBLY.h5 [OUT_DIR]}
OUT=${2:-$ROOT/out/bench}
WORK=${WORK:-$OUT/mpi_wet_work}
MPIRUN=${MPIRUN:-mpirun}
WET_TIME=${WET_TIME:-0.01}
TANK_SUBSTEPS=${TANK_SUBSTEPS:-200}
REPEAT=${REPEAT:-3}
THREADS=${THREADS:-1}
export OMPI_ALLOW_RUN_AS_ROOT=${OMPI_ALLOW_RUN_AS_ROOT:-1} OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=${OMPI_ALLOW_RUN_AS_ROOT_CONFIRM:-1}
mkdir -p "$OUT" "$WORK"
log() { echo "mpi_wet_scaling: $*" >&2; }

# The settling-spheres box, `layers` stacks of 8 spheres (one stack per 128 planes).
spheres_scene() {  # layers file
  local layers=$1 f=$2 z
  {
    echo "scene:"
    echo "  gravity: [0, 0, -9.81]"
    echo "  material: {density: 1500, friction: 0.5, normal_stiffness: 2000, shear_stiffness: 800, global_damping: 15}"
    echo "  shapes:"
    echo "    ball: {type: sphere, radius: 1.25e-3, voxels_per_diameter: 12}"
    echo "  grains:"
    for l in $(seq 0 $((layers - 1))); do
      for q in 0 1 2 3 4 5 6 7; do
        z=$(awk -v l="$l" -v q="$q" 'BEGIN { printf "%.4e", l * 0.02 + 4e-3 + 3.2e-3 * int(q / 2) }')
        x=$(awk -v q="$q" 'BEGIN { printf "%.4e", 3.5e-3 + 3e-3 * (q % 2) + 2e-4 * int(q / 2) }')
        echo "    - {shape: ball, position: [$x, 5.0e-3, $z]}"
      done
    done
    echo "  walls:"
    echo "    - {name: floor, point: [0, 0, 0], normal: [0, 0, 1]}"
    echo "  fluid:"
    echo "    density: 1000"
    echo "    kinematic_viscosity: 1.0e-6"
    echo "    box: {min: [0, 0, 0], max: [0.01, 0.01, $(awk -v l="$layers" 'BEGIN { print 0.02 * l }')]}"
    echo "    cells: [64, 64, $((128 * layers))]"
    echo "simulate:"
    echo "  end_time: 0.02"
    echo "  output_interval: 0.01"
    echo "coupling:"
    echo "  dem_substeps: 20"
    echo "  fluid_output_interval: 0.01"
  } > "$f"
}
cat > "$WORK/tank_fluid.yaml" <<'EOF'
scene:
  fluid:
    density: 1000
    kinematic_viscosity: 1.0e-6
    box: {min: [0, 0, 0], max: [0.051, 0.001275, 0.05475]}
    cells: [480, 12, 515]
    viscous_scheme: implicit
    boundaries: {x-: wall, x+: wall, y-: wall, y+: wall, z-: wall, z+: {type: wall, velocity: [0.05, 0, 0]}}
simulate:
  end_time: 0.004
  time_step: 2.0e-4
  output_interval: 0.004
EOF
spheres_scene 1 "$WORK/box1.yaml"
spheres_scene 2 "$WORK/box2.yaml"

# One run REPEAT times: "wall_s,fluid_steps,dem_steps,grains,cells" of the median wall time.
timed() {  # ranks output input args...
  local n=$1 out=$2 in=$3 rows=() err
  shift 3
  for r in $(seq 1 "$REPEAT"); do
    err="$WORK/log.txt"
    "$MPIRUN" -n "$n" "$BIN/simulate" --threads "$THREADS" "$in" "$@" -o "$out" 2> "$err"
    local wall steps fsteps grains cells
    # "in 12.3 s (coverage" or "in 1:02 (coverage" or "in 1:02:03 (coverage" (format_duration);
    # the fluid alone: "fluid: 20 steps to t = 0.004 s in 14.3 s (".
    wall=$(sed -n -e 's/.* DEM steps each) in \([0-9.:]*\)\( s\)\{0,1\} (coverage.*/\1/p' \
                  -e 's/.*fluid: [0-9]* steps to t = .* s in \([0-9.:]*\)\( s\)\{0,1\} (.*/\1/p' "$err" | tail -1 |
      awk -F: '{ t = 0; for (i = 1; i <= NF; ++i) t = t * 60 + $i; print t }')
    fsteps=$(sed -n -e 's/.*fluid frames; \([0-9]*\) fluid steps.*/\1/p' -e 's/.*fluid: \([0-9]*\) steps to t = .*/\1/p' "$err" | tail -1)
    steps=$(sed -n 's/.*simulate: done, \([0-9.k]*\) steps.*/\1/p' "$err" | tail -1)
    grains=$(sed -n 's/.*CFD-iDEM: \([0-9]*\) grains.*/\1/p' "$err" | tail -1)
    cells=$(sed -n -e 's/.*; fluid \([0-9]*\) x \([0-9]*\) x \([0-9]*\) cells.*/\1x\2x\3/p' \
                   -e 's/.*fluid: \([0-9]*\) x \([0-9]*\) x \([0-9]*\) cells of.*/\1x\2x\3/p' "$err" | tail -1)
    rows+=("$wall,$fsteps,${steps:-0},${grains:-0},$cells")
    cp "$err" "$out.log"
  done
  printf '%s\n' "${rows[@]}" | sort -t, -k1,1g | sed -n "$(( (REPEAT + 1) / 2 ))p"
}
same() { h5diff -q "$1" "$2" /particles >/dev/null 2>&1 && h5diff -q "$1" "$2" /fields >/dev/null 2>&1 && echo 1 || echo 0; }

T="$OUT/.mpi_wet_scaling.csv.part"
echo "scaling,case,ranks,grains,cells,fluid_steps,dem_steps,wall_s,speedup,efficiency,identical" > "$T"
row() {  # scaling case ranks result t1 identical
  IFS=, read -r wall fsteps steps grains cells <<< "$4"
  awk -v s="$1" -v c="$2" -v n="$3" -v w="$wall" -v f="$fsteps" -v d="$steps" -v g="$grains" -v x="$cells" \
      -v t1="$5" -v same="$6" -v weak="${7:-0}" 'BEGIN {
    sp = weak ? n * t1 / w : t1 / w; eff = weak ? t1 / w : t1 / w / n  # weak: the scaled speedup
    printf "%s,%s,%d,%s,%s,%s,%s,%.3f,%.3f,%.3f,%s\n", s, c, n, g, x, f, d, w, sp, eff, same }' >> "$T"
}
log "strong: the wet collapse of $ASSEMBLY to t = $WET_TIME s on 1 and 2 ranks"
S1=$(timed 1 "$WORK/tank1.h5" "$ASSEMBLY" -c "$ROOT/configs/project.yaml" -c "$ROOT/configs/wet.yaml" --set simulate.end_time=$WET_TIME --set coupling.dem_substeps=$TANK_SUBSTEPS)
S2=$(timed 2 "$WORK/tank2.h5" "$ASSEMBLY" -c "$ROOT/configs/project.yaml" -c "$ROOT/configs/wet.yaml" --set simulate.end_time=$WET_TIME --set coupling.dem_substeps=$TANK_SUBSTEPS)
t1=${S1%%,*}
row strong wet_tank 1 "$S1" "$t1" 1
row strong wet_tank 2 "$S2" "$t1" "$(same "$WORK/tank1.h5" "$WORK/tank2.h5")"
log "fluid: the tank's water alone on 1 and 2 ranks"
F1=$(timed 1 "$WORK/tankf1.h5" "$WORK/tank_fluid.yaml")
F2=$(timed 2 "$WORK/tankf2.h5" "$WORK/tank_fluid.yaml")
t1=${F1%%,*}
row strong tank_fluid_only 1 "$F1" "$t1" 1
row strong tank_fluid_only 2 "$F2" "$t1" "$(h5diff -q "$WORK/tankf1.h5" "$WORK/tankf2.h5" /fields >/dev/null 2>&1 && echo 1 || echo 0)"
# The phases of the fluid-only runs, from their logs.
P="$OUT/.mpi_fluid_phases.csv.part"
echo "ranks,steps,steps_s,poisson_s,halo_s,z_lines_s,reduce_s,compute_s,per_step_s,poisson_per_step_s,compute_per_step_s" > "$P"
for n in 1 2; do
  line=$(grep "of which Poisson" "$WORK/tankf$n.h5.log" | tail -1)
  st=$(echo "$line" | sed -n 's/.*steps \([0-9.e+-]*\) s, of which.*/\1/p')
  po=$(echo "$line" | sed -n 's/.*Poisson solves \([0-9.e+-]*\) s.*/\1/p')
  ha=$(echo "$line" | sed -n 's/.*halo exchanges \([0-9.e+-]*\) s.*/\1/p')
  zl=$(echo "$line" | sed -n 's/.*z line solves \([0-9.e+-]*\) s.*/\1/p')
  re=$(echo "$line" | sed -n 's/.*reductions \([0-9.e+-]*\) s.*/\1/p')
  awk -v n="$n" -v k="$(echo "$F1" | cut -d, -f2)" -v st="$st" -v po="$po" -v ha="${ha:-0}" -v zl="$zl" -v re="${re:-0}" 'BEGIN {
    c = st - po - ha - zl - re
    printf "%d,%d,%.4f,%.4f,%.4f,%.4f,%.4f,%.4f,%.5f,%.5f,%.5f\n", n, k, st, po, ha, zl, re, c, st / k, po / k, c / k }' >> "$P"
done
mv "$P" "$OUT/mpi_fluid_phases.csv"
column -s, -t < "$OUT/mpi_fluid_phases.csv" >&2
log "weak: the settling-spheres box, 8 spheres and 64 x 64 x 128 cells on 1 rank, twice that on 2"
W1=$(timed 1 "$WORK/box1.h5" "$WORK/box1.yaml")
W2=$(timed 2 "$WORK/box2.h5" "$WORK/box2.yaml")
S2B=$(timed 1 "$WORK/box2_serial.h5" "$WORK/box2.yaml")
t1=${W1%%,*}
row weak spheres_box 1 "$W1" "$t1" 1 1
row weak spheres_box 2 "$W2" "$t1" "$(same "$WORK/box2_serial.h5" "$WORK/box2.h5")" 1
t2s=${S2B%%,*}
row strong spheres_box2 1 "$S2B" "$t2s" 1
row strong spheres_box2 2 "$W2" "$t2s" "$(same "$WORK/box2_serial.h5" "$WORK/box2.h5")"
mv "$T" "$OUT/mpi_wet_scaling.csv"
log "wrote $OUT/mpi_wet_scaling.csv"
column -s, -t < "$OUT/mpi_wet_scaling.csv" >&2
