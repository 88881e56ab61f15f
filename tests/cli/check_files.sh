# check-files on files the tools make: each passes with one "ok" line on stdout and exit 0; a file
# that breaks its contract (a grains.h5 without its grains.vdb, level sets of other grains, a
# file that is not HDF5, one that is not idem's) is named with the object at fault, every other
# file is still checked, and the exit code is 2 (a file-schema error). (Files broken dataset by
# dataset: the unit test test_contracts.)
source "$(dirname "$0")/lib.sh"
truth="$SRC/data_samples/sand_ct/truth.h5"
run "$BIN/edt-build" -q "$truth" --set edt_build.min_voxels=9000 -o big/grains.h5
expect_rc 0 "edt-build on the sample's largest grains"
run "$BIN/edt-build" -q "$truth" --set edt_build.min_voxels=10100 -o fewer/grains.h5
expect_rc 0 "edt-build on fewer of them"

run "$BIN/check-files" "$truth" big/grains.h5
expect_rc 0 "labels.h5 and grains.h5 as the tools write them"
expect_out "truth.h5: ok (idem/labels 1.0)" "labels.h5: ok, with its schema and version"
expect_out "big/grains.h5: ok (idem/grains 1.0)" "grains.h5: ok (its grains.vdb included)"
[ "$(wc -l < out.txt)" -eq 2 ] && pass "one line per file" || fail "$(wc -l < out.txt) lines for 2 files"
expect_err "check-files: 2 files checked: each meets its contract" "the summary on stderr"

# Broken: grains.h5 without its level sets, with the level sets of other grains, text, and an
# HDF5 file that is not idem's.
mkdir -p alone mixed
cp big/grains.h5 alone/grains.h5
cp big/grains.h5 mixed/grains.h5 && cp fewer/grains.vdb mixed/grains.vdb
echo "not HDF5" > text.h5
h5copy -i "$truth" -o plain.h5 -s /labels -d /volume >/dev/null 2>&1 || fail "h5copy could not make a plain HDF5 file"
run "$BIN/check-files" alone/grains.h5 mixed/grains.h5 text.h5 plain.h5 "$truth"
expect_rc 2 "files that break their contract: exit 2"
expect_out "alone/grains.h5: grains.vdb: missing" "a grains.h5 without its grains.vdb"
expect_out "mixed/grains.h5: grains.vdb: has no grid for" "level sets of other grains"
expect_out "text.h5: cannot open: not an HDF5 file" "a file that is not HDF5"
expect_out "plain.h5: attribute 'schema': missing: not an idem file" "an HDF5 file without a schema"
expect_out "truth.h5: ok (idem/labels 1.0)" "the good file among them still checked"
expect_err "check-files: 4 of 5 files break the contract" "the summary counts the files at fault"

run "$BIN/check-files" big/grains.h5 -o report.txt
expect_rc 1 "-o is refused: check-files writes nothing"
[ ! -e report.txt ] && pass "nothing written" || fail "report.txt written"
run "$BIN/check-files" absent.h5
expect_rc 2 "a missing file"
expect_out "absent.h5: cannot open: no such file" "the missing file is named"
finish
