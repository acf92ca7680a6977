"""mpirun -np 2 gives the serial answer.

1. Calibration checks (METIS and Zoltan partitions, and a nonlinear one at
   1e-4 strain in 2 load steps): E*, nu_x*, nu_y* to 1e-8 relative. The
   Newton and CG tolerances (1e-10) put both runs within about 1e-10 of the
   exact discrete solution, so 1e-8 leaves margin for round-off only.

2. A stress-strain curve past its peak on a Gmsh mesh (tests/app/meshes/
   block_physical.msh: 2 x 1 x 1 m, 381 cells, 417 DoFs), 6e-4 strain in 4
   load steps of 1.5e-4: too large near the peak, so Newton fails and the
   step is cut back (summary.json 'cutbacks' >= 1 in both runs). Both runs
   must take the same steps and cut-backs, give the same peak, and the same
   curve (stress_strain.csv) to the tolerance derived here:

   Newton's stagnation and displacement criteria are switched off, so every
   accepted step ends with |R_free| <= tau |f_int| (2-norms, tau = 1e-10,
   'Solver/Residual tolerance'). A run's state differs from the exact discrete
   equilibrium by the response to that residual, a force R on the free DoFs;
   the supports balance it, so the loaded face's reaction F changes by at
   most the resultant |sum R_z| <= sqrt(n_free) |R| <= sqrt(n_free) tau
   |f_int|. At equilibrium f_int lives on the constrained DoFs: the nodal
   reactions of the loaded and the fixed face, each set summing to +-F, so
   |f_int| <= sqrt(2) F while each face's nodal reactions share a sign. Per
   run |dF| / F <= sqrt(2 n_free) tau, between the two runs twice that; with
   n_free <= n_dofs = 417: 5.8e-9. stress_strain.csv carries 10 significant
   digits (+-5e-10 relative each, 1e-9 for the pair). The strains are the same
   load increments summed in the same order: equal digit for digit.
   (Measured: the curves agree in all 10 digits, the peaks to ~1e-12.)"""
import csv
import math
import os

from common import arguments, run, check, finish

args = arguments()
cases = {
    "calibration": ["Mesh/Box subdivisions=6,6,6", "Solver/Linear solver=cg-amg"],
    "zoltan": ["Mesh/Box subdivisions=6,6,6", "Mesh/Partitioner=zoltan", "Solver/Linear solver=cg-amg"],
    "nonlinear": ["Mesh/Box subdivisions=5,5,5", "Material/Young modulus=50e9", "Potential/Cut-off=1.0114",
                  "Boundary conditions/Prescribed displacement=1e-4", "Solver/Load steps=2",
                  "Solver/Linear solver=cg-amg"],
}
for name, sets in cases.items():
    serial = run(args, None, sets, name + "1")
    parallel = run(args, None, sets, name + "2", ranks=2)
    check(parallel["n_ranks"] == 2, f"{name}: ran on 2 ranks")
    for key in ("apparent_young_modulus", "apparent_poisson_ratio_x", "apparent_poisson_ratio_y"):
        rel = abs(parallel[key] - serial[key]) / abs(serial[key])
        check(rel <= 1e-8, f"{name}: {key} serial {serial[key]:.10g} vs 2 ranks {parallel[key]:.10g} (rel {rel:.1e})")

# the stress-strain curve
tau = 1e-10
stress_strain = [
    "Problem/Type=stress strain",
    "Mesh/Input file=" + os.path.join(args.source, "tests/app/meshes/block_physical.msh"),
    "Mesh/Boundary ids=from file",
    "Boundary conditions/Fixed=11: z",
    "Boundary conditions/Pinned points=0, 0, 0: xy; 1, 0, 0: y",
    "Boundary conditions/Loaded boundary=12",
    "Boundary conditions/Prescribed displacement=1.2e-3",  # 6e-4 strain over 2 m
    "Material/Young modulus=50e9",
    "Potential/Cut-off=1.0114",
    "Solver/Load steps=4",
    f"Solver/Residual tolerance={tau}",
    "Solver/Stagnation tolerance=0",
    "Solver/Displacement tolerance=0",
    "Output/Write VTU=false",
]
summaries, curves = [], []
for ranks in (1, 2):
    out = f"stress_strain{ranks}"
    s = run(args, None, stress_strain, out, ranks=ranks)
    check(s["n_ranks"] == ranks, f"stress-strain: ran on {ranks} rank(s)")
    check(s["past_peak"], f"stress-strain, {ranks} rank(s): the curve passed its peak")
    check(s["cutbacks"] >= 1, f"stress-strain, {ranks} rank(s): {s['cutbacks']} cut-back(s) (>= 1)")
    with open(os.path.join(args.work, out, "stress_strain.csv")) as f:
        curves.append(list(csv.DictReader(f)))
    summaries.append(s)
serial, parallel = summaries
for key in ("load_steps", "cutbacks", "n_cells", "n_dofs"):
    check(serial[key] == parallel[key], f"stress-strain: {key} serial {serial[key]} vs 2 ranks {parallel[key]}")
n_free = serial["n_dofs"]  # an upper bound of the free DoFs
tol_run = 2 * math.sqrt(2 * n_free) * tau
tol_csv = tol_run + 2 * 5e-10
a, b = curves
check(len(a) == len(b) == serial["load_steps"] + 1,
      f"stress-strain: {len(a)} and {len(b)} curve points ({serial['load_steps']} steps + the origin)")
worst = 0.0
for i, (ra, rb) in enumerate(zip(a, b)):
    same_strain = ra["nominal_strain"] == rb["nominal_strain"]
    sa, sb = float(ra["nominal_stress_Pa"]), float(rb["nominal_stress_Pa"])
    rel = abs(sa - sb) / abs(sa) if sa != 0 else abs(sb)
    worst = max(worst, rel)
    if not same_strain or rel > tol_csv:
        check(False, f"stress-strain point {i}: serial ({ra['nominal_strain']}, {sa}) vs 2 ranks "
                     f"({rb['nominal_strain']}, {sb}): rel {rel:.1e} > {tol_csv:.1e} or strains differ")
check(worst <= tol_csv, f"stress-strain curves: same strains, stresses within {worst:.1e} <= {tol_csv:.1e} relative")
rel = abs(serial["peak_stress"] - parallel["peak_stress"]) / serial["peak_stress"]
check(rel <= tol_run, f"stress-strain peak: serial {serial['peak_stress']:.12g} Pa vs 2 ranks "
                      f"{parallel['peak_stress']:.12g} Pa (rel {rel:.1e} <= {tol_run:.1e})")
check(serial["strain_at_peak"] == parallel["strain_at_peak"],
      f"stress-strain peak strain: serial {serial['strain_at_peak']} vs 2 ranks {parallel['strain_at_peak']}")
finish()
