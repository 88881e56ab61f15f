# A real-like micro-CT scan end to end (issue 17): synth-ct's real-like test scan (560 labels at
# 5 µm: a log-normal size spread from dust 2-4 voxels across to grains 60 across, open and closed
# shells, pores inside grains, blur and noise) through segment, edt-build, assemble-column and a
# short dry run. The grain report lists what was skipped and why. The same scan segmented at
# 50 µm gives the same grains in voxel units: volumes 1000 times larger (to 1e-9: one
# multiplication by the voxel size in double) and identical sphericities and roundness.
source "$(dirname "$0")/lib.sh"

run "$BIN/synth-ct" -c "$SRC/configs/synth_real_test.yaml" -o scan
expect_rc 0 "synth-ct: the real-like test scan"
labels=$(sed -n 's/.*: \([0-9]*\) grains in.*/\1/p' err.txt)
[ -n "$labels" ] && [ "$labels" -ge 500 ] && pass "$labels labelled grains in the scan" || fail "only '$labels' grains in the scan"
shells=$(sed -n 's/.*, \([0-9]*\) shells,.*/\1/p' err.txt)
[ -n "$shells" ] && [ "$shells" -ge 20 ] && pass "$shells shells in the scan" || fail "only '$shells' shells"

# Segmentation keeps labels down to 8 voxels, so that dust reaches edt-build's size rules.
for h in 5e-6 50e-6; do
  run "$BIN/segment" -q scan/slices --voxel-size $h --set segment.min_grain_voxels=8 -o labels_$h.h5
  expect_rc 0 "segment at a voxel size of $h m"
done

# edt-build: dust below a quarter of the median diameter is skipped by rule, and grains that
# cannot be built (shell fragments too thin for a level set) are skipped, not fatal.
for h in 5e-6 50e-6; do
  run "$BIN/edt-build" labels_$h.h5 --set edt_build.min_diameter_relative=0.25 -o g_$h/grains.h5
  expect_rc 0 "edt-build at a voxel size of $h m"
  cp err.txt edt_$h.txt
done
cp edt_5e-6.txt err.txt
summary=$(grep -F "wrote g_5e-6/grains.h5" err.txt)
built=$(echo "$summary" | sed -n 's/.*: \([0-9]*\) grains, .*/\1/p')
skipped=$(echo "$summary" | sed -n 's/.* \([0-9]*\) skipped (.*/\1/p')
[ -n "$built" ] && [ "$built" -ge 250 ] && pass "$built grains built" || fail "only '$built' grains built: $summary"
[ -n "$skipped" ] && [ "$skipped" -ge 1 ] && pass "$skipped labels skipped, counted in the summary line" \
  || fail "no skipped labels counted: $summary"
# The report: /skipped/{id, voxel_count, reason}, one reason per skipped label.
h5col() {  # FILE DATASET: one value per line (the test helper h5values)
  "$H5VALUES" "$1" "$2" | tr ' ' '\n'
}
reasons=$("$H5VALUES" g_5e-6/grains.h5 /skipped/reason | grep -c -E 'min_voxels|min_diameter|build failed')
[ "$reasons" -eq "$skipped" ] && pass "grains.h5 /skipped gives a reason for each of the $skipped" \
  || fail "/skipped has $reasons recognised reasons for $skipped skipped labels"
[ "$(h5col g_5e-6/grains.h5 /skipped/id | wc -l)" -eq "$skipped" ] && pass "/skipped/id lists them" || fail "/skipped/id count"
rows=$(($(wc -l < g_5e-6/grains_sizes.csv) - 1))
[ "$rows" -eq $((built + skipped)) ] && pass "grains_sizes.csv: one row per label ($rows)" \
  || fail "grains_sizes.csv has $rows rows for $built built and $skipped skipped"
[ -s g_5e-6/grains_sizes.png ] && pass "grains_sizes.png written" || fail "no grains_sizes.png"
expect_err "d50" "the summary gives the size percentiles"

check_contract "the labels, grains and level sets at 5 and 50 µm" labels_5e-6.h5 labels_50e-6.h5 g_5e-6/grains.h5 g_50e-6/grains.h5
# 5 µm against 50 µm: the same labels, the same grains in voxel units (the columns compared are
# those of every grain built).
for h in 5e-6 50e-6; do
  [ "$(h5col g_$h/grains.h5 /grains/volume | wc -l)" -eq "$built" ] && pass "grains.h5 at $h m has $built volumes" \
    || fail "grains.h5 at $h m: $(h5col g_$h/grains.h5 /grains/volume | wc -l) volumes for $built grains"
done
[ "$(h5col labels_5e-6.h5 /grains/voxel_count | wc -l)" -eq "$rows" ] && pass "labels.h5 lists the $rows labels" \
  || fail "labels.h5 lists $(h5col labels_5e-6.h5 /grains/voxel_count | wc -l) labels, grains_sizes.csv $rows"
if cmp -s <(h5col labels_5e-6.h5 /grains/voxel_count) <(h5col labels_50e-6.h5 /grains/voxel_count); then
  pass "segment gives the same labels at 5 and 50 µm"
else fail "segment's labels depend on the voxel size"; fi
if cmp -s <(h5col g_5e-6/grains.h5 /grains/id) <(h5col g_50e-6/grains.h5 /grains/id); then
  pass "edt-build builds and skips the same grains at 5 and 50 µm"
else fail "the grains built differ between 5 and 50 µm"; fi
bad=$(paste <(h5col g_5e-6/grains.h5 /grains/volume) <(h5col g_50e-6/grains.h5 /grains/volume) |
  awk '{r = $2 / ($1 * 1000); if (r > 1 + 1e-9 || r < 1 - 1e-9) n++} END {print n + 0}')
[ "$bad" -eq 0 ] && pass "volumes scale as the cube of the voxel size (1e-9)" || fail "$bad volumes off the cube law"
for m in sphericity_krumbein sphericity_wadell roundness_wadell; do
  if cmp -s <(h5col g_5e-6/grains.h5 /grains/$m) <(h5col g_50e-6/grains.h5 /grains/$m); then
    pass "$m identical at 5 and 50 µm"
  else fail "$m differs between 5 and 50 µm"; fi
done

# assemble-column picks 288 grains of one size class from the scan, M01 and M20.
run "$BIN/assemble-column" g_5e-6/grains.h5 --set 'assemble.morphologies=[1,20]' -o asm
expect_rc 0 "assemble-column on the real-like grains"
[ -s asm/M01.h5 ] && [ -s asm/M20.h5 ] && pass "M01 and M20 written" || fail "assemblies missing: $(ls asm)"
expect_err "rule 'band'" "the column's grains come from the size band"
head -1 asm/series.csv | grep -q "in_band" && pass "series.csv reports the selection" || fail "series.csv lacks the selection"

run "$BIN/simulate" asm/M01.h5 --set simulate.end_time=0.02 -o runs/M01_dry.h5
expect_rc 0 "a short dry run of M01"
[ -s runs/M01_dry.h5 ] && pass "run file written" || fail "no run file"
check_contract "the assemblies and the run" asm/M01.h5 asm/M20.h5 runs/M01_dry.h5
finish
