# edt-build gives byte-identical grains.h5 on one thread and on two, on the shipped sample, and
# grids with identical values in grains.vdb (whose header carries a random file UUID).
source "$(dirname "$0")/lib.sh"
labels="$SRC/data_samples/sand_ct/truth.h5"
run "$BIN/edt-build" -q --threads 1 "$labels" -o one/grains.h5
expect_rc 0 "edt-build on one thread"
[ ! -s err.txt ] && pass "-q prints nothing" || fail "-q printed: $(head -3 err.txt)"
run "$BIN/edt-build" -q --threads 2 "$labels" -o two/grains.h5
expect_rc 0 "edt-build on two threads"
cmp -s one/grains.h5 two/grains.h5 && pass "grains.h5 is byte-identical on 1 and 2 threads" \
  || fail "grains.h5 differs between 1 and 2 threads"
# The .vdb files may differ only in the 16-byte UUID near the start of the header.
differing=$(cmp -l one/grains.vdb two/grains.vdb 2>/dev/null | awk '$1 > 64' | wc -l)
[ -s one/grains.vdb ] && [ "$(stat -c %s one/grains.vdb)" = "$(stat -c %s two/grains.vdb)" ] && [ "$differing" -eq 0 ] \
  && pass "grains.vdb identical but for its UUID" || fail "grains.vdb differs beyond its header ($differing bytes)"
finish
