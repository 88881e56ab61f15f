# simulate runs a wet scene (grains in a fluid, CFD-iDEM: configs/scenes/settling_sphere.yaml, the
# paper's Fig. 7 sphere) from the command line: one run file with the grains and the fluid fields,
# meeting its contract, the sphere falling, landing and moving the fluid as the physics says, an
# .xdmf beside it that refers to the fields, checkpoints that restart to the same bits, and
# clear refusals.
source "$(dirname "$0")/lib.sh"
SCENE="$SRC/configs/scenes/settling_sphere.yaml"
# 0.15 s: the sphere falls about 3.6 d and lands on the floor near 0.11 s.
run "$BIN/simulate" "$SCENE" --threads 1 --set simulate.end_time=0.15 --set simulate.output_interval=5e-4 -o runs/wet.h5
expect_rc 0 "wet scene runs"
expect_err "CFD-iDEM: 1 grains" "run summary names the coupling"
expect_err "fluid 32 x 32 x 128 cells" "the fluid grid"
[ -f runs/wet.h5 ] && pass "run file written" || fail "no runs/wet.h5"
[ -f runs/wet.xdmf ] && pass "xdmf written beside it" || fail "no runs/wet.xdmf"
ls -a runs | grep -q '\.part-' && fail "a temporary was left" || pass "no temporary left"
# Fluid frames at 0, 0.05, 0.1, 0.15 s (coupling.fluid_output_interval 0.05).
[ "$(grep -c '<Time Value=' runs/wet.xdmf)" -eq 4 ] && pass "four fluid frames" || fail "fluid frame count"
# The run file meets its contract (and its .xdmf refers to the fields with their dimensions).
check_contract "the wet run and its .xdmf" runs/wet.h5
[ "$("$H5VALUES" --attr schema runs/wet.h5)" = idem/run ] && pass "schema idem/run" || fail "schema of runs/wet.h5"
[ "$("$H5VALUES" --attr condition runs/wet.h5 /parameters)" = wet ] && pass "/parameters says the run is wet" \
  || fail "/parameters condition"
[ "$("$H5VALUES" --shape runs/wet.h5 /fields/fluid/void_fraction/value)" = "4 128 32 32" ] \
  && pass "void fraction [4][128][32][32]" || fail "void fraction shape"
[ "$("$H5VALUES" --shape runs/wet.h5 /fields/fluid/velocity/value)" = "4 128 32 32 3" ] \
  && pass "fluid velocity [4][128][32][32][3]" || fail "fluid velocity shape"
# The solid in the void fraction is the sphere's volume: the sub-cube quadrature is second order,
# ~1 % at 8 cells per diameter (test_solid_fraction), the level set's own volume within 0.5 %.
claims < <("$H5VALUES" --at 0 runs/wet.h5 /fields/fluid/void_fraction/value | awk '
  { for (i = 1; i <= NF; i++) solid += 1 - $i; cells += NF }
  END { h = 0.01 / 32; r = solid * h^3 / (atan2(0, -1) / 6 * 2.5e-3^3)
        print (cells == 131072 && r > 0.98 && r < 1.02 ? "ok" : "FAIL"), "solid volume in the void fraction / the sphere'\''s:", r }')
# The sphere's path: time, position and velocity of each frame.
paste <("$H5VALUES" runs/wet.h5 /particles/grains/position/time) <("$H5VALUES" runs/wet.h5 /particles/grains/position/value) \
  <("$H5VALUES" runs/wet.h5 /particles/grains/velocity/value) > path.txt
# Before it lands it falls, and slower than without drag: z(0.08) below 10.25 mm and above
# 11.25 mm − g t²/2 · (1 − ρ_f/ρ_s) = 0.79 mm, the buoyant fall without drag.
# It meets the floor (at about 0.1 m/s, near 0.14 s) and the contact holds it: the lowest centre
# is one radius up, within the contact's overlap (about 10 µm at rest; 30 µm allows the impact and
# the 0.5 ms frames). The rebound takes no energy from nowhere: it leaves slower than it arrived.
# (It leaves at 0.92 of the impact speed, where experiments at this impact Stokes number,
# ρ_s U d / (9 μ) ≈ 40, give 0.3-0.5 (Gondret et al. 2002): the lubrication film under the
# sphere is thinner than a fluid cell and the contact has no damping of its own; issue 7.)
claims < <(awk '
  function abs(x) { return x < 0 ? -x : x }
  NF == 7 { n++; t[n] = $1; z[n] = $4; w[n] = $7
            if (n == 1 || abs($1 - 0.08) < abs(t[i] - 0.08)) i = n
            if (!i0 && $4 < 1.25e-3 + 3e-5) i0 = n
            if (n == 1 || $4 < zmin) zmin = $4 }
  END {
    print (n > 100 ? "ok" : "FAIL"), n, "frames of the sphere"
    fall = 11.25e-3 - 0.5 * 9.81 * (1 - 1 / 1.5) * 0.08^2
    print (n && z[i] < 11.25e-3 - 1e-3 && z[i] > fall ? "ok" : "FAIL"), "z(0.08 s) =", z[i], "m: fallen, and slower than without drag (above", fall, "m)"
    print (i0 > 1 && abs(zmin - 1.25e-3) < 3e-5 ? "ok" : "FAIL"), "it lands and rests one radius up: lowest centre", zmin, "m"
    for (k = 1; k < i0; k++) if (k == 1 || w[k] < wdown) wdown = w[k]
    for (k = i0; k <= n; k++) if (k == i0 || w[k] > wup) wup = w[k]
    arrived = -wdown
    print (i0 > 1 && wup < arrived ? "ok" : "FAIL"), "it leaves the floor slower (" wup " m/s) than it arrived (" arrived " m/s)" }' path.txt)
claims < <("$H5VALUES" --at 2 runs/wet.h5 /fields/fluid/velocity/value | awk '
  { for (i = 1; i <= NF; i++) { a = $i < 0 ? -$i : $i; if (a > m) m = a }; n += NF }
  END { print (n == 393216 && m > 0.01 ? "ok" : "FAIL"), "the falling sphere moves the fluid: max |u| at 0.1 s =", m, "m/s" }')
claims < <("$H5VALUES" runs/wet.h5 /fields/fluid/velocity/value | awk '/[Nn][Aa][Nn]|[Ii][Nn][Ff]/ { bad++ }
  END { print (NR == 4 * 131072 && !bad ? "ok" : "FAIL"), "every fluid velocity of the", NR, "cell-frames is finite" }')
# (The .xdmf opened in VTK's XDMF reader: tests/cli/fluid_xdmf.sh.)

# Checkpoints: a wet run interrupted after writing one (fluid, coupling memory, held loads and the
# fluid frames so far) and restarted ends with the grains, observables, fluid fields and parameters
# of the run never stopped, bit for bit; a dry run's checkpoint is refused for it.
long=(--threads 1 --set simulate.end_time=0.4 --set simulate.checkpoint_interval=0.002)
"$BIN/simulate" -q "$SCENE" "${long[@]}" -o ck/whole.h5 2>/dev/null
"$BIN/simulate" -q "$SCENE" "${long[@]}" -o ck/cut.h5 >out.txt 2>err.txt &
job=$!
for i in $(seq 1 400); do [ -f ck/cut.checkpoint.h5 ] && break; sleep 0.05; done
sleep 1
kill -INT $job 2>/dev/null; wait $job; RC=$?
if [ "$RC" -eq 130 ] && [ -f ck/cut.checkpoint.h5 ] && [ ! -f ck/cut.h5 ]; then
  pass "interrupted after a checkpoint (exit 130), before the end"
  check_contract "the wet run's checkpoint" ck/cut.checkpoint.h5
  run "$BIN/simulate" -q "$SCENE" "${long[@]}" --restart ck/cut.checkpoint.h5 -o ck/cut.h5
  expect_rc 0 "restart of the wet run"
  for d in /particles /observables /fields /parameters; do
    h5diff -q ck/whole.h5 ck/cut.h5 $d >/dev/null 2>&1 && pass "restart reproduces $d bit for bit" \
      || fail "restart differs in $d: $(h5diff ck/whole.h5 ck/cut.h5 $d 2>&1 | head -3)"
  done
  [ -f ck/cut.checkpoint.h5 ] && fail "checkpoint left after the run" || pass "checkpoint removed at the end"
else
  fail "no checkpoint before the interrupt (rc $RC) or the run finished first"
fi
# (A dry run far longer than the 0.03 s of wall clock to its first checkpoint, stopped there.)
"$BIN/simulate" -q --threads 1 "$SRC/configs/scenes/sphere_on_wall.yaml" --set simulate.end_time=20 \
  --set simulate.checkpoint_interval=0.0005 -o ck/dry.h5 >/dev/null 2>&1 &
job=$!
for i in $(seq 1 500); do [ -f ck/dry.checkpoint.h5 ] && break; sleep 0.02; done
kill -INT $job 2>/dev/null; wait $job
if [ -f ck/dry.checkpoint.h5 ]; then
  run "$BIN/simulate" -q "$SCENE" "${long[@]}" --restart ck/dry.checkpoint.h5 -o ck/mixed.h5
  [ "$RC" -ne 0 ] && pass "a dry run's checkpoint refused for a wet run (exit $RC)" || fail "a dry checkpoint restarted a wet run"
else
  fail "the dry run wrote no checkpoint within 10 s"
fi

# Refusals: exit 1 (configuration) or 3 (numerical), nothing written.
grep -v 'box: {min' "$SCENE" > nobox.yaml
run "$BIN/simulate" nobox.yaml -o runs/bad.h5
expect_rc 1 "a scene needs its fluid box"
expect_err "scene.fluid.box: required for a scene" "names the key"
run "$BIN/simulate" "$SCENE" --set scene.material.density=400 -o runs/bad.h5
expect_rc 3 "a grain too light for the explicit coupling"
expect_err "density ratio" "names the density ratio"
run "$BIN/simulate" "$SCENE" --set coupling.imposition=trheshold -o runs/bad.h5
expect_rc 1 "a misspelt imposition"
expect_err "did you mean 'threshold'?" "suggests the name"
[ ! -e runs/bad.h5 ] && pass "nothing written on refusal" || fail "bad.h5 written"
finish
