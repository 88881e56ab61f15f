#!/bin/bash
# liggghts_column.sh DIR STEPS PROCS REPEAT LABEL: the collapse column as spheres in LIGGGHTS
# (Debian package `liggghts`, 3.8.0), for bench/dem_bench.sh. DIR is written by
# `bench_dem export-spheres ASSEMBLY DIR` (data.lmp: each grain as the sphere of its volume, with
# idem's positions and velocities; meta.txt: time step, stiffnesses, friction, damping, walls).
# Prints one CSV row with the columns of bench_dem throughput:
#   solver,case,grains,nodes_per_grain,threads,steps,time_step_s,wall_s,grain_steps_per_s,
#   node_checks_per_step,node_checks_per_s,contact_pairs_mean,contact_nodes_mean,repeat
#
# The deck, written here from scratch: SI units; `pair gran model hooke/stiffness tangential
# history` with k_n and k_t of idem's material (per contact: the linear spring of the analytic
# sphere path), no viscous contact damping (gamman = gammat = 0, as idem), Coulomb friction of
# the assembly; the same walls as idem as `fix wall/gran ... primitive` planes (floor z = 0,
# back x = 0, sides y = 0 and y = Y; the gate is already open); idem's global damping γ as
# `fix viscous` with F = −γ·m̄·v (m̄ the mean grain mass: LIGGGHTS' viscous force is per
# velocity, not per mass); Velocity-Verlet (`fix nve/sphere`); the same time step and steps.
# Neighbour lists with a skin of 0.1 d, rebuilt when needed. One warm-up step, then STEPS timed
# steps: wall_s is LIGGGHTS' own "Loop time" of the timed run. PROCS > 1 runs under mpirun with
# the domain cut along x. KEEP=1 keeps the run folder (its path on stderr). GAMMA (1/s) replaces
# meta.txt's damping (0: no fix viscous). POSITIONS=FILE: no warm-up step, and the grains'
# positions at steps 0 and STEPS go to FILE (LIGGGHTS dump: id radius x y z), for
# bench/dem_cross_code.sh.
set -euo pipefail
DIR=$1
STEPS=$2
PROCS=${3:-1}
REPEAT=${4:-0}
LABEL=${5:-column}
meta() { awk -v k="$1" '$1 == k { print $2 }' "$DIR/meta.txt"; }
DT=$(meta time_step)
KN=$(meta normal_stiffness)
KT=$(meta shear_stiffness)
MU=$(meta friction)
GAMMA=${GAMMA:-$(meta global_damping)}
MASS=$(meta mean_mass)
YMAX=$(meta y_max)
D=$(meta mean_diameter)
N=$(meta grains)
VISC=$(awk -v g="$GAMMA" -v m="$MASS" 'BEGIN { printf "%.9g", g * m }')
SKIN=$(awk -v d="$D" 'BEGIN { printf "%.9g", 0.1 * d }')
RUN=$(mktemp -d "${TMPDIR:-/tmp}/idem_liggghts.XXXXXX")
[ -n "${KEEP:-}" ] || trap 'rm -rf "$RUN"' EXIT
cp "$DIR/data.lmp" "$RUN/data.lmp"
WALL="model hooke/stiffness tangential history"
VISCOUS=""
if awk -v g="$GAMMA" 'BEGIN { exit !(g > 0) }'; then VISCOUS="fix visc all viscous $VISC"; fi
FIRST="run 1"
[ -z "${POSITIONS:-}" ] ||
  FIRST="dump final all custom $STEPS positions.dump id radius x y z
dump_modify final format \"%d %.17g %.17g %.17g %.17g\""
cat > "$RUN/in.column" <<EOF
# the idem collapse column as spheres (bench/liggghts_column.sh)
atom_style granular
atom_modify map array
boundary f f f
newton off
communicate single vel yes
units si
processors $PROCS 1 1
read_data data.lmp
neighbor $SKIN bin
neigh_modify delay 0
pair_style gran model hooke/stiffness tangential history
pair_coeff * *
fix m1 all property/global kn peratomtypepair 1 $KN
fix m2 all property/global kt peratomtypepair 1 $KT
fix m3 all property/global gamman peratomtypepair 1 0.0
fix m4 all property/global gammat peratomtypepair 1 0.0
fix m5 all property/global coefficientFriction peratomtypepair 1 $MU
timestep $DT
fix gravi all gravity 9.81 vector 0.0 0.0 -1.0
fix wz all wall/gran $WALL primitive type 1 zplane 0.0
fix wx all wall/gran $WALL primitive type 1 xplane 0.0
fix wy0 all wall/gran $WALL primitive type 1 yplane 0.0
fix wy1 all wall/gran $WALL primitive type 1 yplane $YMAX
fix integr all nve/sphere
$VISCOUS
compute cn all contact/atom
compute pairs all reduce sum c_cn
thermo_style custom step atoms c_pairs
thermo $(( STEPS / 10 > 0 ? STEPS / 10 : 1 ))
thermo_modify lost error norm no
$FIRST
run $STEPS
EOF
if [ "$PROCS" -gt 1 ]; then
  (cd "$RUN" && mpirun --allow-run-as-root --oversubscribe -np "$PROCS" liggghts -in in.column -echo none -log log.txt > out.txt 2>&1)
else
  (cd "$RUN" && liggghts -in in.column -echo none -log log.txt > out.txt 2>&1)
fi
[ -z "${KEEP:-}" ] || echo "liggghts_column: run folder $RUN" >&2
[ -z "${POSITIONS:-}" ] || cp "$RUN/positions.dump" "$POSITIONS"
LOOP=$(awk '/^Loop time of/ { t = $4 } END { print t }' "$RUN/log.txt")
# contact/atom counts each contact at both grains (walls at one): pairs ≈ sum / 2 (thermo rows of the timed run).
TIMED=$([ -n "${POSITIONS:-}" ] && echo 0 || echo 1)
PAIRS=$(awk -v timed="$TIMED" '/^Loop time of/ { n++ } /^ *Step +Atoms/ { inrun = 1; next } inrun && $1 ~ /^[0-9]+$/ { if (n == timed) { s += $3; c++ } } /^Loop time/ { inrun = 0 } END { if (c) printf "%.6g", s / c / 2 }' "$RUN/log.txt")
[ -n "$LOOP" ] || { echo "liggghts_column: LIGGGHTS failed:" >&2; tail -20 "$RUN/out.txt" >&2; exit 1; }
awk -v n="$N" -v p="$PROCS" -v s="$STEPS" -v dt="$DT" -v w="$LOOP" -v c="$PAIRS" -v r="$REPEAT" -v l="$LABEL" \
  'BEGIN { printf "liggghts,%s,%d,1,%d,%d,%s,%.6g,%.6g,,,%s,,%d\n", l, n, p, s, dt, w, n * s / w, c, r }'
