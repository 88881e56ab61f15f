# How the regression scenes are run and compared: the one definition, sourced by regression.sh
# (the CTest tests) and by scripts/regression-update.sh (which regenerates the references).
REGRESSION_SCENES="dry wet fluid"

# regression_run BIN_DIR SOURCE_DIR SCENE OUT.h5: runs tests/regression/SCENE.yaml with
# BIN_DIR/simulate on one thread into OUT.h5 (OUT.xdmf beside it for a wet or fluid run), its messages in
# OUT.log. Returns simulate's exit status.
regression_run() {
  "$1/simulate" -q --threads 1 "$2/tests/regression/$3.yaml" -o "$4" 2>"${4%.h5}.log"
}

# regression_compare_run BIN_DIR SOURCE_DIR SCENE RUN.h5 REFERENCE.h5 [OPTION...]:
# BIN_DIR/regression_compare with the OPTIONs and the scene's tolerance file
# tests/regression/SCENE.tolerances when there is one (else bit for bit). Returns its exit status
# (0 equal, 1 different, 2 unreadable).
regression_compare_run() {
  local bin=$1 tolerances="$2/tests/regression/$3.tolerances" run=$4 ref=$5
  shift 5
  if [ -f "$tolerances" ]; then
    "$bin/regression_compare" "$@" --tolerances "$tolerances" "$run" "$ref"
  else
    "$bin/regression_compare" "$@" "$run" "$ref"
  fi
}
