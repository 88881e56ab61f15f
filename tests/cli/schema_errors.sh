# Inputs of the wrong kind exit 2 with a message saying what the file is and what was expected.
source "$(dirname "$0")/lib.sh"
labels="$SRC/data_samples/sand_ct/truth.h5"
run "$BIN/assemble-column" "$labels" -o assemblies
expect_rc 2 "labels file given where grains.h5 is expected"
expect_err "holds 'idem/labels' but 'idem/grains' is expected" "wrong schema message"
[ ! -e assemblies ] && pass "nothing written" || fail "an output was written"

run "$BIN/simulate" "$labels" -o run.h5
expect_rc 2 "labels file given to simulate"
expect_err "but 'idem/assembly' is expected" "simulate wrong schema message"

run "$BIN/edt-build" no_such_file.h5 -o grains.h5
expect_rc 2 "missing input"
expect_err "no such file" "missing input message"

echo "not an HDF5 file" > fake.h5
run "$BIN/edt-build" fake.h5 -o grains.h5
expect_rc 2 "non-HDF5 input"
expect_err "not an HDF5 file" "non-HDF5 message"
finish
