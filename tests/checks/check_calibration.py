"""The calibration check on the spec's Gmsh mesh (36,842 tetrahedra at
characteristic length 0.05) against an independent implementation of the same
definitions (clbc-model.md §5): E* = 9.764, 9.785, 9.662 GPa and nu_x*, nu_y* =
0.0448/0.0453, 0.1875/0.1876, 0.2381/0.2376 for nu = 0.05, 0.20, 0.25.

Also Clapeyron's theorem on every run: the strain energy equals half the work
of the reaction, W = F delta / 2, for a linear response. The potential's
anharmonicity makes W / (F delta / 2) - 1 grow linearly with the strain (9e-4,
9e-5, 7e-6 at 1e-5, 1e-6, 1e-7 on a box), so at 1e-6 we allow 1e-3; a missing
or wrong energy term (the angle energy is about a third of W) is far larger.

Tolerances: the reference is given to 4 digits, so its own rounding is up to
0.05 % of E* and 0.1 % of nu*; Gmsh's vertex order and our round-off add less.
We allow 0.1 % on E* and 0.25 % on nu* (a wrong calibration constant, a
missing angle term or a wrong boundary condition moves them by whole per cent).
"""
from common import arguments, run, check, finish

args = arguments()
reference = {0.05: (9.764, 0.0448, 0.0453), 0.20: (9.785, 0.1875, 0.1876), 0.25: (9.662, 0.2381, 0.2376)}
for nu, (E_ref, nux_ref, nuy_ref) in reference.items():
    s = run(args, "parameters/calibration_check.prm", [f"Material/Poisson ratio={nu}", "Output/Write VTU=false"], f"nu{nu}")
    r = s
    check(r["n_cells"] == 36842, f"nu={nu}: mesh has {r['n_cells']} cells (36842 expected from Gmsh 4.8.4)")
    E = r["apparent_young_modulus"] / 1e9
    check(abs(E - E_ref) <= 1e-3 * E_ref, f"nu={nu}: E* = {E:.4f} GPa vs {E_ref}")
    for name, ref in (("apparent_poisson_ratio_x", nux_ref), ("apparent_poisson_ratio_y", nuy_ref)):
        check(abs(r[name] - ref) <= 2.5e-3 * ref, f"nu={nu}: {name} = {r[name]:.5f} vs {ref}")
    W, work = r["strain_energy"], r["work_of_load"]
    check(abs(W - work) <= 1e-3 * work, f"nu={nu}: strain energy {W:.6e} J vs F delta/2 = {work:.6e} J")
finish()
