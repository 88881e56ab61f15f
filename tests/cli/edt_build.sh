# edt-build on the shipped sample: grains.h5 + grains.vdb side by side, written atomically; bad
# input and bad settings fail with the documented exit codes. (One thread against two on the
# sample: edt_build_threads.sh, label slow; on a small volume: EdtBuild.SameFilesForAnyThreadCount.)
source "$(dirname "$0")/lib.sh"
labels="$SRC/data_samples/sand_ct/truth.h5"

run "$BIN/edt-build" --threads 2 "$labels" -o out/grains.h5
expect_rc 0 "edt-build on data_samples/sand_ct/truth.h5"
[ -s out/grains.h5 ] && [ -s out/grains.vdb ] && pass "grains.h5 and grains.vdb written side by side" \
  || fail "missing out/grains.h5 or out/grains.vdb"
expect_err ": 200 grains," "all 200 grains of the sample built"
expect_err "mean sphericity Krumbein" "summary line with the mean sphericities"
check_contract "grains.h5 and grains.vdb" out/grains.h5
head -n 1 out/grains_sizes.csv | grep -qx 'id,voxel_count,equivalent_diameter,diameter_voxels,touches_edge,status,reason' \
  && pass "grains_sizes.csv header" || fail "grains_sizes.csv header: $(head -n 1 out/grains_sizes.csv)"
leftover=$(ls -a out | grep -c '\.part-')
[ "$leftover" -eq 0 ] && pass "no temporaries left" || fail "temporaries left in out/: $(ls -a out)"

# grains.h5 given where labels.h5 is expected: a schema error naming both schemas.
run "$BIN/edt-build" out/grains.h5 -o again/grains.h5
expect_rc 2 "grains.h5 given as input"
expect_err "holds 'idem/grains' but 'idem/labels' is expected" "wrong schema message"
[ ! -e again ] || [ -z "$(ls -A again)" ] && pass "nothing written on a schema error" || fail "output written: $(ls again)"

# Settings: documented keys print with units; a misspelt key is a configuration error.
run "$BIN/edt-build" --print-config
expect_rc 0 "--print-config"
for key in smoothing node_spacing heaviside_width narrow_band min_voxels preserve_volume; do
  expect_out "$key:" "--print-config lists edt_build.$key"
done
run "$BIN/edt-build" --set edt_build.smothing=2 "$labels" -o bad/grains.h5
expect_rc 1 "misspelt key"
expect_err "did you mean 'smoothing'" "misspelt key suggestion"
run "$BIN/edt-build" --set edt_build.node_spacing=2 "$labels" -o bad/grains.h5
expect_rc 1 "node_spacing out of range"
[ ! -e bad ] && pass "nothing written on a configuration error" || fail "output written on a configuration error"

# An output that cannot take its name (a folder is in the way of grains.vdb): exit 2, and
# grains.h5 is not left alone under its final name.
mkdir -p blocked/grains.vdb/occupied
run "$BIN/edt-build" -q "$labels" -o blocked/grains.h5
expect_rc 2 "grains.vdb blocked by a folder"
[ ! -e blocked/grains.h5 ] && pass "no grains.h5 without its grains.vdb" || fail "grains.h5 left without grains.vdb"

# Ctrl-C during the build, at three moments (grains are built in parallel, and a grain whose
# sibling was interrupted must not be cut short inside OpenVDB: that crashed with SIGSEGV):
# exit 130, neither file under its final name, no temporaries.
for delay in 0.8 1.5 2.5; do
  rm -rf int && mkdir int
  "$BIN/edt-build" --threads 2 "$labels" -o int/grains.h5 >out.txt 2>err.txt &
  pid=$!
  sleep $delay
  kill -s INT $pid
  wait $pid
  RC=$?
  expect_rc 130 "SIGINT during the build after ${delay} s"
  [ ! -e int/grains.h5 ] && [ ! -e int/grains.vdb ] && pass "SIGINT: no final output" || fail "SIGINT left $(ls int)"
  [ "$(ls -A int 2>/dev/null | grep -c '\.part-')" -eq 0 ] && pass "SIGINT: no temporaries" || fail "SIGINT left temporaries"
done
finish
