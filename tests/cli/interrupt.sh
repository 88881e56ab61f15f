# An interrupted or killed run never leaves an output under its final name.
source "$(dirname "$0")/lib.sh"
big="--set synth_ct.size=[320,320,320] --set synth_ct.grain_count=3000"

# SIGINT (Ctrl-C) or SIGTERM: the tool stops cleanly, exits 130 and removes its temporary.
for sig in INT TERM; do
  "$BIN/synth-ct" $big -o "ct_$sig" >out.txt 2>err.txt &
  pid=$!
  sleep 1.5
  kill -s $sig $pid
  wait $pid
  RC=$?
  expect_rc 130 "SIG$sig"
  expect_err "interrupted" "SIG$sig message"
  [ ! -e "ct_$sig" ] && pass "SIG$sig: no final output" || fail "SIG$sig left ct_$sig"
  left=$(ls -A | grep -c "\.part-" || true)
  [ "$left" -eq 0 ] && pass "SIG$sig: temporary removed" || fail "SIG$sig left $left temporaries"
done

# SIGKILL cannot be caught: only a hidden temporary may remain, never the final name.
"$BIN/synth-ct" $big -o ct_KILL >out.txt 2>err.txt &
pid=$!
sleep 1.5
kill -s KILL $pid
wait $pid 2>/dev/null
[ ! -e ct_KILL ] && pass "SIGKILL: no final output" || fail "SIGKILL left ct_KILL"

# A run that completes does write its output.
run "$BIN/synth-ct" -q --set synth_ct.size=[32,32,32] --set synth_ct.grain_count=4 -o ct_done
expect_rc 0 "complete run"
[ -f ct_done/truth.h5 ] && [ -f ct_done/slices/slice_0031.tif ] && pass "complete output present" || fail "output missing"
finish
