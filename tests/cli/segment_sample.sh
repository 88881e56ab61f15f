# segment on the shipped sample writes labels.h5 (idem/labels) and prints a one-line summary; the
# file is byte-identical on one thread and on all.
source "$(dirname "$0")/lib.sh"
sample="$SRC/data_samples/sand_ct"
run "$BIN/segment" "$sample/slices" --voxel-size 40e-6 --threads 1 -o out1/labels.h5
expect_rc 0 "segment the sample (1 thread)"
[ -f out1/labels.h5 ] && pass "labels.h5 written" || fail "no labels.h5"
ls -A out1 | grep -q "\.part-" && fail "a temporary was left" || pass "no temporary left"
lines=$(wc -l < err.txt)
[ "$lines" -eq 1 ] && pass "one line on stderr" || fail "$lines lines on stderr"
expect_err "segment: " "summary names the tool"
grains=$(sed -n 's/^segment: \([0-9]*\) grains, porosity \(0\.[0-9]*\) (otsu threshold .*; wrote out1\/labels.h5$/\1/p' err.txt)
[ -n "$grains" ] && [ "$grains" -ge 194 ] && [ "$grains" -le 206 ] && pass "summary: $grains grains (200 true)" \
  || fail "summary grain count '$grains' is not within 3 % of 200"
porosity=$(sed -n 's/.* porosity \([0-9.]*\) .*/\1/p' err.txt)
awk -v p="$porosity" 'BEGIN { exit !(p > 0.44 && p < 0.50) }' && pass "porosity $porosity (truth 0.468)" \
  || fail "porosity '$porosity'"

# labels.h5 meets its contract (the counts of /grains/voxel_count against the volume included),
# and records the resolved settings.
check_contract "labels.h5" out1/labels.h5
"$H5VALUES" --attr config out1/labels.h5 | grep -q "voxel_size: 4e-05" && pass "resolved config recorded" \
  || fail "config not recorded"

run "$BIN/segment" -q "$sample/slices" --voxel-size 40e-6 --threads 2 -o out2/labels.h5
expect_rc 0 "segment the sample (2 threads)"
[ ! -s err.txt ] && pass "-q prints nothing" || fail "-q printed: $(head -2 err.txt)"
cmp -s out1/labels.h5 out2/labels.h5 && pass "1 and 2 threads give byte-identical labels.h5" \
  || fail "labels.h5 differs between 1 and 2 threads"

# A config file works like the flags.
printf 'segment:\n  voxel_size: 40e-6\n  denoise: median\n  min_grain_voxels: 100\n' > seg.yaml
run "$BIN/segment" -q -c seg.yaml "$sample/slices" -o out3/labels.h5
expect_rc 0 "segment with a config file (median denoising)"
[ -f out3/labels.h5 ] && pass "labels.h5 written from a config" || fail "no labels.h5 from a config"
finish
