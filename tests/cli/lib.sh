# Helpers for the CLI tests: each test script is run as  NAME.sh BIN_DIR SOURCE_DIR WORK_DIR.
set -u
BIN=$1
SRC=$2
WORK=$3
rm -rf "$WORK"
mkdir -p "$WORK"
cd "$WORK"
FAILED=0
TOOLS="segment edt-build assemble-column simulate analyze synth-ct sweep check-files"
# The test helper that prints a file's datasets and attributes (tests/helpers/h5values.cpp): the
# tests read HDF5 files through it, without Python. Built with the tools; its absence is a failure.
H5VALUES="$(dirname "$BIN")/test-bin/h5values"
if [ ! -x "$H5VALUES" ]; then echo "FAIL: the test helper $H5VALUES is not built"; exit 1; fi

# run CMD...: runs a tool, capturing stdout in out.txt, stderr in err.txt and the exit code in RC.
run() {
  "$@" >out.txt 2>err.txt
  RC=$?
}
fail() {
  echo "FAIL: $*"
  echo "  --- stdout:"; sed 's/^/  /' out.txt 2>/dev/null | head -20
  echo "  --- stderr:"; sed 's/^/  /' err.txt 2>/dev/null | head -20
  FAILED=1
}
pass() { echo "ok: $*"; }
# expect CODE WHAT: the last run exited with CODE.
expect_rc() {
  if [ "$RC" -eq "$1" ]; then pass "$2 (exit $RC)"; else fail "$2: exit $RC, expected $1"; fi
}
# expect_err TEXT WHAT: stderr of the last run contains TEXT (fixed string).
expect_err() {
  if grep -qF -- "$1" err.txt; then pass "$2"; else fail "$2: stderr lacks '$1'"; fi
}
expect_out() {
  if grep -qF -- "$1" out.txt; then pass "$2"; else fail "$2: stdout lacks '$1'"; fi
}
# check_contract WHAT FILE...: check-files accepts every FILE (docs/file-formats.md).
check_contract() {
  local what=$1
  shift
  run "$BIN/check-files" "$@"
  if [ "$RC" -eq 0 ] && [ "$(grep -c ': ok (' out.txt)" -eq $# ]; then pass "check-files accepts $what"
  else fail "check-files refuses $what (exit $RC)"; fi
}
# claims < FILE: records each line "ok TEXT" or "FAIL TEXT" (an awk verdict) as a check.
claims() {
  local verdict text n=0
  while read -r verdict text; do
    n=$((n + 1))
    if [ "$verdict" = ok ]; then pass "$text"; else fail "$text"; fi
  done
  [ "$n" -gt 0 ] || fail "no verdict came back"
}
finish() {
  if [ "$FAILED" -ne 0 ]; then echo "some checks failed"; exit 1; fi
  echo "all checks passed"
}
# xdmf_reader: prints a Python that has VTK's vtkXdmfReader (the reader behind ParaView's "XDMF
# Reader"): pvbatch, pvpython or Debian's python3; nothing when none has it.
xdmf_reader() {
  local c
  for c in pvbatch pvpython /usr/bin/python3; do
    if command -v $c >/dev/null && $c -c 'from vtkmodules.vtkIOXdmf2 import vtkXdmfReader' >/dev/null 2>&1; then
      echo $c; return
    fi
  done
}
