# The frame series analyze writes (RUN.xdmf + RUN.paraview.h5) opens in ParaView's readers —
# VTK's vtkXdmfReader ("XDMF Reader") and, where present, the Xdmf3 reader (ParaView's default
# for .xdmf) — with every frame's time, the grains as points at the run's positions, and the
# velocity, speed and initial height of each. The expected values come from the run file itself
# (the test helper h5values). Needs ParaView's Python (Debian: paraview + python3-paraview); without
# it the test reports skip (exit 77, CTest's SKIP_RETURN_CODE for it); cli.analyze checks the series
# against its contract (check-files) without it.
source "$(dirname "$0")/lib.sh"
READER=$(xdmf_reader)
if [ -z "$READER" ]; then
  echo "skip: no XDMF reader (apt-get install paraview python3-paraview; see scripts/peer-packages.txt)"
  exit 77
fi

# Four spheres, two thrown sideways over two at rest: positions and speeds change every frame.
cat > balls.yaml <<'EOY'
scene:
  gravity: [0, 0, -9.81]
  material: {density: 2500, friction: 0.5, normal_stiffness: 2000, shear_stiffness: 800, global_damping: 20}
  shapes:
    ball: {type: sphere, radius: 0.425e-3, voxels_per_diameter: 12}
  grains:
    - {shape: ball, position: [0.5e-3, 0, 0.43e-3]}
    - {shape: ball, position: [1.4e-3, 0, 0.43e-3]}
    - {shape: ball, position: [0.5e-3, 0, 1.5e-3], velocity: [0.05, 0, 0]}
    - {shape: ball, position: [1.4e-3, 0, 1.5e-3], velocity: [0.1, 0.01, -0.02]}
  walls:
    - {point: [0, 0, 0], normal: [0, 0, 1]}
simulate: {end_time: 0.01, output_interval: 0.002}
EOY
run "$BIN/simulate" -q balls.yaml -o runs/balls.h5
expect_rc 0 "simulate four spheres for 0.01 s"
run "$BIN/analyze" -q runs/balls.h5 -o results
expect_rc 0 "analyze the run"
for f in results/balls.xdmf results/balls.paraview.h5; do [ -s $f ] && pass "wrote $f" || fail "no $f"; done
for d in position velocity; do "$H5VALUES" runs/balls.h5 /particles/grains/$d/value > $d.txt; done
"$H5VALUES" runs/balls.h5 /particles/grains/position/time > time.txt
cat > read.py <<'EOP'
import math, sys
from vtkmodules.vtkCommonExecutionModel import vtkStreamingDemandDrivenPipeline as S
def numbers(name): return [float(v) for v in open(name).read().replace(",", " ").split()]
times, pos, vel = numbers("time.txt"), numbers("position.txt"), numbers("velocity.txt")
frames, n = len(times), len(pos) // (3 * len(times))
assert frames >= 6 and n == 4, (frames, n)  # a frame every 2 ms from 0 to 10 ms (and the last step)
def check(reader, label):
    reader.SetFileName(sys.argv[1])
    reader.UpdateInformation()
    got = list(reader.GetOutputInformation(0).Get(S.TIME_STEPS()))
    assert got == times, (label, got, times)
    for f, t in enumerate(times):
        reader.UpdateTimeStep(t)
        d = reader.GetOutputDataObject(0)
        while d.IsA("vtkMultiBlockDataSet"): d = d.GetBlock(0)
        assert d.GetNumberOfPoints() == n and d.GetNumberOfCells() == n, (label, f, d.GetNumberOfPoints())
        pd = d.GetPointData()
        v, s, h = pd.GetArray("velocity"), pd.GetArray("speed"), pd.GetArray("initial_height")
        for i in range(n):
            b = 3 * (f * n + i)
            assert list(d.GetPoint(i)) == pos[b:b + 3], (label, f, i, d.GetPoint(i), pos[b:b + 3])
            assert list(v.GetTuple3(i)) == vel[b:b + 3], (label, f, i)
            assert abs(s.GetValue(i) - math.sqrt(sum(x * x for x in vel[b:b + 3]))) <= 1e-15, (label, f, i)
            assert h.GetValue(i) == pos[3 * i + 2], (label, i)
    print(f"{label} ok: {frames} frames, {n} grains, positions and velocities equal to the run's")
from vtkmodules.vtkIOXdmf2 import vtkXdmfReader
check(vtkXdmfReader(), "vtkXdmfReader")
try:
    from vtkmodules.vtkIOXdmf3 import vtkXdmf3Reader
except ImportError:
    vtkXdmf3Reader = None
if vtkXdmf3Reader is not None:
    check(vtkXdmf3Reader(), "vtkXdmf3Reader")
EOP
run $READER read.py "$PWD/results/balls.xdmf"
expect_rc 0 "ParaView's readers ($READER) read the series"
expect_out "vtkXdmfReader ok" "vtkXdmfReader sees every frame as in the run"
if grep -q "vtkXdmf3Reader ok" out.txt; then pass "the Xdmf3 reader too"; else echo "note: no Xdmf3 reader here"; fi
grep -q "ERR\|Skipping unrecognized" err.txt && fail "the readers complained" || pass "no reader errors"
finish
