# A dry simulate decomposed over MPI ranks (issue 8, dem/domain.hpp): `mpirun -n 2 simulate` on
# the collapse column gives the serial trajectories bit for bit, grains migrating between the
# blocks on the way; its observables (sums over grains, added per rank and then over ranks) agree
# to 1e-12 relative, far above the 1e-16 of a changed summation order and far below any physics;
# rank 0 alone writes the run; a run killed after a checkpoint restarts to the same bits on 2 ranks
# or on 1; more ranks than grains are refused on every rank.
source "$(dirname "$0")/lib.sh"
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 OMPI_MCA_rmaps_base_oversubscribe=1
END=0.3   # s: the column has fallen and spread; grains have crossed the block boundary
run "$BIN/edt-build" -q "$SRC/data_samples/sand_ct/truth.h5" -o grains.h5
expect_rc 0 "edt-build on the sample's truth labels"
run "$BIN/assemble-column" -q grains.h5 --set 'assemble.morphologies=[1]' --set assemble.layers=8 -o assemblies
expect_rc 0 "assemble-column M01, 8 layers"

run "$BIN/simulate" -q --threads 1 assemblies/M01.h5 --set simulate.end_time=$END -o serial.h5
expect_rc 0 "serial simulate M01 dry"
run mpirun -n 2 "$BIN/simulate" --threads 1 assemblies/M01.h5 --set simulate.end_time=$END -o mpi.h5
expect_rc 0 "mpirun -n 2 simulate M01 dry"
expect_err "decomposed over 2 MPI ranks in blocks" "the decomposition is stated"
# Migration must have happened for the comparison to cover it.
left=$(sed -n 's/.*exchanges (\([0-9]*\) grains left this rank.*/\1/p' err.txt | head -1)
[ "${left:-0}" -gt 0 ] && pass "grains migrated off rank 0 ($left)" || fail "no grain migrated: the test covers no migration"
h5diff -q serial.h5 mpi.h5 /particles >/dev/null 2>&1 \
  && pass "/particles identical to serial, bit for bit" || fail "/particles differ: $(h5diff serial.h5 mpi.h5 /particles 2>&1 | head -5)"
h5diff -q serial.h5 mpi.h5 /parameters >/dev/null 2>&1 && pass "/parameters identical" || fail "/parameters differ"
h5diff -q -p 1e-12 serial.h5 mpi.h5 /observables >/dev/null 2>&1 \
  && pass "/observables within 1e-12 relative" || fail "/observables differ: $(h5diff -p 1e-12 serial.h5 mpi.h5 /observables 2>&1 | head -5)"
ls -a | grep -q '\.part-' && fail "a temporary was left" || pass "no temporary left"
check_contract "the run rank 0 wrote" mpi.h5

# Slabs along x re-cut at every list rebuild (decomposition_axes x, rebalance_tolerance 0): grains
# move between slabs whose bounds change under them; still the serial trajectories.
run mpirun -n 2 "$BIN/simulate" --threads 1 assemblies/M01.h5 --set simulate.end_time=0.1 \
  --set simulate.rebalance_tolerance=0 --set simulate.decomposition_axes=x -o recut.h5
expect_rc 0 "mpirun -n 2 simulate, x-slabs re-cut at every rebuild"
expect_err "bisection cuts x = " "the cut is across x"
cuts=$(sed -n 's/.* grains left this rank, \([0-9]*\) re-cuts.*/\1/p' err.txt | head -1)
[ "${cuts:-0}" -gt 0 ] && pass "the blocks were re-cut ($cuts times)" || fail "no re-cut happened"
run "$BIN/simulate" -q --threads 1 assemblies/M01.h5 --set simulate.end_time=0.1 -o serial01.h5
h5diff -q serial01.h5 recut.h5 /particles >/dev/null 2>&1 \
  && pass "re-cut run: /particles identical to serial" || fail "re-cut run: /particles differ"

# Checkpoints: a decomposed run interrupted after writing one, restarted on 2 ranks and on 1, ends
# where the uninterrupted serial run does, bit for bit (rank 0 writes the serial checkpoint).
long=(--set simulate.end_time=$END --set simulate.checkpoint_interval=0.002)
mpirun -n 2 "$BIN/simulate" -q --threads 1 assemblies/M01.h5 "${long[@]}" -o killed.h5 >out.txt 2>err.txt &
job=$!
for i in $(seq 1 400); do [ -f killed.checkpoint.h5 ] && break; sleep 0.05; done
sleep 0.5
# SIGINT to mpirun reaches both ranks; they stop together at one step (the interrupt is taken in
# the per-step reduction: no rank is left waiting in a collective) and leave the checkpoint. Each
# rank exits 130; mpirun itself reports 1 for a job it was asked to stop.
kill -INT $job 2>/dev/null; wait $job; RC=$?
[ "$RC" -ne 0 ] && pass "the interrupted job exits non-zero ($RC)" || fail "the interrupted job exited 0"
for r in 0 1; do
  grep -qF "simulate[$r]: interrupted; finished outputs are kept" err.txt \
    && pass "rank $r stopped on the interrupt" || fail "rank $r did not report the interrupt: $(head -3 err.txt)"
done
if [ -f killed.checkpoint.h5 ] && [ ! -f killed.h5 ]; then
  pass "interrupted after a checkpoint, before the end"
  cp killed.checkpoint.h5 again.checkpoint.h5
  run mpirun -n 2 "$BIN/simulate" -q --threads 1 assemblies/M01.h5 "${long[@]}" --restart killed.checkpoint.h5 -o killed.h5
  expect_rc 0 "restart on 2 ranks"
  h5diff -q serial.h5 killed.h5 /particles >/dev/null 2>&1 \
    && pass "restart on 2 ranks: /particles identical to the uninterrupted serial run" || fail "restart on 2 ranks: /particles differ"
  h5diff -q -p 1e-12 serial.h5 killed.h5 /observables >/dev/null 2>&1 \
    && pass "restart on 2 ranks: /observables within 1e-12" || fail "restart on 2 ranks: /observables differ"
  [ -f killed.checkpoint.h5 ] && fail "the checkpoint was left after the run completed" || pass "checkpoint removed at the end"
  run "$BIN/simulate" -q --threads 1 assemblies/M01.h5 "${long[@]}" --restart again.checkpoint.h5 -o again.h5
  expect_rc 0 "the same checkpoint restarted on 1 rank"
  h5diff -q serial.h5 again.h5 /particles >/dev/null 2>&1 \
    && pass "restart on 1 rank: /particles identical" || fail "restart on 1 rank: /particles differ"
else
  fail "no checkpoint before the kill (or the run finished first)"
fi

# Refused on every rank, before any step.
run mpirun -n 2 "$BIN/simulate" -q --threads 1 "$SRC/configs/scenes/sphere_on_wall.yaml" -o one.h5
expect_rc 1 "more ranks than grains refused"
expect_err "2 MPI ranks for 1 grains" "the refusal names the counts"
finish
