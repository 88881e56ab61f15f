#!/usr/bin/env bash
# Regenerates the regression references tests/regression/reference/SCENE.h5 with BIN_DIR/simulate,
# on purpose: only after a change that is meant to change results (tests/regression/README.md says
# when that is legitimate). Every scene is run first; if one fails, nothing is replaced. Then each
# run is compared with its old reference (regression_compare, the comparison of the CTest test,
# printed in full, with --no-extra) and replaces it where it differs or has results the reference
# lacks; a reference the run matches is kept, so that its bytes (and the git history) do not
# change for nothing. --force replaces them all.
# Usage: scripts/regression-update.sh [--force] BIN_DIR [SCENE...]   (scenes: dry wet fluid; default all)
set -euo pipefail
force=0
if [ "${1:-}" = "--force" ]; then
  force=1
  shift
fi
if [ $# -lt 1 ] || [ ! -x "$1/simulate" ] || [ ! -x "$1/regression_compare" ]; then
  echo "usage: $0 [--force] BIN_DIR [SCENE...]  (BIN_DIR holds simulate and regression_compare, e.g. build/bin)" >&2
  exit 1
fi
BIN=$(cd "$1" && pwd)
shift
SRC=$(cd "$(dirname "$0")/.." && pwd)
source "$SRC/tests/regression/common.sh"
scenes=("$@")
[ ${#scenes[@]} -eq 0 ] && read -r -a scenes <<<"$REGRESSION_SCENES"
for s in "${scenes[@]}"; do
  [ -f "$SRC/tests/regression/$s.yaml" ] || { echo "no scene tests/regression/$s.yaml" >&2; exit 1; }
done
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
REFS="$SRC/tests/regression/reference"
mkdir -p "$REFS"

for s in "${scenes[@]}"; do
  echo "== running $s with $BIN/simulate"
  start=$SECONDS
  if ! regression_run "$BIN" "$SRC" "$s" "$tmp/$s.h5"; then
    echo "simulate failed on $s.yaml; no reference replaced:" >&2
    cat "$tmp/$s.log" >&2
    exit 1
  fi
  echo "   $((SECONDS - start)) s, $(stat -c %s "$tmp/$s.h5") bytes"
done

for s in "${scenes[@]}"; do
  ref="$REFS/$s.h5"
  if [ ! -f "$ref" ]; then
    echo "== $s: no reference yet"
    cp "$tmp/$s.h5" "$ref"
    echo "   wrote $ref"
    continue
  fi
  echo "== $s: the new run against the old reference"
  rc=0
  regression_compare_run "$BIN" "$SRC" "$s" "$tmp/$s.h5" "$ref" --no-extra || rc=$?
  if [ "$rc" -eq 0 ] && [ "$force" -eq 0 ]; then
    echo "   matches: $ref kept"
  else
    cp "$tmp/$s.h5" "$ref"
    echo "   replaced $ref"
  fi
done
