# analyze on real runs: the sample's grains (edt-build on the sample's truth labels), a short
# column (8 layers instead of 48) of M01 and M20, 0.03 s of collapse each; then the tables, the
# figures and the ParaView series, and the errors: wrong schema and missing files exit 2, bad
# settings exit 1.
source "$(dirname "$0")/lib.sh"
run "$BIN/edt-build" -q "$SRC/data_samples/sand_ct/truth.h5" -o grains.h5
expect_rc 0 "edt-build on the sample's truth labels"
run "$BIN/assemble-column" -q grains.h5 --set 'assemble.morphologies=[1,20]' --set assemble.layers=8 -o assemblies
expect_rc 0 "assemble-column M01 and M20, 8 layers"
for m in 01 20; do
  run "$BIN/simulate" -q assemblies/M$m.h5 --set simulate.end_time=0.03 -o runs/M${m}_dry.h5
  expect_rc 0 "simulate M$m for 0.03 s"
done

check_contract "grains.h5, the assemblies and the runs" grains.h5 assemblies/M01.h5 assemblies/M20.h5 \
  runs/M01_dry.h5 runs/M20_dry.h5

run "$BIN/analyze" runs/M01_dry.h5 runs/M20_dry.h5 -o results
expect_rc 0 "analyze two runs"
expect_err "M01_dry (dry, M1" "the log names each run"
for f in runout.csv fit.csv energy.csv trajectories_dry.png snapshots_dry.png energy_dry.png displacement.png \
         energy_max.png M01_dry.xdmf M01_dry.paraview.h5 M20_dry.xdmf M20_dry.paraview.h5; do
  [ -s "results/$f" ] && pass "wrote $f" || fail "no results/$f"
done
for f in results/*.png; do
  [ "$(head -c 4 "$f" | tail -c 3)" = "PNG" ] && pass "$f is a PNG" || fail "$f is not a PNG"
done
ls -a results | grep -q '\.part-' && fail "temporaries left in results/" || pass "no temporaries left"
check_contract "the ParaView series and their .xdmf" results/M01_dry.paraview.h5 results/M20_dry.paraview.h5

# runout.csv: the contract's columns first, one row per run, finite numbers.
head -n 1 results/runout.csv | grep -q '^run,morphology,condition,mean_sphericity,mean_roundness,friction,x_disp,z_disp,runout' \
  && pass "runout.csv header" || fail "runout.csv header: $(head -n 1 results/runout.csv)"
[ "$(wc -l < results/runout.csv)" -eq 3 ] && pass "runout.csv has two rows" || fail "runout.csv rows: $(wc -l < results/runout.csv)"
awk -F, 'NR > 1 { if ($3 != "dry" || !($4 > 0.5 && $4 <= 1.0) || $7 == "nan" || !($8 > 0) || $9 == "nan") bad = 1 }
         END { exit bad }' results/runout.csv \
  && pass "runout.csv: dry, sphericity in (0.5, 1], finite x_disp and runout, the column fell (z_disp > 0)" \
  || fail "runout.csv values: $(cat results/runout.csv)"
awk -F, 'NR == 2 && $1 == "M01_dry" && $2 == 1 { ok1 = 1 } NR == 3 && $1 == "M20_dry" && $2 == 20 { ok2 = 1 }
         END { exit !(ok1 && ok2) }' results/runout.csv && pass "rows name M01 and M20" || fail "row names"

# fit.csv: two runs, so either an exact interpolation (both x_disp > 0: r2 = 1) or nan with a reason.
head -n 1 results/fit.csv | grep -q '^condition,alpha,beta,r2' && pass "fit.csv header" || fail "fit.csv header"
positive=$(awk -F, 'NR > 1 && $7 > 0 { n++ } END { print n + 0 }' results/runout.csv)
if [ "$positive" -eq 2 ]; then
  awk -F, 'NR == 2 { exit !($1 == "dry" && $2 != "nan" && $3 > 0 && $4 > 0.999999999) }' results/fit.csv \
    && pass "fit through two points is exact (r2 = 1)" || fail "fit.csv: $(cat results/fit.csv)"
else
  grep -q '^dry,nan,nan,nan,2' results/fit.csv && pass "fit.csv has nan for dry" || fail "fit.csv: $(cat results/fit.csv)"
  expect_err "needs at least 2 runs with x_disp > 0" "the log says why there is no fit"
fi

# energy.csv: long format, time and energies in the paper's units, at most energy_rows rows per run.
head -n 1 results/energy.csv | grep -qx 'run,condition,morphology,t_star,ex_star,ez_star' \
  && pass "energy.csv header" || fail "energy.csv header"
awk -F, 'NR > 1 { n[$1]++; if ($4 < 0 || $5 < 0 || $6 < 0) bad = 1; last[$1] = $4 }
         END { for (r in n) if (n[r] > 1000 || last[r] < 3) bad = 1; exit bad }' results/energy.csv \
  && pass "energy.csv: <= 1000 rows per run, non-negative, reaching t* > 3 (0.03 s)" || fail "energy.csv values"
run "$BIN/analyze" -q runs/M01_dry.h5 runs/M20_dry.h5 --set analyze.energy_rows=50 --set analyze.plots=false \
    --set analyze.paraview=false -o results_small
expect_rc 0 "analyze with energy_rows=50, no plots, no ParaView series"
[ "$(grep -c '^M01_dry,' results_small/energy.csv)" -le 50 ] && pass "energy_rows caps the rows" || fail "energy_rows"
ls results_small/*.png results_small/*.xdmf >/dev/null 2>&1 && fail "plots or series written though turned off" \
  || pass "plots and series can be turned off"

# Bad input and settings.
run "$BIN/analyze" assemblies/M01.h5 -o bad
expect_rc 2 "an assembly is not a run"
expect_err "analyze: " "the message is prefixed with the tool"
expect_err "'idem/assembly' but 'idem/run' is expected" "the message names both schemas"
[ -e bad/runout.csv ] && fail "wrote results for a bad input" || pass "nothing written for a bad input"
run "$BIN/analyze" runs/M01_dry.h5 runs/nothing.h5 -o bad
expect_rc 2 "a missing run"
expect_err "nothing.h5" "the message names the missing file"
run "$BIN/analyze" runs/M01_dry.h5 --set analyze.deposit_gap=-1 -o bad
expect_rc 1 "a negative deposit gap"
expect_err "deposit_gap" "the message names the key"
run "$BIN/analyze" runs/M01_dry.h5 --set analyze.deposit_gpa=1 -o bad
expect_rc 1 "a misspelt key"
expect_err "did you mean 'deposit_gap'" "the message suggests the key"
finish
