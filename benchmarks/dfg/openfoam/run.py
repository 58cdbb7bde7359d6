#!/usr/bin/env python3
"""The DFG cylinder benchmarks 2D-1 and 2D-2 with OpenFOAM's pimpleFoam: an independent
code on the mesh of prm/dfg-2d-*.prm (issue 3's peer check of the 2D-2 lift; Debian package
`openfoam`, v1912, never a dependency of vofdem).

The mesh is deal.II's `channel_with_cylinder`, globally refined LEVEL times by
export_mesh.cc (built here with cmake against the system deal.II), its active cells
extruded one cell deep (front and back `empty`): the same cells vofdem solves on at that
level, with straight faces between vertices that lie on the circle. A second-order
finite-volume discretisation: `backward` (BDF2) in time, central differences (`Gauss
linear`) for convection and diffusion with non-orthogonal correction, PISO with three
pressure corrections a step (PIMPLE, one outer iteration), fixed dt. Inflow: each face's
average of the parabola 4 U y (H - y) / H^2 (the inflow rate is exact); walls and cylinder
`noSlip`; outflow p = 0, zeroGradient U (OpenFOAM's usual stand-in for do-nothing).
Forces: the `forceCoeffs` function object on the cylinder (pressure and viscous stress on
its faces), c = 2 F / (rho U_mean^2 D), U_mean = 2 U / 3.

usage:
  run.py --level 4 --dt 5e-4 --end 8 --out DIR                 (2D-2 from rest)
  run.py --level 5 --dt 4e-4 --end 7.5 --out DIR --map OTHER --map-time 5
                                   (start from another case's state, mapped with mapFields;
                                    a case keeps only its last two writes, every 0.5 s, so
                                    run OTHER to end exactly at --map-time)
  run.py --level 4 --umax 0.3 --dt 1e-3 --end 6 --out DIR          (2D-1, run to steady)
  run.py --analyse DIR --from 5                          (only the analysis of a finished run)

The analysis fits a quartic to the force history around each extremum (PISO's pressure
tolerance leaves a noise of about 1e-3 in the lift) and prints the last period's St (from
the time between lift maxima), c_D,max, c_L,max, c_L,min, the lift's half amplitude and
its offset (the mean of its two extremes); with --umax 0.3, the last c_D and c_L.
"""
import argparse
import glob
import math
import os
import subprocess
import sys

import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
H, DEPTH = 0.41, 0.01
HEADER = ('FoamFile\n{\n    version 2.0;\n    format ascii;\n    class %s;\n'
          '    location "%s";\n    object %s;\n}\n')


def export_mesh(level, build):
    exe = os.path.join(build, "export_mesh")
    if not os.path.exists(exe):
        subprocess.run(["cmake", "-S", HERE, "-B", build, "-DCMAKE_BUILD_TYPE=Release"],
                       check=True, stdout=subprocess.DEVNULL)
        subprocess.run(["cmake", "--build", build], check=True, stdout=subprocess.DEVNULL)
    path = os.path.join(build, "mesh-%d.txt" % level)
    if not os.path.exists(path):
        subprocess.run([exe, str(level), path], check=True)
    return path


def read_mesh(path):
    tok = iter(open(path).read().split())
    nv = int(next(tok))
    vertices = [(float(next(tok)), float(next(tok))) for _ in range(nv)]
    cells = [[int(next(tok)) for _ in range(4)] for _ in range(int(next(tok)))]
    boundary = {}
    for _ in range(int(next(tok))):
        a, b, bid = int(next(tok)), int(next(tok)), int(next(tok))
        boundary[frozenset((a, b))] = bid
    # Drop vertices no active cell uses, number the rest consecutively.
    used = sorted({v for c in cells for v in c})
    new = {v: k for k, v in enumerate(used)}
    vertices = [vertices[v] for v in used]
    cells = [[new[v] for v in c] for c in cells]
    boundary = {frozenset(new[v] for v in e): bid for e, bid in boundary.items()}
    return vertices, cells, boundary


def write(case, path, cls, obj, body):
    full = os.path.join(case, path)
    os.makedirs(os.path.dirname(full), exist_ok=True)
    with open(full, "w") as f:
        f.write(HEADER % (cls, os.path.dirname(path), obj) + body)


def write_poly_mesh(case, vertices, cells, boundary):
    """The extruded mesh as an OpenFOAM polyMesh: internal faces in upper-triangular order
    (by owner, then neighbour), then the patches; every face's normal points out of its
    owner (into the neighbour)."""
    n = len(vertices)

    def area(q):
        return 0.5 * sum(vertices[q[i]][0] * vertices[q[(i + 1) % 4]][1] -
                         vertices[q[(i + 1) % 4]][0] * vertices[q[i]][1] for i in range(4))

    loops = []  # each cell's vertices counter-clockwise
    for c in cells:
        q = [c[0], c[1], c[3], c[2]]
        loops.append(q if area(q) > 0 else q[::-1])
    edges = {}
    for ci, q in enumerate(loops):
        for i in range(4):
            a, b = q[i], q[(i + 1) % 4]
            edges.setdefault(frozenset((a, b)), []).append((ci, a, b))
    internal, patch_faces = [], {0: [], 1: [], 3: [], 2: []}
    for e, sides in edges.items():
        # (a, b, b', a') for a counter-clockwise edge a -> b: normal edge x z, outward.
        if len(sides) == 2:
            (c0, a, b), (c1, _, _) = sorted(sides)
            internal.append((c0, c1, (a, b, b + n, a + n)))
        else:
            c0, a, b = sides[0]
            patch_faces[boundary[e]].append((c0, (a, b, b + n, a + n)))
    internal.sort(key=lambda f: (f[0], f[1]))
    faces = [f for _, _, f in internal]
    owner = [o for o, _, _ in internal]
    neighbour = [nb for _, nb, _ in internal]
    patches = []
    for bid, name, kind in ((0, "inflow", "patch"), (1, "outflow", "patch"),
                            (3, "walls", "wall"), (2, "cylinder", "wall")):
        start = len(faces)
        for o, f in sorted(patch_faces[bid]):
            faces.append(f)
            owner.append(o)
        patches.append((name, kind, start, len(faces) - start))
    start = len(faces)
    for ci, q in enumerate(loops):
        faces.append(tuple(q[::-1]))  # z = 0, normal -z
        owner.append(ci)
        faces.append(tuple(v + n for v in q))  # z = DEPTH, normal +z
        owner.append(ci)
    patches.append(("frontAndBack", "empty", start, len(faces) - start))

    pm = "constant/polyMesh/"
    write(case, pm + "points", "vectorField", "points",
          "%d\n(\n" % (2 * n) + "".join("(%.17g %.17g 0)\n" % p for p in vertices) +
          "".join("(%.17g %.17g %g)\n" % (p[0], p[1], DEPTH) for p in vertices) + ")\n")
    write(case, pm + "faces", "faceList", "faces",
          "%d\n(\n" % len(faces) + "".join("4(%d %d %d %d)\n" % f for f in faces) + ")\n")
    write(case, pm + "owner", "labelList", "owner",
          "%d\n(\n" % len(owner) + "\n".join(map(str, owner)) + "\n)\n")
    write(case, pm + "neighbour", "labelList", "neighbour",
          "%d\n(\n" % len(neighbour) + "\n".join(map(str, neighbour)) + "\n)\n")
    write(case, pm + "boundary", "polyBoundaryMesh", "boundary",
          "%d\n(\n" % len(patches) + "".join(
              "%s\n{\n    type %s;\n    nFaces %d;\n    startFace %d;\n}\n" % (nm, k, c, s)
              for nm, k, s, c in patches) + ")\n")
    inflow_y = [(vertices[f[0]][1], vertices[f[1]][1]) for _, f in sorted(patch_faces[0])]
    return inflow_y


def write_case(case, inflow_y, umax, dt, end, start):
    def primitive(y):  # integral of 4 U y (H - y) / H^2
        return 4 * umax / H**2 * (H * y * y / 2 - y**3 / 3)

    inflow = []
    for y1, y2 in inflow_y:
        y1, y2 = sorted((y1, y2))
        inflow.append((primitive(y2) - primitive(y1)) / (y2 - y1))
    t0 = "%g" % start
    write(case, t0 + "/U", "volVectorField", "U",
          "dimensions [0 1 -1 0 0 0 0];\ninternalField uniform (0 0 0);\nboundaryField\n{\n"
          "    inflow { type fixedValue; value nonuniform List<vector> %d(%s); }\n"
          % (len(inflow), " ".join("(%.17g 0 0)" % u for u in inflow)) +
          "    outflow { type zeroGradient; }\n    walls { type noSlip; }\n"
          "    cylinder { type noSlip; }\n    frontAndBack { type empty; }\n}\n")
    write(case, t0 + "/p", "volScalarField", "p",
          "dimensions [0 2 -2 0 0 0 0];\ninternalField uniform 0;\nboundaryField\n{\n"
          "    inflow { type zeroGradient; }\n    outflow { type fixedValue; value uniform 0; }\n"
          "    walls { type zeroGradient; }\n    cylinder { type zeroGradient; }\n"
          "    frontAndBack { type empty; }\n}\n")
    write(case, "constant/transportProperties", "dictionary", "transportProperties",
          "transportModel Newtonian;\nnu 1e-3;\n")
    write(case, "constant/turbulenceProperties", "dictionary", "turbulenceProperties",
          "simulationType laminar;\n")
    u_mean = 2 * umax / 3
    write(case, "system/controlDict", "dictionary", "controlDict", """application pimpleFoam;
startFrom latestTime;
startTime %s;
stopAt endTime;
endTime %g;
deltaT %g;
writeControl runTime;
writeInterval 0.5;
purgeWrite 2;
writeFormat binary;
writePrecision 14;
timePrecision 8;
runTimeModifiable false;
functions
{
    coeffs
    {
        type forceCoeffs;
        libs ("libforces.so");
        writeControl timeStep;
        writeInterval 1;
        patches (cylinder);
        rho rhoInf;
        rhoInf 1;
        liftDir (0 1 0);
        dragDir (1 0 0);
        CofR (0.2 0.2 0);
        pitchAxis (0 0 1);
        magUInf %.17g;
        lRef 0.1;
        Aref %g;
    }
}
""" % (t0, end, dt, u_mean, 0.1 * DEPTH))
    write(case, "system/fvSchemes", "dictionary", "fvSchemes", """ddtSchemes { default backward; }
gradSchemes { default Gauss linear; }
divSchemes { default none; div(phi,U) Gauss linear; div((nuEff*dev2(T(grad(U))))) Gauss linear; }
laplacianSchemes { default Gauss linear corrected; }
interpolationSchemes { default linear; }
snGradSchemes { default corrected; }
""")
    write(case, "system/fvSolution", "dictionary", "fvSolution", """solvers
{
    p { solver GAMG; smoother GaussSeidel; tolerance 1e-9; relTol 0.01; }
    pFinal { $p; relTol 0; }
    "(U|UFinal)" { solver smoothSolver; smoother symGaussSeidel; tolerance 1e-10; relTol 0; }
}
PIMPLE { nOuterCorrectors 1; nCorrectors 3; nNonOrthogonalCorrectors 1; }
""")


def history(case):
    rows = set()
    for path in glob.glob(os.path.join(case, "postProcessing/coeffs/*/coefficient.dat")):
        for line in open(path):
            if not line.startswith("#"):
                p = line.split()
                rows.add((float(p[0]), float(p[1]), float(p[3])))  # Time Cd Cs Cl
    return np.array(sorted(rows))


def extrema(t, y, sign, half):
    """Extrema of sign * y: candidates from a 0.02 s moving average, each refined by a
    quartic least-squares fit to the raw samples within +-half of it."""
    k = max(1, int(round(0.01 / (t[1] - t[0]))))
    smooth = np.convolve(y, np.ones(2 * k + 1) / (2 * k + 1), mode="same")
    found = []
    for i in range(k + 1, len(y) - k - 1):
        if sign * smooth[i] > sign * smooth[i - 1] and sign * smooth[i] >= sign * smooth[i + 1]:
            window = np.abs(t - t[i]) <= half
            if window.sum() < 9 or t[i] - half < t[0] or t[i] + half > t[-1]:
                continue
            c = np.polyfit(t[window] - t[i], y[window], 4)
            s = np.linspace(-half / 2, half / 2, 2001)
            v = np.polyval(c, s)
            j = np.argmax(sign * v)
            found.append((t[i] + s[j], v[j]))
    # One extremum per half period: keep the strongest of candidates closer than 0.05 s.
    merged = []
    for e in found:
        if merged and e[0] - merged[-1][0] < 0.05:
            if sign * e[1] > sign * merged[-1][1]:
                merged[-1] = e
        else:
            merged.append(e)
    return merged


def analyse(case, t_from, steady):
    h = history(case)
    h = h[h[:, 0] >= t_from]
    t, cd, cl = h[:, 0], h[:, 1], h[:, 2]
    if steady:
        print("t = %.4f: c_D %.6f, c_L %.6f (change over the last 0.5 s: %.1e, %.1e)"
              % (t[-1], cd[-1], cl[-1], cd[-1] - cd[t <= t[-1] - 0.5][-1],
                 cl[-1] - cl[t <= t[-1] - 0.5][-1]))
        return
    lmax, lmin = extrema(t, cl, 1, 0.02), extrema(t, cl, -1, 0.02)
    dmax = extrema(t, cd, 1, 0.01)
    print("lift maxima:", "  ".join("%.4f: %.5f" % e for e in lmax))
    print("lift minima:", "  ".join("%.4f: %.5f" % e for e in lmin))
    if len(lmax) < 2 or not lmin:
        sys.exit("run.py: fewer than two lift maxima after t = %g in %s" % (t_from, case))
    period = lmax[-1][0] - lmax[-2][0]
    hi, lo = lmax[-1][1], lmin[-1][1]
    print("last period: St %.5f  c_D,max %.5f  c_L,max %.5f  c_L,min %.5f  half amplitude "
          "%.5f  offset %.5f" % (0.1 / period, max(e[1] for e in dmax[-2:]), hi, lo,
                                 (hi - lo) / 2, (hi + lo) / 2))


def main():
    ap = argparse.ArgumentParser(description=__doc__,
                                 formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--level", type=int, default=4)
    ap.add_argument("--umax", type=float, default=1.5, help="U (1.5: 2D-2, 0.3: 2D-1)")
    ap.add_argument("--dt", type=float, default=5e-4)
    ap.add_argument("--end", type=float, default=8)
    ap.add_argument("--out", help="the case folder (created; must not exist)")
    ap.add_argument("--map", help="a finished case whose state at --map-time starts this one")
    ap.add_argument("--map-time", type=float, default=0)
    ap.add_argument("--build", default="/tmp/vofdem-dfg-export", help="exporter build folder")
    ap.add_argument("--analyse", help="only analyse this case")
    ap.add_argument("--from", dest="t_from", type=float, default=5)
    a = ap.parse_args()
    steady = a.umax < 1
    if a.analyse:
        analyse(a.analyse, a.t_from, steady)
        return
    if not a.out:
        sys.exit("run.py: give --out DIR (a new folder for the case), or --analyse DIR")
    if os.path.exists(a.out):
        sys.exit("run.py: %s exists; give a new folder to --out" % a.out)
    env = dict(os.environ)
    env.setdefault("WM_PROJECT_DIR", "/usr/share/openfoam")  # the Debian package's etc/
    vertices, cells, boundary = read_mesh(export_mesh(a.level, a.build))
    inflow_y = write_poly_mesh(a.out, vertices, cells, boundary)
    start = a.map_time if a.map else 0
    write_case(a.out, inflow_y, a.umax, a.dt, a.end, start)
    print("%d cells; smallest edge %.3g m" % (len(cells), min(
        math.dist(vertices[c[i]], vertices[c[j]]) for c in cells for i, j in ((0, 1), (0, 2)))))
    if a.map:
        with open(os.path.join(a.out, "log.mapFields"), "w") as log:
            subprocess.run(["mapFields", os.path.abspath(a.map), "-consistent", "-sourceTime",
                            "%g" % a.map_time], cwd=a.out, env=env, check=True, stdout=log,
                           stderr=subprocess.STDOUT)
    with open(os.path.join(a.out, "log.pimpleFoam"), "w") as log:
        subprocess.run(["pimpleFoam"], cwd=a.out, env=env, check=True, stdout=log,
                       stderr=subprocess.STDOUT)
    analyse(a.out, start + 1 if steady else max(a.t_from, start), steady)


if __name__ == "__main__":
    main()
