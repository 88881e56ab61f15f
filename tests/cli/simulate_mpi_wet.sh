# The fluid decomposed over MPI ranks (issue 8, cfd/solver.hpp: z-slabs with halo planes, the
# distributed FFT Poisson solve, the Crank–Nicolson z lines pipelined across the ranks), alone and
# coupled to a decomposed DEM (coupling/coupled_run.hpp): `mpirun -n N simulate` gives the serial fields and
# trajectories bit for bit, since every operation is the serial one on the same operands (the
# observables, sums over grains per rank and then over ranks, agree to 1e-12 relative, as in
# cli.simulate_mpi); a wet run interrupted after a checkpoint restarts on 2 ranks or on 1 to the
# same bits; what has no distributed form is refused with the reason.
source "$(dirname "$0")/lib.sh"
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 OMPI_MCA_rmaps_base_oversubscribe=1
CAVITY="$SRC/configs/scenes/cavity_re100.yaml"
WET="$SRC/tests/data/wet_spheres_mpi.yaml"
same() {  # same FILE_A FILE_B GROUP WHAT
  h5diff -q "$1" "$2" "$3" >/dev/null 2>&1 && pass "$4: $3 identical to serial, bit for bit" \
    || fail "$4: $3 differs: $(h5diff "$1" "$2" "$3" 2>&1 | head -4)"
}

# The fluid alone: the lid-driven cavity with Crank–Nicolson diffusion (the z line solves cross
# the cut), and a box with an inflow wall and an outlet at z- (the end ranks' boundary closures).
cav=(--threads 1 --set simulate.end_time=0.5 --set simulate.output_interval=0.25 --set "scene.fluid.cells=[32,1,32]"
     --set "scene.fluid.box.max=[1,0.03125,1]" --set scene.fluid.viscous_scheme=implicit)
run "$BIN/simulate" "$CAVITY" "${cav[@]}" -o cavity1.h5
expect_rc 0 "serial cavity"
for n in 2 3; do
  run mpirun -n $n "$BIN/simulate" "$CAVITY" "${cav[@]}" -o cavity$n.h5
  expect_rc 0 "mpirun -n $n cavity"
  expect_err "fluid: decomposed over $n MPI ranks in z-slabs" "the slabs are stated"
  same cavity1.h5 cavity$n.h5 /fields "cavity on $n ranks"
done
out=(--threads 1 --set simulate.end_time=0.5 --set simulate.output_interval=0.25 --set "scene.fluid.cells=[16,4,20]"
     --set "scene.fluid.box.max=[1,0.25,1]" --set scene.fluid.boundaries.y-=wall --set scene.fluid.boundaries.y+=slip
     --set scene.fluid.boundaries.z-=outlet --set "scene.fluid.boundaries.x-={type: wall, velocity: [0.2, 0, 0]}")
run "$BIN/simulate" "$CAVITY" "${out[@]}" -o outlet1.h5
expect_rc 0 "serial box with an outlet"
run mpirun -n 2 "$BIN/simulate" "$CAVITY" "${out[@]}" -o outlet2.h5
expect_rc 0 "mpirun -n 2 box with an outlet"
same outlet1.h5 outlet2.h5 /fields "outlet box on 2 ranks"

# Grains in the fluid: the DEM in blocks, the fluid in slabs.
run "$BIN/simulate" --threads 1 "$WET" -o wet1.h5
expect_rc 0 "serial wet run"
for n in 2; do  # (3 ranks, checked by hand, also bit for bit; on 2 cores they take minutes)
  run mpirun -n $n "$BIN/simulate" --threads 1 "$WET" -o wet$n.h5
  expect_rc 0 "mpirun -n $n wet run"
  expect_err "decomposed over $n MPI ranks: the grains in blocks" "the decomposition is stated"
  same wet1.h5 wet$n.h5 /particles "wet on $n ranks"
  same wet1.h5 wet$n.h5 /fields "wet on $n ranks"
  h5diff -q -p 1e-12 wet1.h5 wet$n.h5 /observables >/dev/null 2>&1 \
    && pass "wet on $n ranks: /observables within 1e-12 relative" || fail "wet on $n ranks: /observables differ"
done
ls -a | grep -q '\.part-' && fail "a temporary was left" || pass "no temporary left"
check_contract "the decomposed wet run and its .xdmf" wet2.h5

# Checkpoints of a decomposed wet run: rank 0 writes the serial checkpoint (the fluid gathered);
# a restart on 2 ranks or on 1 ends where the uninterrupted run does.
long=(--threads 1 --set simulate.end_time=0.6 --set simulate.checkpoint_interval=0.01)  # 0.6 s: a checkpoint of the fluid takes ~0.1 s
run "$BIN/simulate" -q "$WET" --threads 1 --set simulate.end_time=0.6 -o long1.h5
expect_rc 0 "serial wet run to 0.6 s"
mpirun -n 2 "$BIN/simulate" -q "$WET" "${long[@]}" -o killed.h5 >out.txt 2>err.txt &
job=$!
for i in $(seq 1 400); do [ -f killed.checkpoint.h5 ] && break; sleep 0.05; done
sleep 0.3
kill -INT $job 2>/dev/null; wait $job; RC=$?
[ "$RC" -ne 0 ] && pass "the interrupted job exits non-zero ($RC)" || fail "the interrupted job exited 0"
if [ -f killed.checkpoint.h5 ] && [ ! -f killed.h5 ]; then
  pass "interrupted after a checkpoint, before the end"
  cp killed.checkpoint.h5 again.checkpoint.h5
  run mpirun -n 2 "$BIN/simulate" -q "$WET" "${long[@]}" --restart killed.checkpoint.h5 -o killed.h5
  expect_rc 0 "wet restart on 2 ranks"
  same long1.h5 killed.h5 /particles "restart on 2 ranks"
  same long1.h5 killed.h5 /fields "restart on 2 ranks"
  run "$BIN/simulate" -q "$WET" "${long[@]}" --restart again.checkpoint.h5 -o again.h5
  expect_rc 0 "the same checkpoint restarted on 1 rank"
  same long1.h5 again.h5 /particles "restart on 1 rank"
  same long1.h5 again.h5 /fields "restart on 1 rank"
else
  fail "no checkpoint before the kill (or the run finished first)"
fi

# Refused, with the reason.
run mpirun -n 2 "$BIN/simulate" "$CAVITY" "${cav[@]}" --set scene.fluid.boundaries.z-=periodic \
  --set scene.fluid.boundaries.z+=periodic -o bad.h5
expect_rc 1 "a periodic z over 2 ranks"
expect_err "a periodic z cannot be split into slabs" "the reason"
run mpirun -n 2 "$BIN/simulate" --threads 1 "$WET" --set coupling.imposition=interpolated -o bad.h5
expect_rc 1 "the interpolated imposition over 2 ranks"
expect_err "interpolated has no distributed form yet" "the reason"
run mpirun -n 12 "$BIN/simulate" "$CAVITY" "${cav[@]}" --set "scene.fluid.cells=[16,1,20]" -o bad.h5
expect_rc 1 "12 ranks for 20 cell planes"
expect_err "too few for 12 MPI ranks" "the reason"
[ ! -e bad.h5 ] && pass "nothing written on refusal" || fail "bad.h5 written"
finish
