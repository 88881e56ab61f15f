# One regression test: runs tests/regression/SCENE.yaml with BIN_DIR/simulate into
# WORK_DIR/SCENE.h5 and compares it with tests/regression/reference/SCENE.h5 (README.md).
# Usage: regression.sh BIN_DIR SOURCE_DIR WORK_DIR SCENE   (absolute paths, as CTest passes them)
set -u
BIN=$1
SRC=$2
WORK=$3
SCENE=$4
source "$SRC/tests/regression/common.sh"
rm -rf "$WORK"
mkdir -p "$WORK"
cd "$WORK"
REF="$SRC/tests/regression/reference/$SCENE.h5"
[ -f "$REF" ] || { echo "FAIL: no reference $REF (scripts/regression-update.sh makes it)"; exit 1; }
regression_run "$BIN" "$SRC" "$SCENE" "$WORK/$SCENE.h5"
rc=$?
if [ "$rc" -ne 0 ]; then
  echo "FAIL: simulate exited with $rc on $SCENE.yaml:"
  sed 's/^/  /' "$WORK/$SCENE.log"
  exit 1
fi
regression_compare_run "$BIN" "$SRC" "$SCENE" "$WORK/$SCENE.h5" "$REF"
