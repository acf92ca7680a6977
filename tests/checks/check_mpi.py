"""mpirun -np 2 gives the serial answer to 1e-8 relative (issue point 6), on
the calibration check (METIS and Zoltan partitions) and on a nonlinear
stress-strain step; the Newton and
CG tolerances (1e-10) put both runs within about 1e-10 of the exact discrete
solution, so 1e-8 leaves margin for round-off only."""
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
    parallel_summary = run(args, None, sets, name + "2", ranks=2)
    parallel = parallel_summary
    check(parallel_summary["n_ranks"] == 2, f"{name}: ran on 2 ranks")
    for key in ("apparent_young_modulus", "apparent_poisson_ratio_x", "apparent_poisson_ratio_y"):
        rel = abs(parallel[key] - serial[key]) / abs(serial[key])
        check(rel <= 1e-8, f"{name}: {key} serial {serial[key]:.10g} vs 2 ranks {parallel[key]:.10g} (rel {rel:.1e})")
finish()
