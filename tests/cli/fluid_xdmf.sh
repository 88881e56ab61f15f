# The .xdmf of a fluid run opens in a real XDMF reader (VTK's vtkXdmfReader, the reader behind
# ParaView's "XDMF Reader"): time steps, grid, origin and spacing, the three fields, and values
# equal to those in the .h5, for a fluid-only run and a wet one. Needs ParaView's Python (Debian:
# paraview + python3-paraview) or a VTK Python with the XDMF module; without one the test reports
# skip (exit 77, CTest's SKIP_RETURN_CODE for it). Without a reader, cli.fluid_cavity and
# cli.simulate_wet still check every .xdmf against its run file (check-files).
source "$(dirname "$0")/lib.sh"
READER=$(xdmf_reader)
if [ -z "$READER" ]; then
  echo "skip: no XDMF reader (apt-get install paraview python3-paraview; see scripts/peer-packages.txt)"
  exit 77
fi
# A 3D box with unequal cell counts and spacings along x, y, z, so a swapped axis shows.
cat > box.yaml <<'EOY'
scene:
  fluid:
    density: 1.0
    kinematic_viscosity: 0.01
    box: {min: [0.1, 0.2, 0.3], max: [1.1, 0.8, 0.7]}
    cells: [10, 6, 8]
    boundaries: {x-: {type: wall, velocity: [1, 0, 0]}, x+: outlet, y-: periodic, y+: periodic,
                 z-: wall, z+: slip}
simulate: {end_time: 0.2, output_interval: 0.1}
EOY
run "$BIN/simulate" box.yaml -o run.h5
expect_rc 0 "small 3D run"
# The last frame's fields as the run file holds them (the test helper h5values; no h5py needed).
"$H5VALUES" --at 2 run.h5 /fields/fluid/velocity/value > velocity.txt
"$H5VALUES" --at 2 run.h5 /fields/fluid/pressure/value > pressure.txt
cat > read.py <<'EOP'
import sys
from vtkmodules.vtkIOXdmf2 import vtkXdmfReader
from vtkmodules.vtkCommonExecutionModel import vtkStreamingDemandDrivenPipeline as S
def numbers(name): return [float(x) for x in open(name).read().split()]
hv, hp = numbers("velocity.txt"), numbers("pressure.txt")  # [z][y][x][3] and [z][y][x], x fastest
assert len(hv) == 3 * 480 and len(hp) == 480, (len(hv), len(hp))
r = vtkXdmfReader()
r.SetFileName(sys.argv[1])
r.UpdateInformation()
times = r.GetOutputInformation(0).Get(S.TIME_STEPS())
assert list(times) == [0.0, 0.1, 0.2], times
r.UpdateTimeStep(times[-1])
d = r.GetOutputDataObject(0)
assert d.GetDimensions() == (10, 6, 8), d.GetDimensions()
for got, want in zip(d.GetOrigin(), (0.15, 0.25, 0.325)): assert abs(got - want) < 1e-12, d.GetOrigin()
for got, want in zip(d.GetSpacing(), (0.1, 0.1, 0.05)): assert abs(got - want) < 1e-12, d.GetSpacing()
pd = d.GetPointData()
v, p, e = pd.GetArray("velocity"), pd.GetArray("pressure"), pd.GetArray("void_fraction")
assert v.GetNumberOfComponents() == 3 and v.GetNumberOfTuples() == 480
worst = 0.0
for k in range(8):
    for j in range(6):
        for i in range(10):
            pid = i + 10 * (j + 6 * k)
            worst = max(worst, max(abs(a - b) for a, b in zip(v.GetTuple3(pid), hv[3 * pid:3 * pid + 3])), abs(p.GetValue(pid) - hp[pid]))
            assert e.GetValue(pid) == 1.0
assert worst == 0.0, worst
print("xdmf ok: 3 frames, 10 x 6 x 8 points, origin and spacing right, fields equal to the h5")
EOP
run $READER read.py "$PWD/run.xdmf"
expect_rc 0 "vtkXdmfReader ($READER) reads the .xdmf"
expect_out "xdmf ok" "reader sees the right grid and values"

# A wet run's .xdmf (configs/scenes/settling_sphere.yaml, 0.05 s: frames at 0 and 0.05 s): the
# grid of the fluid and the grain in its void fraction.
run "$BIN/simulate" -q "$SRC/configs/scenes/settling_sphere.yaml" --threads 1 --set simulate.end_time=0.05 -o wet.h5
expect_rc 0 "a short wet run"
cat > read_wet.py <<'EOP'
import sys
from vtkmodules.vtkIOXdmf2 import vtkXdmfReader
from vtkmodules.vtkCommonExecutionModel import vtkStreamingDemandDrivenPipeline as S
r = vtkXdmfReader()
r.SetFileName(sys.argv[1])
r.UpdateInformation()
times = r.GetOutputInformation(0).Get(S.TIME_STEPS())
assert len(times) == 2, times
r.UpdateTimeStep(times[1])
d = r.GetOutputDataObject(0)
assert d.GetDimensions() == (32, 32, 128), d.GetDimensions()
e = d.GetPointData().GetArray("void_fraction")
assert e.GetRange()[0] == 0.0 and e.GetRange()[1] == 1.0, e.GetRange()
print("xdmf ok")
EOP
run $READER read_wet.py "$PWD/wet.xdmf"
expect_rc 0 "vtkXdmfReader ($READER) opens the wet fields"
expect_out "xdmf ok" "reader sees the grid and the grain in the void fraction"
finish
