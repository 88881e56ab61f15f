#!/bin/bash
# icofoam_cavity.sh N RE END_TIME DT WORKDIR: runs OpenFOAM's icoFoam on the lid-driven cavity
# (unit square, lid at y = 1 moving at 1 m/s along x, ν = 1/RE) on an N x N grid from t = 0 to
# END_TIME with the fixed step DT, from case files written here from scratch (the icoFoam
# cavity tutorial's schemes and PISO settings, GAMG for the pressure). Prints one line
#   wall_seconds steps
# and leaves WORKDIR/centreline_u.txt (y u) and centreline_v.txt (x v) from the last time.
# Debian's openfoam package: its bashrc is broken, so only WM_PROJECT_DIR is set.
set -euo pipefail
N=$1; RE=$2; END=$3; DT=$4; W=$5
export WM_PROJECT_DIR=${WM_PROJECT_DIR:-/usr/share/openfoam}
rm -rf "$W"; mkdir -p "$W"/{0,constant,system}; cd "$W"
NU=$(awk -v re="$RE" 'BEGIN{printf "%.17g", 1.0/re}')
head() { printf 'FoamFile { version 2.0; format ascii; class %s; object %s; }\n' "$1" "$2"; }
{ head dictionary blockMeshDict; cat <<EOD
convertToMeters 1;
vertices ((0 0 0) (1 0 0) (1 1 0) (0 1 0) (0 0 0.1) (1 0 0.1) (1 1 0.1) (0 1 0.1));
blocks (hex (0 1 2 3 4 5 6 7) ($N $N 1) simpleGrading (1 1 1));
edges ();
boundary
(
  movingWall { type wall; faces ((3 7 6 2)); }
  fixedWalls { type wall; faces ((0 4 7 3) (2 6 5 1) (1 5 4 0)); }
  frontAndBack { type empty; faces ((0 3 2 1) (4 5 6 7)); }
);
EOD
} > system/blockMeshDict
{ head dictionary controlDict; cat <<EOD
application icoFoam; startFrom startTime; startTime 0; stopAt endTime; endTime $END;
deltaT $DT; writeControl runTime; writeInterval $END; purgeWrite 0; writeFormat ascii;
writePrecision 12; writeCompression off; timeFormat general; timePrecision 12;
runTimeModifiable false;
EOD
} > system/controlDict
{ head dictionary fvSchemes; cat <<EOD
ddtSchemes { default Euler; }
gradSchemes { default Gauss linear; grad(p) Gauss linear; }
divSchemes { default none; div(phi,U) Gauss linear; }
laplacianSchemes { default Gauss linear orthogonal; }
interpolationSchemes { default linear; }
snGradSchemes { default orthogonal; }
EOD
} > system/fvSchemes
{ head dictionary fvSolution; cat <<EOD
solvers
{
  p { solver GAMG; smoother GaussSeidel; tolerance 1e-06; relTol 0.05; }
  pFinal { \$p; relTol 0; }
  U { solver smoothSolver; smoother symGaussSeidel; tolerance 1e-05; relTol 0; }
}
PISO { nCorrectors 2; nNonOrthogonalCorrectors 0; pRefCell 0; pRefValue 0; }
EOD
} > system/fvSolution
{ head dictionary transportProperties; echo "nu [0 2 -1 0 0 0 0] $NU;"; } > constant/transportProperties
{ head volVectorField U; cat <<EOD
dimensions [0 1 -1 0 0 0 0]; internalField uniform (0 0 0);
boundaryField
{
  movingWall { type fixedValue; value uniform (1 0 0); }
  fixedWalls { type noSlip; }
  frontAndBack { type empty; }
}
EOD
} > 0/U
{ head volScalarField p; cat <<EOD
dimensions [0 2 -2 0 0 0 0]; internalField uniform 0;
boundaryField
{
  movingWall { type zeroGradient; }
  fixedWalls { type zeroGradient; }
  frontAndBack { type empty; }
}
EOD
} > 0/p
blockMesh > log.blockMesh 2>&1
T0=$(date +%s.%N)
icoFoam > log.icoFoam 2>&1
T1=$(date +%s.%N)
STEPS=$(grep -c '^Time = ' log.icoFoam || true)
LAST=$(ls -d [0-9]* | sort -g | tail -1)
# Cell i + N j is centred at ((i + ½)/N, (j + ½)/N): the centrelines are the means of the two
# middle columns and rows, as for idem (bench/cfd_cavity_bench.cpp).
/usr/bin/python3 - "$LAST/U" "$N" <<'EOP'
import re, sys
text = open(sys.argv[1]).read()
n = int(sys.argv[2])
body = text[text.index("internalField"):]
count = int(re.search(r"List<vector>\s*(\d+)", body).group(1))
vals = re.findall(r"\(([-0-9.eE+]+) ([-0-9.eE+]+) ([-0-9.eE+]+)\)", body)[:count]
u = [[0.0] * n for _ in range(n)]; v = [[0.0] * n for _ in range(n)]
for idx, (a, b, _) in enumerate(vals):
    i, j = idx % n, idx // n
    u[j][i] = float(a); v[j][i] = float(b)
m = n // 2
with open("centreline_u.txt", "w") as f:
    for j in range(n):
        f.write(f"{(j + 0.5) / n:.17g} {0.5 * (u[j][m - 1] + u[j][m]):.17g}\n")
with open("centreline_v.txt", "w") as f:
    for i in range(n):
        f.write(f"{(i + 0.5) / n:.17g} {0.5 * (v[m - 1][i] + v[m][i]):.17g}\n")
EOP
echo "$(awk -v a="$T0" -v b="$T1" 'BEGIN{printf "%.3f", b-a}') $STEPS"
