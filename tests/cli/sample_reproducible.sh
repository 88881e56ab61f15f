# data_samples/sand_ct is exactly what synth-ct makes from its recorded settings: regenerating it
# gives byte-identical slices and truth, on one thread and on all. It holds what the issue asks:
# at least 100 grains, most of them touching.
source "$(dirname "$0")/lib.sh"
sample="$SRC/data_samples/sand_ct"
# (truth.h5 records the creating tool's version, so against the committed copy its contents are
# compared by the unit test Sample.CommittedTruthMatchesRegeneration; here the slices and settings.)
for threads in 1 0; do
  run "$BIN/synth-ct" -q --threads $threads -c "$sample/synth_ct.yaml" -o "again_$threads"
  expect_rc 0 "regenerate the sample (threads=$threads)"
  if diff -r "$sample/slices" "again_$threads/slices" >diff.txt && cmp -s "$sample/synth_ct.yaml" "again_$threads/synth_ct.yaml"; then
    pass "regenerated slices and settings are byte-identical to data_samples (threads=$threads)"
  else
    fail "regenerated sample differs (threads=$threads): $(head -3 diff.txt)"
  fi
done
if diff -r again_1 again_0 >diff.txt; then pass "1 and all threads give byte-identical files, truth.h5 included"
else fail "thread count changes the files: $(head -3 diff.txt)"; fi
check_contract "the committed and the regenerated truth.h5" "$sample/truth.h5" again_1/truth.h5
n=$(ls "$sample/slices" | grep -c '\.tif$')
[ "$n" -ge 100 ] && pass "$n slices" || fail "only $n slices"
size=$(du -sk "$sample" | cut -f1)
[ "$size" -le 6000 ] && pass "sample is ${size} KiB" || fail "sample is ${size} KiB, over 6 MB"
run "$BIN/synth-ct" -c "$sample/synth_ct.yaml" --set synth_ct.size=[128,128,128] -o again_log
grains=$(sed -n 's/.*: \([0-9]*\) grains in.*/\1/p' err.txt)
touching=$(sed -n 's/.*, \([0-9]*\) grains touch another.*/\1/p' err.txt)
[ -n "$grains" ] && [ "$grains" -ge 100 ] && pass "$grains grains" || fail "grain count '$grains' below 100"
[ -n "$touching" ] && [ "$touching" -ge $((grains * 8 / 10)) ] && pass "$touching grains touch another" \
  || fail "only '$touching' of $grains grains touch"
finish
