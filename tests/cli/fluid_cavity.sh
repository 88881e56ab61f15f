# simulate runs a fluid-only scene (configs/scenes/cavity_re100.yaml) from the command line,
# writes its fields and an .xdmf (meeting the contract of a run file), and refuses bad scenes with
# the right exit codes.
source "$(dirname "$0")/lib.sh"
SCENE="$SRC/configs/scenes/cavity_re100.yaml"
SHORT=(--set simulate.end_time=0.5 --set simulate.output_interval=0.25
       --set "scene.fluid.cells=[32,1,32]" --set "scene.fluid.box.max=[1,0.03125,1]")

run "$BIN/simulate" "$SCENE" "${SHORT[@]}" -o runs/cavity.h5
expect_rc 0 "cavity scene runs"
expect_err "fluid: 32 x 1 x 32 cells" "run summary on stderr"
[ -f runs/cavity.h5 ] && pass "run file written" || fail "no runs/cavity.h5"
[ -f runs/cavity.xdmf ] && pass "xdmf written beside it" || fail "no runs/cavity.xdmf"
ls -a runs | grep -q '\.part-' && fail "a temporary was left" || pass "no temporary left"
grep -q 'CollectionType="Temporal"' runs/cavity.xdmf && pass "xdmf is a temporal collection" || fail "xdmf content"
[ "$(grep -c '<Time Value=' runs/cavity.xdmf)" -eq 3 ] && pass "three frames (0, 0.25, 0.5 s)" || fail "frame count"
# The run file meets the contract of a fluid-only run (its .xdmf included), and holds the
# fields with their shapes, times and spacing; the lid drags the fluid.
check_contract "the fluid-only run and its .xdmf" runs/cavity.h5
H=runs/cavity.h5
[ "$("$H5VALUES" --shape $H /fields/fluid/velocity/value)" = "3 32 1 32 3" ] && pass "velocity [3][32][1][32][3]" \
  || fail "velocity shape $("$H5VALUES" --shape $H /fields/fluid/velocity/value)"
for f in pressure void_fraction; do
  [ "$("$H5VALUES" --shape $H /fields/fluid/$f/value)" = "3 32 1 32" ] && pass "$f [3][32][1][32]" || fail "$f shape"
done
[ "$("$H5VALUES" $H /fields/fluid/velocity/time | paste -sd ' ')" = "0 0.25 0.5" ] && pass "frames at 0, 0.25, 0.5 s" \
  || fail "frame times $("$H5VALUES" $H /fields/fluid/velocity/time | paste -sd ' ')"
claims < <("$H5VALUES" --attr spacing $H /fields/fluid/velocity | awk 'NR == 1 { d = $1 - 1 / 32 }
  END { print (NR == 3 && d < 1e-15 && d > -1e-15 ? "ok" : "FAIL"), "spacing attribute: 3 values, x spacing 1/32 m" }')
[ "$("$H5VALUES" --attr schema $H)" = idem/run ] && pass "schema idem/run" || fail "schema"
"$H5VALUES" --attr config $H | grep -q 'scene:' && pass "the resolved scene recorded in 'config'" || fail "config attribute"
claims < <("$H5VALUES" --at 2,31,0,16 $H /fields/fluid/velocity/value | awk '{ u = $1 }
  END { print (NR == 1 && u > 0.3 ? "ok" : "FAIL"), "the lid drags the fluid: u below the lid at 0.5 s =", u, "m/s" }')

run "$BIN/simulate" "$SCENE" --print-config
expect_rc 0 "print-config with a fluid"
expect_out "kinematic_viscosity: 0.01" "fluid settings resolved"
expect_out "diffusion_number: 0.5" "fluid defaults listed"

# Numerical failure: a fixed step far above the stable one stops with exit 3 and the cause.
run "$BIN/simulate" "$SCENE" "${SHORT[@]}" --set simulate.time_step=0.5 -o bad.h5
expect_rc 3 "huge fixed time step"
expect_err "Courant number" "message names the Courant number"
expect_err "Likely cause" "message names the likely cause"
[ ! -e bad.h5 ] && pass "nothing written on failure" || fail "bad.h5 written"

# Inconsistent boundaries: exit 1 with the reason.
run "$BIN/simulate" "$SCENE" --set scene.fluid.boundaries.y+=wall -o bad.h5
expect_rc 1 "periodic face opposite a wall"
expect_err "y- is periodic but y+ is wall; a periodic axis needs both of its faces periodic" "periodic mismatch reason"
run "$BIN/simulate" "$SCENE" --set "scene.fluid.boundaries.x-={type: wall, velocity: [1, 0, 0]}" -o bad.h5
expect_rc 1 "closed box with a net inflow"
expect_err "the box is closed (no outlet)" "net inflow reason"
run "$BIN/simulate" "$SCENE" --set scene.fluid.boundaries.x+=outlt -o bad.h5
expect_rc 1 "unknown boundary type"
expect_err "did you mean 'outlet'?" "boundary type suggestion"

# (Grains in a fluid: tests/cli/simulate_wet.sh.) A scene with neither is refused.
printf 'scene:\n  gravity: [0, 0, -9.81]\nsimulate:\n  end_time: 0.1\n' > dry.yaml
run "$BIN/simulate" dry.yaml -o bad.h5
expect_rc 1 "a scene with neither grains nor a fluid"
expect_err "nothing to simulate" "an empty scene is refused"
finish
