# simulate runs a wet scene (grains in a fluid, CFD-iDEM: configs/scenes/settling_sphere.yaml, the
# paper's Fig. 7 sphere) from the command line: one run file with the grains and the fluid fields,
# an .xdmf beside it that an XDMF reader opens (when one is installed), and clear refusals.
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
if /usr/bin/python3 -c 'import h5py, numpy' 2>/dev/null; then
  /usr/bin/python3 - runs/wet.h5 >out.txt 2>err.txt <<'EOP'
import sys, math, h5py, numpy as np
f = h5py.File(sys.argv[1], "r")
assert f.attrs["schema"] == "idem/run"
p = f["parameters"]
assert p.attrs["condition"] == "wet", p.attrs["condition"]
e = f["fields/fluid/void_fraction/value"]
assert e.shape == (4, 128, 32, 32), e.shape
# The solid in the void fraction is the sphere's volume: the sub-cube quadrature is second order,
# ~1 % at 8 cells per diameter (test_solid_fraction), the level set's own volume within 0.5 %.
h = 0.01 / 32
solid = (1 - e[0]).sum() * h**3
want = math.pi / 6 * 2.5e-3**3
assert abs(solid / want - 1) < 0.02, solid / want
z = f["particles/grains/position/value"][:, 0, 2]
t = f["particles/grains/position/time"][:]
# Before it lands it falls, and slower than in vacuum (buoyancy and drag): z(0.08) above
# 11.25 mm − g t²/2 · (1 − ρ_f/ρ_s) = 10.2 mm.
i = int(np.argmin(abs(t - 0.08)))
assert z[i] < 11.25e-3 - 1e-3, z[i]
assert z[i] > 11.25e-3 - 0.5 * 9.81 * (1 - 1 / 1.5) * 0.08**2, z[i]
# It meets the floor (at about 0.1 m/s, near 0.14 s) and the contact holds it: the lowest centre
# is one radius up, within the contact's overlap (about 10 µm at rest; 30 µm allows the impact and
# the 0.5 ms frames). The rebound takes no energy from nowhere: it leaves slower than it arrived.
# (It leaves at 0.92 of the impact speed, where experiments at this impact Stokes number,
# ρ_s U d / (9 μ) ≈ 40, give 0.3-0.5 (Gondret et al. 2002): the lubrication film under the
# sphere is thinner than a fluid cell and the contact has no damping of its own; issue 7.)
i0 = int(np.argmax(z < 1.25e-3 + 3e-5))
assert i0 > 0 and abs(z.min() - 1.25e-3) < 3e-5, z.min()
w = f["particles/grains/velocity/value"][:, 0, 2]
assert w[i0:].max() < -w[:i0].min(), (w[i0:].max(), w[:i0].min())
u = f["fields/fluid/velocity/value"]
assert u.shape == (4, 128, 32, 32, 3)
assert np.abs(u[2]).max() > 0.01, "the falling sphere moves the fluid"
assert np.all(np.isfinite(u[...]))
print("wet run ok")
EOP
  RC=$?; expect_rc 0 "grains and fields as the physics says (h5py)"
  expect_out "wet run ok" "h5py checks ran"
else
  echo "skip: h5py not available for the content checks"
fi
if [ -f "$SRC/../shared/tools/check-h5" ] && /usr/bin/python3 -c 'import h5py' 2>/dev/null; then
  run /usr/bin/python3 "$SRC/../shared/tools/check-h5" runs/wet.h5
  expect_rc 0 "check-h5 accepts the wet run"
fi
READER=$(xdmf_reader)
if [ -n "$READER" ]; then
  cat > read.py <<'EOP'
import sys
from vtkmodules.vtkIOXdmf2 import vtkXdmfReader
from vtkmodules.vtkCommonExecutionModel import vtkStreamingDemandDrivenPipeline as S
r = vtkXdmfReader()
r.SetFileName(sys.argv[1])
r.UpdateInformation()
times = r.GetOutputInformation(0).Get(S.TIME_STEPS())
assert len(times) == 4, times
r.UpdateTimeStep(times[1])
d = r.GetOutputDataObject(0)
assert d.GetDimensions() == (32, 32, 128), d.GetDimensions()
e = d.GetPointData().GetArray("void_fraction")
assert e.GetRange()[0] == 0.0 and e.GetRange()[1] == 1.0, e.GetRange()
print("xdmf ok")
EOP
  run $READER read.py "$PWD/runs/wet.xdmf"
  expect_rc 0 "vtkXdmfReader ($READER) opens the wet fields"
  expect_out "xdmf ok" "reader sees the grid and the grain in the void fraction"
else
  echo "skip: no XDMF reader for the ParaView check"
fi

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
"$BIN/simulate" -q --threads 1 "$SRC/configs/scenes/sphere_on_wall.yaml" --set simulate.end_time=0.2 \
  --set simulate.checkpoint_interval=0.0005 -o ck/dry.h5 >/dev/null 2>&1 &
job=$!
for i in $(seq 1 200); do [ -f ck/dry.checkpoint.h5 ] && break; sleep 0.02; done
kill -INT $job 2>/dev/null; wait $job
if [ -f ck/dry.checkpoint.h5 ]; then
  run "$BIN/simulate" -q "$SCENE" "${long[@]}" --restart ck/dry.checkpoint.h5 -o ck/mixed.h5
  [ "$RC" -ne 0 ] && pass "a dry run's checkpoint refused for a wet run (exit $RC)" || fail "a dry checkpoint restarted a wet run"
else
  echo "skip: the dry run ended before its first checkpoint"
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
