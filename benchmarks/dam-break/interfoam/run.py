#!/usr/bin/env python3
"""The Martin & Moyce dam break of prm/dam-break.prm with OpenFOAM's interFoam (the peer of
issue 4; Debian package `openfoam`, never a dependency of vofdem).

The same 2D case: a column a x 2a (a = 0.05715 m) against the left wall of a 10a x 4a tank,
water rho 1000, nu 1e-6, air rho 1, nu 1.48e-5, g = 9.81, no surface tension; walls
`noSlip` (the finite-volume wall shear mu u_P / (h/2) of the first cell), the atmosphere
(total pressure 0, inletOutlet phase fraction) at the top; MULES with cAlpha = 1, PIMPLE
(3 pressure correctors), Co = alphaCo = 0.5. One core (serial interFoam).

Writes <out>/statistics.csv with the columns analyze.py reads (time, wall_time, cells,
front_position, water_volume, water_volume_error, alpha_min, alpha_max): the front is the
last alpha = 0.5 crossing along the bottom cell row (cell centres, linear between them),
sampled every 0.0025 s.

usage: run.py --cells-per-a N --out DIR     (N = 8, 16, 32: cells of a/N)
"""
import argparse
import csv
import os
import re
import shutil
import subprocess
import time

A = 0.05715
LX, LY, DEPTH = 10 * A, 4 * A, 0.01
HEADER = "FoamFile\n{\n    version 2.0;\n    format ascii;\n    class %s;\n    object %s;\n}\n"


def write(path, cls, obj, body):
    os.makedirs(os.path.dirname(path), exist_ok=True)
    with open(path, "w") as f:
        f.write(HEADER % (cls, obj) + body)


def make_case(case, n):
    nx, ny = 10 * n, 4 * n
    h = A / n
    write(case + "/system/blockMeshDict", "dictionary", "blockMeshDict", """
scale 1;
vertices ((0 0 0) (%(lx)g 0 0) (%(lx)g %(ly)g 0) (0 %(ly)g 0)
          (0 0 %(d)g) (%(lx)g 0 %(d)g) (%(lx)g %(ly)g %(d)g) (0 %(ly)g %(d)g));
blocks (hex (0 1 2 3 4 5 6 7) (%(nx)d %(ny)d 1) simpleGrading (1 1 1));
edges ();
boundary
(
    walls { type wall; faces ((0 4 7 3) (1 2 6 5) (0 1 5 4)); }
    atmosphere { type patch; faces ((3 7 6 2)); }
    frontAndBack { type empty; faces ((0 3 2 1) (4 5 6 7)); }
);
""" % dict(lx=LX, ly=LY, d=DEPTH, nx=nx, ny=ny))
    write(case + "/system/controlDict", "dictionary", "controlDict", """
application interFoam;
startFrom startTime;
startTime 0;
stopAt endTime;
endTime 0.2;
deltaT 1e-5;
writeControl adjustable;
writeInterval 0.2;
purgeWrite 0;
writeFormat ascii;
writePrecision 8;
writeCompression off;
timeFormat general;
timePrecision 8;
runTimeModifiable no;
adjustTimeStep yes;
maxCo 0.5;
maxAlphaCo 0.5;
maxDeltaT 1;
functions
{
    bottom
    {
        type sets;
        libs ("libsampling.so");
        writeControl adjustableRunTime;
        writeInterval 0.0025;
        interpolationScheme cell;
        setFormat raw;
        fields (alpha.water);
        sets
        (
            row { type uniform; axis x; start (%(x0)g %(y0)g %(z)g); end (%(x1)g %(y0)g %(z)g); nPoints %(nx)d; }
        );
    }
    volume
    {
        type volFieldValue;
        libs ("libfieldFunctionObjects.so");
        writeControl timeStep;
        writeInterval 1;
        writeFields false;
        regionType all;
        operation volIntegrate;
        fields (alpha.water);
    }
    bounds
    {
        type fieldMinMax;
        libs ("libfieldFunctionObjects.so");
        writeControl timeStep;
        writeInterval 1;
        mode magnitude;
        fields (alpha.water);
    }
}
""" % dict(x0=h / 2, x1=LX - h / 2, y0=h / 2, z=DEPTH / 2, nx=nx))
    write(case + "/system/setFieldsDict", "dictionary", "setFieldsDict", """
defaultFieldValues (volScalarFieldValue alpha.water 0);
regions
(
    boxToCell { box (0 0 -1) (%g %g 1); fieldValues (volScalarFieldValue alpha.water 1); }
);
""" % (A, 2 * A))
    write(case + "/system/fvSchemes", "dictionary", "fvSchemes", """
ddtSchemes { default Euler; }
gradSchemes { default Gauss linear; }
divSchemes
{
    div(rhoPhi,U) Gauss linearUpwind grad(U);
    div(phi,alpha) Gauss vanLeer;
    div(phirb,alpha) Gauss linear;
    div(((rho*nuEff)*dev2(T(grad(U))))) Gauss linear;
}
laplacianSchemes { default Gauss linear corrected; }
interpolationSchemes { default linear; }
snGradSchemes { default corrected; }
""")
    write(case + "/system/fvSolution", "dictionary", "fvSolution", """
solvers
{
    "alpha.water.*"
    {
        nAlphaCorr 2; nAlphaSubCycles 1; cAlpha 1; MULESCorr yes; nLimiterIter 3;
        solver smoothSolver; smoother symGaussSeidel; tolerance 1e-8; relTol 0;
    }
    "pcorr.*" { solver PCG; preconditioner DIC; tolerance 1e-5; relTol 0; }
    p_rgh { solver PCG; preconditioner DIC; tolerance 1e-7; relTol 0.05; }
    p_rghFinal { $p_rgh; relTol 0; }
    U { solver smoothSolver; smoother symGaussSeidel; tolerance 1e-6; relTol 0; }
}
PIMPLE { momentumPredictor no; nOuterCorrectors 1; nCorrectors 3; nNonOrthogonalCorrectors 0; }
relaxationFactors { equations { ".*" 1; } }
""")
    write(case + "/constant/transportProperties", "dictionary", "transportProperties", """
phases (water air);
water { transportModel Newtonian; nu 1e-06; rho 1000; }
air { transportModel Newtonian; nu 1.48e-05; rho 1; }
sigma 0;
""")
    write(case + "/constant/turbulenceProperties", "dictionary", "turbulenceProperties",
          "\nsimulationType laminar;\n")
    write(case + "/constant/g", "uniformDimensionedVectorField", "g",
          "\ndimensions [0 1 -2 0 0 0 0];\nvalue (0 -9.81 0);\n")
    write(case + "/0/alpha.water", "volScalarField", "alpha.water", """
dimensions [0 0 0 0 0 0 0];
internalField uniform 0;
boundaryField
{
    walls { type zeroGradient; }
    atmosphere { type inletOutlet; inletValue uniform 0; value uniform 0; }
    frontAndBack { type empty; }
}
""")
    write(case + "/0/U", "volVectorField", "U", """
dimensions [0 1 -1 0 0 0 0];
internalField uniform (0 0 0);
boundaryField
{
    walls { type noSlip; }
    atmosphere { type pressureInletOutletVelocity; value uniform (0 0 0); }
    frontAndBack { type empty; }
}
""")
    write(case + "/0/p_rgh", "volScalarField", "p_rgh", """
dimensions [1 -1 -2 0 0 0 0];
internalField uniform 0;
boundaryField
{
    walls { type fixedFluxPressure; value uniform 0; }
    atmosphere { type totalPressure; p0 uniform 0; }
    frontAndBack { type empty; }
}
""")
    return nx * ny


def front(path):
    xs, alphas = [], []
    with open(path) as f:
        for line in f:
            parts = line.split()
            if len(parts) >= 2:
                xs.append(float(parts[0]))
                alphas.append(float(parts[-1]))
    for i in range(len(xs) - 1, 0, -1):
        if alphas[i - 1] >= 0.5 > alphas[i]:
            w = (alphas[i - 1] - 0.5) / (alphas[i - 1] - alphas[i])
            return xs[i - 1] + w * (xs[i] - xs[i - 1])
    return xs[0] if alphas and alphas[0] < 0.5 else 0.0


def table(path):
    rows = []
    with open(path) as f:
        for line in f:
            if line.startswith("#") or not line.strip():
                continue
            rows.append([float(v) for v in re.split(r"\s+", line.strip().replace("(", "").replace(")", ""))
                         if re.match(r"^-?[0-9.eE+-]+$", v)])
    return rows


def main():
    p = argparse.ArgumentParser()
    p.add_argument("--cells-per-a", type=int, required=True)
    p.add_argument("--out", required=True)
    args = p.parse_args()
    case = os.path.abspath(args.out)
    if os.path.exists(case):
        shutil.rmtree(case)
    cells = make_case(case, args.cells_per_a)
    env = dict(os.environ)
    env.setdefault("WM_PROJECT_DIR", "/usr/share/openfoam")  # the Debian package's etc/
    for tool in ("blockMesh", "setFields"):
        subprocess.run([tool, "-case", case], check=True, stdout=open(case + "/log." + tool, "w"),
                       stderr=subprocess.STDOUT, env=env)
    start = time.time()
    with open(case + "/log.interFoam", "w") as log:
        subprocess.run(["interFoam", "-case", case], check=True, stdout=log,
                       stderr=subprocess.STDOUT, env=env)
    total = time.time() - start

    # Clock time at each step from the log (Time = ... then ExecutionTime/ClockTime).
    clock, t = {}, None
    with open(case + "/log.interFoam") as f:
        for line in f:
            m = re.match(r"^Time = ([0-9.eE+-]+)", line)
            if m:
                t = float(m.group(1))
            m = re.match(r"^ExecutionTime = ([0-9.eE+-]+) s\s+ClockTime = ([0-9.eE+-]+) s", line)
            if m and t is not None:
                clock[t] = float(m.group(2))
    volumes = table(case + "/postProcessing/volume/0/volFieldValue.dat")
    volume_at = {r[0]: r[1] / DEPTH for r in volumes}
    v0 = A * 2 * A
    bounds = {}
    for r in table(case + "/postProcessing/bounds/0/fieldMinMax.dat"):
        bounds[r[0]] = (r[1], r[5] if len(r) > 5 else r[-1])
    step_times = sorted(volume_at)
    sets_dir = case + "/postProcessing/bottom"
    samples = sorted((float(d), d) for d in os.listdir(sets_dir))
    with open(case + "/statistics.csv", "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(["step", "time", "dt", "wall_time", "cells", "front_position", "water_volume",
                    "water_volume_error", "alpha_min", "alpha_max"])
        w.writerow([0, 0, 0, 0, cells, A, v0, 0, 0, 1])
        for k, (ts, d) in enumerate(samples):
            if ts <= 0:
                continue
            near = min(step_times, key=lambda s: abs(s - ts))
            files = [x for x in os.listdir(os.path.join(sets_dir, d)) if "alpha" in x]
            x = front(os.path.join(sets_dir, d, files[0]))
            a_min, a_max = bounds.get(near, (float("nan"), float("nan")))
            ck = clock.get(near, total)
            w.writerow([k + 1, ts, 0, ck, cells, x, volume_at[near],
                        (volume_at[near] - v0) / v0, a_min, a_max])
    print("interFoam a/%d: %d cells, %.1f s" % (args.cells_per_a, cells, total))


if __name__ == "__main__":
    main()
