"""Case I stress-strain (paper Fig. 8) on the 4,994-cell Gmsh cube.

The paper reports sigma_b = 2.99 MPa at eps_t = 0.15e-3; the issue asks for
15 % and 25 % (its mesh and specimen are not known). An independent
implementation on a 4,994-cell Gmsh cube with the same boundary conditions
and 1e-5 strain steps finds 3.05 MPa near 1.3e-4 (clbc-model.md §6): we ask
for 1 % on the peak (3 digits given, plus sampling at 1e-5 strain steps on a
curve flat at its peak) and one load step (1e-5) on the strain."""
import csv
import os

from common import arguments, run, check, finish

args = arguments()
s = run(args, "parameters/stress_strain_case_I.prm", ["Output/Write VTU=false"], "case_I")
r = s
peak, eps = r["peak_stress"] / 1e6, r["strain_at_peak"]
check(r["n_cells"] == 4994, f"{r['n_cells']} cells")
check(r["past_peak"], "the curve passed its peak")
check(abs(peak - 2.99) <= 0.15 * 2.99, f"peak {peak:.3f} MPa within 15 % of the paper's 2.99")
check(abs(eps - 0.15e-3) <= 0.25 * 0.15e-3, f"strain at peak {eps:.3e} within 25 % of the paper's 0.15e-3")
check(abs(peak - 3.05) <= 0.01 * 3.05, f"peak {peak:.3f} MPa within 1 % of the independent 3.05")
check(abs(eps - 1.3e-4) <= 1.01e-5, f"strain at peak {eps:.3e} within one step of the independent 1.3e-4")
with open(os.path.join(args.work, "case_I", "stress_strain.csv")) as f:
    rows = list(csv.DictReader(f))
strain = [float(x["nominal_strain"]) for x in rows]
stress = [float(x["nominal_stress_Pa"]) for x in rows]
check(strain[0] == 0 and stress[0] == 0, "the curve starts at the origin")
check(all(b > a for a, b in zip(strain, strain[1:])), "strain increases monotonically")
# initial slope: the apparent modulus of this mesh, a little below E = 50 GPa
E0 = stress[1] / strain[1] / 1e9
check(44 < E0 < 50, f"initial slope {E0:.1f} GPa (the lattice softens from the first step)")
finish()
