# simulate on YAML scenes: runs, bad scenes refused with the right exit code and message, and a
# run killed after a checkpoint and restarted reaches the same state as one never interrupted.
source "$(dirname "$0")/lib.sh"
scenes="$SRC/configs/scenes"

run "$BIN/simulate" -q "$scenes/sphere_on_wall.yaml" -o sphere.h5
expect_rc 0 "sphere on a wall"
[ -f sphere.h5 ] && pass "run file written" || fail "no run file"
check_contract "the run of a scene" sphere.h5

# A bad scene: unknown shape, missing grains.h5, grains overlapping beyond the band at t = 0.
run "$BIN/simulate" "$scenes/sphere_on_wall.yaml" --set 'scene.grains[0].shape=bal' -o bad.h5
expect_rc 1 "unknown shape"
expect_err "unknown shape 'bal'; did you mean 'ball'?" "unknown shape named, with a suggestion"
printf 'scene:\n  shapes: {sand: {type: grain, file: missing_grains.h5, id: 3}}\n  grains:\n    - {shape: sand, position: [0, 0, 1e-3]}\n' > missing.yaml
run "$BIN/simulate" missing.yaml -o bad.h5
expect_rc 2 "missing grains.h5"
expect_err "missing_grains.h5" "the missing file is named"
printf 'scene:\n  shapes: {ball: {type: sphere, radius: 0.425e-3}}\n  grains:\n    - {shape: ball, position: [0, 0, 1e-3]}\n    - {shape: ball, position: [0.2e-3, 0, 1e-3]}\n' > overlap.yaml
run "$BIN/simulate" overlap.yaml -o bad.h5
expect_rc 3 "grains overlapping at t = 0"
expect_err "placed overlapping at t = 0" "the overlap is explained"
[ ! -e bad.h5 ] && pass "nothing written for bad scenes" || fail "a bad scene left bad.h5"

# Time steps: beyond the stable limit is refused; forced, the self-checks stop the run.
run "$BIN/simulate" "$scenes/two_spheres_collision.yaml" --set simulate.time_step=1e-4 -o bad.h5
expect_rc 1 "time step beyond the stable limit"
expect_err "beyond the stable limit" "stable limit stated"
run "$BIN/simulate" "$scenes/two_spheres_collision.yaml" --set simulate.time_step=1e-4 --set simulate.force_time_step=true -o bad.h5
expect_rc 3 "forced unstable time step"
expect_err "Likely cause" "the likely cause is named"

# Restart: kill a run after it wrote a checkpoint, restart it, compare with an uninterrupted run.
# The run lasts ~2 s on one core, ten times the time to its first checkpoint (0.12 s of wall clock).
long=(--set simulate.end_time=0.5 --set simulate.checkpoint_interval=0.002)
run "$BIN/simulate" -q "$scenes/mixed_shapes.yaml" "${long[@]}" -o reference.h5
expect_rc 0 "uninterrupted run"
"$BIN/simulate" -q "$scenes/mixed_shapes.yaml" "${long[@]}" -o killed.h5 >out.txt 2>err.txt &
pid=$!
for i in $(seq 1 200); do [ -f killed.checkpoint.h5 ] && break; sleep 0.05; done
sleep 0.2
kill -9 $pid 2>/dev/null
wait $pid 2>/dev/null
if [ -f killed.checkpoint.h5 ] && [ ! -f killed.h5 ]; then
  pass "killed after a checkpoint, before the end"
  check_contract "the checkpoint" killed.checkpoint.h5
  run "$BIN/simulate" -q "$scenes/mixed_shapes.yaml" --set simulate.end_time=0.2 --restart killed.checkpoint.h5 -o other.h5
  expect_rc 2 "restart with other settings"
  expect_err "written with other settings" "other settings are refused"
  run "$BIN/simulate" -q "$scenes/mixed_shapes.yaml" "${long[@]}" --restart killed.checkpoint.h5 -o killed.h5
  expect_rc 0 "restart"
  for d in /particles/grains/position/value /particles/grains/orientation/value /particles/grains/velocity/value \
           /particles/grains/angular_velocity/value /observables/kinetic_energy_z/value /observables/contact_nodes/value; do
    if h5diff -q reference.h5 killed.h5 "$d" "$d"; then pass "restart reproduces $d bit for bit"
    else fail "restart differs in $d"; fi
  done
else
  fail "no checkpoint before the kill (or the run finished first)"
fi
finish
