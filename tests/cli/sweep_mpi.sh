# The collapse sweep over MPI ranks (issue 8): `mpirun -n 2 sweep` on two members, dry and wet,
# gives run files whose datasets are those of serial simulate runs bit for bit (each run is
# whole on one rank, at the same thread count) and the same analyze tables; a second call keeps
# the finished runs; bad input is refused with its exit code.
source "$(dirname "$0")/lib.sh"
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 OMPI_MCA_rmaps_base_oversubscribe=1
END=0.004   # s: a few fluid steps of the wet runs, a few thousand DEM steps of the dry ones
WET="$SRC/configs/wet.yaml"
run "$BIN/edt-build" -q "$SRC/data_samples/sand_ct/truth.h5" -o grains.h5
expect_rc 0 "edt-build on the sample's truth labels"
run "$BIN/assemble-column" -q grains.h5 --set 'assemble.morphologies=[1,20]' --set assemble.layers=8 -o assemblies
expect_rc 0 "assemble-column M01 and M20, 8 layers"

# The serial pipeline's runs (pipelines/Makefile: dry-sweep, wet-sweep) and its analyze.
for m in 01 20; do
  run "$BIN/simulate" -q --threads 1 assemblies/M$m.h5 --set simulate.end_time=$END -o serial/runs/M${m}_dry.h5
  expect_rc 0 "serial simulate M$m dry"
  run "$BIN/simulate" -q --threads 1 -c "$WET" assemblies/M$m.h5 --set simulate.end_time=$END -o serial/runs/M${m}_wet.h5
  expect_rc 0 "serial simulate M$m wet"
done
run "$BIN/analyze" -q --threads 1 serial/runs/M01_dry.h5 serial/runs/M20_dry.h5 serial/runs/M01_wet.h5 serial/runs/M20_wet.h5 \
  --set analyze.paraview=false -o serial/results
expect_rc 0 "serial analyze"

# The same over two ranks.
run mpirun -n 2 "$BIN/sweep" --threads 1 --assemblies assemblies --morphologies '[1,20]' --end-time $END \
  --wet-config "$WET" --set analyze.paraview=false -o mpi
expect_rc 0 "mpirun -n 2 sweep, two members dry and wet"
expect_err "sweep[0]: 4 runs (dry, wet, 0.004 s each) over 2 ranks" "the plan is stated"
[ "$(grep -c ': done in ' err.txt)" -eq 4 ] && pass "four runs done" || fail "runs done: $(grep -c ': done in ' err.txt)"
grep -q 'sweep\[0\]: .*done in' err.txt && grep -q 'sweep\[1\]: .*done in' err.txt \
  && pass "both ranks took runs" || fail "one rank took every run"
for r in M01_dry M20_dry M01_wet M20_wet; do
  # Every dataset of the grains, observables and fluid fields; root attributes (the command
  # line, the config's origins) legitimately differ.
  for obj in /particles /observables; do
    h5diff -q "serial/runs/$r.h5" "mpi/runs/$r.h5" $obj >/dev/null 2>&1 \
      && pass "$r $obj identical to serial" || fail "$r $obj differs from serial: $(h5diff -q serial/runs/$r.h5 mpi/runs/$r.h5 $obj 2>&1 | head -3)"
  done
done
for r in M01_wet M20_wet; do
  h5diff -q "serial/runs/$r.h5" "mpi/runs/$r.h5" /fields >/dev/null 2>&1 \
    && pass "$r /fields identical to serial" || fail "$r /fields differ from serial"
done
for f in fit.csv dry_vs_wet.csv; do
  cmp -s "serial/results/$f" "mpi/results/$f" && pass "results/$f identical to serial" || fail "results/$f differs"
done
# runout.csv ends with each run's file path, which is the one thing that differs.
cmp -s <(sed 's/,[^,]*$//' serial/results/runout.csv) <(sed 's/,[^,]*$//' mpi/results/runout.csv) \
  && pass "results/runout.csv identical to serial but for the run paths" || fail "results/runout.csv differs"
[ "$(wc -l < mpi/results/runout.csv)" -eq 5 ] && pass "runout.csv has four rows" || fail "runout.csv rows"
ls -aR mpi | grep -q '\.part-' && fail "a temporary was left" || pass "no temporary left"
check_contract "the sweep's runs" mpi/runs/M01_dry.h5 mpi/runs/M20_dry.h5 mpi/runs/M01_wet.h5 mpi/runs/M20_wet.h5

# Resuming: the finished runs are kept, analyze runs again.
run mpirun -n 2 "$BIN/sweep" --threads 1 --assemblies assemblies --morphologies '[1,20]' --end-time $END \
  --wet-config "$WET" --set analyze.paraview=false -o mpi
expect_rc 0 "a second sweep"
[ "$(grep -c 'exists, kept' err.txt)" -eq 4 ] && pass "every finished run kept" || fail "kept: $(grep -c 'exists, kept' err.txt)"
# Resuming with M01's two runs missing: the plan of a whole sweep gives both to rank 0 (the longest
# first, to the least loaded rank); the runs left are assigned anew, one to each rank.
rm mpi/runs/M01_dry.h5 mpi/runs/M01_wet.h5
run mpirun -n 2 "$BIN/sweep" --threads 1 --assemblies assemblies --morphologies '[1,20]' --end-time $END \
  --wet-config "$WET" --set analyze.paraview=false -o mpi
expect_rc 0 "a sweep with two runs left"
[ "$(grep -c 'exists, kept' err.txt)" -eq 2 ] && pass "the two finished runs kept" || fail "kept: $(grep -c 'exists, kept' err.txt)"
grep -q 'sweep\[0\]: .*done in' err.txt && grep -q 'sweep\[1\]: .*done in' err.txt \
  && pass "the runs left went to both ranks" || fail "one rank took both runs left"
for r in M01_dry M01_wet; do
  h5diff -q "serial/runs/$r.h5" "mpi/runs/$r.h5" /particles >/dev/null 2>&1 \
    && pass "$r rerun identical to serial" || fail "$r rerun differs from serial"
done

# Hosts from a hostfile (here this machine, two slots): the same command a cluster takes.
echo "localhost slots=2" > hosts
run mpirun --hostfile hosts -n 2 "$BIN/sweep" --threads 1 --assemblies assemblies --morphologies '[1,20]' \
  --conditions '[dry]' --end-time $END --set analyze.paraview=false -o hosted
expect_rc 0 "mpirun --hostfile hosts -n 2 sweep"
for r in M01_dry M20_dry; do
  h5diff -q "serial/runs/$r.h5" "hosted/runs/$r.h5" /particles >/dev/null 2>&1 \
    && pass "$r from the hostfile run identical to serial" || fail "$r from the hostfile run differs"
done

# A sweep stopped in the middle of a run: the next one continues that run from its checkpoint
# (sweep.checkpoint_interval) and ends where an uninterrupted simulate does, bit for bit.
LONG=0.15
run "$BIN/simulate" -q --threads 1 assemblies/M01.h5 --set simulate.end_time=$LONG -o whole_M01.h5
"$BIN/sweep" --threads 1 --assemblies assemblies --morphologies '[1]' --conditions '[dry]' --end-time $LONG \
  --set sweep.checkpoint_interval=0.002 --set analyze.paraview=false -o stopped >out.txt 2>err.txt &
job=$!
for i in $(seq 1 400); do [ -f stopped/runs/M01_dry.checkpoint.h5 ] && break; sleep 0.05; done
sleep 0.5
kill -INT $job 2>/dev/null; wait $job
if [ -f stopped/runs/M01_dry.checkpoint.h5 ] && [ ! -f stopped/runs/M01_dry.h5 ]; then
  pass "the sweep stopped after a checkpoint of its run"
  run "$BIN/sweep" --threads 1 --assemblies assemblies --morphologies '[1]' --conditions '[dry]' --end-time $LONG \
    --set sweep.checkpoint_interval=0.002 --set analyze.paraview=false -o stopped
  expect_rc 0 "the sweep run again"
  expect_err "M01 dry: continuing from stopped/runs/M01_dry.checkpoint.h5" "it continues the run from its checkpoint"
  h5diff -q whole_M01.h5 stopped/runs/M01_dry.h5 /particles >/dev/null 2>&1 \
    && pass "the continued run identical to an uninterrupted one" || fail "the continued run differs"
else
  fail "no checkpoint before the interrupt, or the run finished first"
fi

# Refusals: wet runs without their configuration, a missing assembly, a bad condition.
run "$BIN/sweep" --assemblies assemblies --morphologies '[1]' --conditions '[wet]' --end-time $END -o nowet
expect_rc 1 "wet runs without --wet-config"
expect_err "sweep.wet_config" "the missing key is named"
run mpirun -n 2 "$BIN/sweep" --assemblies assemblies --morphologies '[1,5]' --conditions '[dry]' --end-time $END -o missing
expect_rc 2 "a member without an assembly"
expect_err "assemblies/M05.h5 does not exist" "the missing assembly is named"
[ -f missing/runs/M01_dry.h5 ] && pass "the other run still ran" || fail "a failed run stopped the others"
[ ! -e missing/results ] && pass "no analyze after a failure" || fail "analyze ran after a failure"
run "$BIN/sweep" --assemblies assemblies --conditions '[damp]' -o bad
expect_rc 1 "unknown condition"
expect_err "sweep.conditions (--conditions [damp]): 'damp' is not one of: dry, wet" "the bad condition is named"
finish
