# simulate acts on every setting it accepts, or refuses it with the reason: a coupling setting on a
# dry run and a DEM setting on a fluid run are refused (naming the key and where it was given);
# on an assembly run the scene.material keys given override the assembly's material, act on the
# run, and are recorded in the run file, and so are the walls' friction and release time set by
# name (scene.wall_friction, scene.wall_release_time); the run file's configuration holds only the sections
# that acted; an output beyond simulate.max_output_size is refused before the run starts.
source "$(dirname "$0")/lib.sh"
scenes="$SRC/configs/scenes"

# Refusals.
run "$BIN/simulate" "$scenes/sphere_on_wall.yaml" --set coupling.threshold=0.3 -o bad.h5
expect_rc 1 "a coupling setting on a dry run"
expect_err "coupling.threshold (--set coupling.threshold=0.3)" "the key and its origin are named"
expect_err "has no fluid, so it would not act" "the reason is given"
printf 'coupling:\n  cells_per_diameter: 8\n' > wet_extra.yaml
run "$BIN/simulate" "$scenes/sphere_on_wall.yaml" -c wet_extra.yaml -o bad.h5
expect_rc 1 "a coupling section in a config file on a dry run"
expect_err "coupling.cells_per_diameter (wet_extra.yaml, line 2" "the file and line are named"
run "$BIN/simulate" "$scenes/cavity_re100.yaml" --set simulate.safety=0.5 -o bad.h5
expect_rc 1 "a DEM setting on a fluid run"
expect_err "a DEM setting" "the DEM setting is named as such"
run "$BIN/simulate" "$scenes/cavity_re100.yaml" --set scene.material.friction=0.3 -o bad.h5
expect_rc 1 "a grain material on a fluid run"
run "$BIN/simulate" "$scenes/sphere_on_wall.yaml" --set simulate.max_output_size=1e-9 -o bad.h5
expect_rc 1 "an output beyond simulate.max_output_size"
expect_err "simulate.max_output_size: the run file would be about" "the estimate is given"
[ ! -e bad.h5 ] && pass "nothing written for refused runs" || fail "a refused run left bad.h5"

# A dry run's file records the settings that acted: no coupling section.
run "$BIN/simulate" -q "$scenes/sphere_on_wall.yaml" --set simulate.end_time=0.01 -o dry.h5
expect_rc 0 "a dry scene"
h5dump -a /config dry.h5 > config.txt 2>&1
if grep -q "simulate:" config.txt && ! grep -q "coupling:" config.txt; then pass "the dry run's configuration has no coupling"
else fail "the dry run's configuration: $(grep -c coupling config.txt) coupling lines"; fi

# An assembly run with a material override: it acts and is recorded.
run "$BIN/edt-build" -q "$SRC/data_samples/sand_ct/truth.h5" -o grains.h5
expect_rc 0 "edt-build on the sample's truth labels"
run "$BIN/assemble-column" -q grains.h5 --set 'assemble.morphologies=[20]' --set assemble.layers=4 -o asm
expect_rc 0 "a 4-layer M20 column"
short=(--set simulate.end_time=0.02 --set simulate.output_interval=0.01)
run "$BIN/simulate" -q asm/M20.h5 "${short[@]}" -o plain.h5
expect_rc 0 "the assembly as it is"
run "$BIN/simulate" asm/M20.h5 "${short[@]}" --set scene.material.global_damping=0 -o override.h5
expect_rc 0 "the assembly with global_damping 0"
expect_err "override: scene.material.global_damping: 0 (assembly: " "the override is logged with the assembly's value"
if h5dump -a /parameters/global_damping override.h5 | grep -q "(0): 0$"; then pass "/parameters/global_damping is the override"
else fail "/parameters/global_damping: $(h5dump -a /parameters/global_damping override.h5 | grep '(0)')"; fi
if h5dump -d /parameters/overrides override.h5 | grep -qF 'scene.material.global_damping: 0 (assembly: '; then
  pass "/parameters/overrides records it"
else fail "/parameters/overrides lacks the override"; fi
if h5diff -q plain.h5 override.h5 /particles/grains/velocity/value /particles/grains/velocity/value; then
  fail "the override did not change the grains' motion"
else pass "the override changes the grains' motion"; fi
# The assembly's walls by name: smooth side walls and a gate that opens at 0.01 s.
run "$BIN/simulate" asm/M20.h5 "${short[@]}" --set 'scene.wall_friction.side_*=0' \
  --set scene.wall_release_time.gate=0.01 -o walls.h5
expect_rc 0 "the assembly's walls set by name"
expect_err "override: scene.wall_friction.side_*: 0 on side_y0, side_y1 (was 0.25, 0.25)" "the side walls' friction is logged"
expect_err "override: scene.wall_release_time.gate: 0.01 on gate (was 0)" "the gate's release is logged"
if h5dump -d /parameters/wall_friction walls.h5 | grep -q "(0): 0.25, 0.25, 0, 0, 0.25"; then
  pass "/parameters/wall_friction holds the friction that acted on each wall"
else fail "/parameters/wall_friction: $(h5dump -d /parameters/wall_friction walls.h5 | grep '(0)')"; fi
if h5dump -d /parameters/wall_release_time walls.h5 | grep -q "(0): -1, -1, -1, -1, 0.01"; then pass "the gate opens at 0.01 s"
else fail "/parameters/wall_release_time: $(h5dump -d /parameters/wall_release_time walls.h5 | grep '(0)')"; fi
if h5diff -q plain.h5 walls.h5 /particles/grains/velocity/value /particles/grains/velocity/value; then
  fail "the gate's later opening did not change the grains' motion"
else pass "the gate's later opening changes the grains' motion"; fi
run "$BIN/simulate" asm/M20.h5 "${short[@]}" --set scene.wall_friction.sides=0 -o bad.h5
expect_rc 1 "a wall name the assembly does not have"
expect_err "scene.wall_friction.sides: matches no wall (walls: floor, back, side_y0, side_y1, gate)" "the walls are listed"
run "$BIN/simulate" asm/M20.h5 "${short[@]}" --set 'scene.grains=[]' -o bad.h5
expect_rc 1 "scene.grains on an assembly run"
expect_err "brings its own grains" "an assembly's own grains are the reason"
# The traction law on an assembly: its node areas, the stiffness per area from its k_n at d/10.
run "$BIN/simulate" asm/M20.h5 "${short[@]}" --set scene.material.contact_law=traction -o traction.h5
expect_rc 0 "the traction law on an assembly run"
expect_err "override: scene.material.contact_law: traction (assembly: per_node)" "the law's override is logged"
expect_err "per unit node area (from k_n at the default node spacing)" "the automatic stiffness per area is logged"
if h5dump -a /parameters/contact_law traction.h5 | grep -q '"traction"'; then pass "/parameters/contact_law is traction"
else fail "/parameters/contact_law: $(h5dump -a /parameters/contact_law traction.h5 | grep '(0)')"; fi
run "$BIN/simulate" asm/M20.h5 "${short[@]}" --set scene.material.normal_stiffness_per_area=1e9 -o bad.h5
expect_rc 1 "a stiffness per area without the traction law"
finish
