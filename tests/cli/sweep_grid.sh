# A sweep over settings (issue 20): `sweep --grid` with two keys of two values each, on two
# members, dry, on a short run. Each combination's runs land in their own folder and are exactly
# the runs simulate makes with the same --set values (the setting acts, and acts as simulate's);
# the two values of each key give different runs (neither key is silently ignored); runout.csv,
# fit.csv carry a column per key with each run's value; the make target gives the same tables;
# sweep.grid in a YAML file works as --grid does; bad grids are refused before any run starts.
source "$(dirname "$0")/lib.sh"
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 OMPI_MCA_rmaps_base_oversubscribe=1
END=0.004   # s: a few thousand DEM steps, long enough for the column to start moving
run "$BIN/edt-build" -q "$SRC/data_samples/sand_ct/truth.h5" -o grains.h5
expect_rc 0 "edt-build on the sample's truth labels"
run "$BIN/assemble-column" -q grains.h5 --set 'assemble.morphologies=[1,20]' --set assemble.layers=8 -o assemblies
expect_rc 0 "assemble-column M01 and M20, 8 layers"

GRID=(--grid 'scene.material.global_damping=[0,20]' --grid 'simulate.safety=[0.25,0.5]')
run "$BIN/sweep" --threads 1 --assemblies assemblies --morphologies '[1,20]' --conditions '[dry]' --end-time $END \
  "${GRID[@]}" --set analyze.paraview=false --set analyze.plots=false -o grid
expect_rc 0 "sweep --grid, two keys of two values, M01 and M20 dry"
expect_err "8 runs (dry, 0.004 s each; 4 combinations of scene.material.global_damping (2) x simulate.safety (2))" \
  "the plan names the grid"
expect_err "4 groups of runs by scene.material.global_damping, simulate.safety" "analyze states the groups"
expect_err "M01_dry_global_damping-0_safety-0.25 (dry, global_damping=0, safety=0.25, M1" "each run is named by its values"
COMBOS="global_damping=0/safety=0.25 global_damping=0/safety=0.5 global_damping=20/safety=0.25 global_damping=20/safety=0.5"
n=0
for c in $COMBOS; do for m in 01 20; do [ -f "grid/$c/runs/M${m}_dry.h5" ] && n=$((n + 1)); done; done
[ $n -eq 8 ] && pass "eight runs, each in its combination's folder" || fail "$n of 8 runs in their folders"

# A combination's run is the run simulate makes with the same settings, bit for bit.
run "$BIN/simulate" -q --threads 1 assemblies/M20.h5 --set simulate.end_time=$END \
  --set scene.material.global_damping=0 --set simulate.safety=0.25 -o direct_M20.h5
expect_rc 0 "simulate M20 with global_damping 0 and safety 0.25"
h5diff -q direct_M20.h5 "grid/global_damping=0/safety=0.25/runs/M20_dry.h5" /particles >/dev/null 2>&1 \
  && pass "the grid's run equals simulate --set with the same values" \
  || fail "the grid's run differs from simulate --set with the same values"
# Each key acts: its two values give different grain paths.
h5diff -q "grid/global_damping=0/safety=0.25/runs/M20_dry.h5" "grid/global_damping=20/safety=0.25/runs/M20_dry.h5" \
  /particles/grains/position >/dev/null 2>&1 && fail "global_damping 0 and 20 gave the same run" \
  || pass "global_damping 0 and 20 give different runs"
# The safety factor sets the automatic step: 0.25 gives half the step of 0.5 (the critical step
# is the same), to rounding.
dt_q=$("$H5VALUES" --attr time_step "grid/global_damping=0/safety=0.25/runs/M01_dry.h5" /parameters)
dt_h=$("$H5VALUES" --attr time_step "grid/global_damping=0/safety=0.5/runs/M01_dry.h5" /parameters)
awk -v a="$dt_q" -v b="$dt_h" 'BEGIN { r = b / a; print (r > 2 - 1e-12 && r < 2 + 1e-12 ? "ok" : "FAIL"), \
  "safety 0.5 gives twice the step of 0.25 (" a " s, " b " s)" }' | claims

# The tables: a column per key, each run's values; one fit per combination.
head -1 grid/results/runout.csv | grep -q ',path,scene.material.global_damping,simulate.safety$' \
  && pass "runout.csv ends with a column per key" || fail "runout.csv header: $(head -1 grid/results/runout.csv)"
[ "$(tail -n +2 grid/results/runout.csv | wc -l)" -eq 8 ] && pass "runout.csv has eight rows" || fail "runout.csv rows"
# Every row's key values are those of the folder its run is in.
awk -F, 'NR > 1 { p = $(NF - 2); d = $(NF - 1); s = $NF;
  if (index(p, "global_damping=" d "/safety=" s "/") == 0) bad++ }
  END { print (bad == 0 ? "ok" : "FAIL"), "each row of runout.csv has the values of its run'"'"'s folder (" bad + 0 " wrong)" }' \
  grid/results/runout.csv | claims
head -1 grid/results/fit.csv | grep -q ',spearman_s_runout,scene.material.global_damping,simulate.safety$' \
  && pass "fit.csv ends with a column per key" || fail "fit.csv header: $(head -1 grid/results/fit.csv)"
[ "$(tail -n +2 grid/results/fit.csv | cut -d, -f1,10,11 | sort -u | wc -l)" -eq 4 ] \
  && pass "fit.csv has one row per combination" || fail "fit.csv: $(cat grid/results/fit.csv)"

# Resuming keeps every finished run.
run "$BIN/sweep" --threads 1 --assemblies assemblies --morphologies '[1,20]' --conditions '[dry]' --end-time $END \
  "${GRID[@]}" --set analyze.paraview=false --set analyze.plots=false -o grid
expect_rc 0 "the same grid sweep again"
[ "$(grep -c 'exists, kept' err.txt)" -eq 8 ] && pass "every finished run kept" || fail "kept: $(grep -c 'exists, kept' err.txt)"

# From make: the pipeline's grid-sweep target over two ranks gives the same tables.
mkdir -p mk/assemblies
cp "$SRC/data_samples/sand_ct/truth.h5" mk/labels.h5
cp grains.h5 grains.vdb mk/ 2>/dev/null; cp assemblies/M01.* assemblies/M20.* mk/assemblies/
touch mk/labels.h5; sleep 0.02; touch mk/grains.h5 mk/grains.vdb; sleep 0.02
touch mk/assemblies/series-M01-M20.stamp; sleep 0.02; touch mk/assemblies/*.h5 mk/assemblies/*.vdb 2>/dev/null
run make -C "$SRC/pipelines" BIN="$BIN" OUT="$WORK/mk" MORPHS="1 20" CONDITIONS=dry END_TIME=$END NP=2 \
  GRID="scene.material.global_damping=[0,20] simulate.safety=[0.25,0.5]" \
  CONFIG="$SRC/configs/project.yaml" grid-sweep
expect_rc 0 "make -C pipelines grid-sweep"
grep -q 'assemble-column\|edt-build\|segment ' out.txt && fail "make rebuilt the assemblies" || pass "make took the assemblies as they are"
cmp -s <(cut -d, -f1-21,23- grid/results/runout.csv) <(cut -d, -f1-21,23- mk/grid/results/runout.csv) \
  && pass "make's runout.csv equals the tool's but for the run paths" || fail "make's runout.csv differs"
cmp -s grid/results/fit.csv mk/grid/results/fit.csv && pass "make's fit.csv equals the tool's" || fail "make's fit.csv differs"
run make -C "$SRC/pipelines" BIN="$BIN" OUT="$WORK/mk" MORPHS="1 20" CONDITIONS=dry grid-sweep
expect_rc 2 "grid-sweep without GRID"
expect_err "grid-sweep: give GRID" "the missing GRID is named"

# sweep.grid in a configuration file: the same as --grid (one key, one value here).
printf 'sweep:\n  grid:\n    scene.material.friction: [0.3]\n' > grid.yaml
run "$BIN/sweep" -c grid.yaml --threads 1 --assemblies assemblies --morphologies '[1]' --conditions '[dry]' \
  --end-time $END --set analyze.paraview=false --set analyze.plots=false -o yamlgrid
expect_rc 0 "sweep with sweep.grid in a file"
[ -f "yamlgrid/friction=0.3/runs/M01_dry.h5" ] && pass "its run is in friction=0.3/" || fail "no yamlgrid/friction=0.3/runs/M01_dry.h5"
"$H5VALUES" --attr friction "yamlgrid/friction=0.3/runs/M01_dry.h5" /parameters | grep -qx '0.29999999999999999\|0.3' \
  && pass "the run's friction is 0.3 (the override acted on the assembly)" || fail "friction not 0.3"
tail -1 yamlgrid/results/runout.csv | grep -q ',0.3$' && pass "runout.csv carries friction 0.3" || fail "runout.csv: $(tail -1 yamlgrid/results/runout.csv)"

# Refusals, before any run starts: a misspelt key, a value out of range, a coupling setting on
# dry runs (it would not act), a key given twice, a key of the sweep itself.
run "$BIN/sweep" --assemblies assemblies --morphologies '[1]' --conditions '[dry]' --end-time $END \
  --grid 'scene.material.global_dampin=[0,20]' -o bad1
expect_rc 1 "a misspelt grid key"
expect_err "global_dampin" "the misspelt key is named"
[ ! -e bad1 ] || [ -z "$(find bad1 -name '*.h5')" ] && pass "no run started" || fail "runs started with a bad key"
run "$BIN/sweep" --assemblies assemblies --morphologies '[1]' --conditions '[dry]' --end-time $END \
  --grid 'simulate.safety=[0.5,2]' -o bad2
expect_rc 1 "a grid value out of range"
expect_err "safety" "the key with the bad value is named"
[ -z "$(find bad2 -name '*.h5' 2>/dev/null)" ] && pass "no run started with a value out of range" || fail "a run started"
run "$BIN/sweep" --assemblies assemblies --morphologies '[1]' --conditions '[dry]' --end-time $END \
  --grid 'coupling.grain_courant=[0.25,0.5]' -o bad3
expect_rc 1 "a coupling setting crossed with dry runs"
expect_err "would not act" "the reason is given"
run "$BIN/sweep" --assemblies assemblies --conditions '[dry]' --grid 'simulate.safety=[0.25]' \
  --grid 'simulate.safety=[0.5]' -o bad4
expect_rc 1 "a key given twice"
expect_err "simulate.safety is already in the grid" "the repeated key is named"
run "$BIN/sweep" --assemblies assemblies --conditions '[dry]' --grid 'sweep.end_time=[0.1,0.2]' -o bad5
expect_rc 1 "a key of the sweep itself"
expect_err "not of the runs" "the reason is given"
finish
