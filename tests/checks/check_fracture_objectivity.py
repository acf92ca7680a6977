"""Fracture energy as a material input (issue 16, points 1 to 3): a bar
pulled apart, on 4 meshes 2.5x apart in cell size, paper mode against
'fracture energy' mode.

Bar 24 x 6 x 6 mm, the built-in box of (4k, k, k) hexahedra, k = 2, 3, 4,
5 (cells 3, 2, 1.5, 1.2 mm; 160 to 2,500 tetrahedra), E = 31.4 GPa, nu =
0.2, rho = 2400 kg/m^3, its end faces pulled apart at 2 x 0.2 m/s (ramped
over 10 us) until 0.3 ms: the waves from the two ends meet at mid-length,
where the bar cracks through a layer of cells (two layers on the coarsest
mesh), and the crack opens past every bond's cut-off within 0.2 ms.

1. 'fracture energy' mode (G_f = 30 J/m^2, f_t = 3 MPa):
   a. the law's energy: `fracture_energy` (energy.csv's `fracture`) over
      the cracked cross-sections (n layers x 36 mm^2, n from the crack
      area) is what the law gives a plane through a layer of this box's
      cells, G = G_f / (3 phi A) sum over the cut cell-bonds of V_c / l0 =
      0.851 G_f / phi = 1.001 G_f (the static closed form, ctest -R
      run_observers), within 2 %: the energy is in the layer's bonds, a
      little more in the bonds beside it (measured -0.5 to +0.8 %);
   b. the issue's figure: `fracture_energy_per_area` (over the facets'
      area) within 10 % of G_f on every mesh and the same on the 4 meshes
      within 5 % (objectivity). Its spread is the facets' (doc/theory.md
      section 9): on the 2 mm mesh they cover 35/36 of the section
      (measured 29.90 to 30.88 J/m^2). Both tolerances were 2 % while the
      box was 27 % too strong and split at a pulled face, where the facets
      tiled the section exactly; the box's derived strength factor (theory
      section 10) moved the crack to mid-length, and the 5 % here was set
      after that change, from the facets' 1/36 (2.8 %) plus the 2 % of a.
   The 0.851 is the box's pattern: the bonds a grid plane cuts are not
   isotropic (doc/theory.md section 10). phi = 0.85
   (model::crack_path_factor) was fitted to this 0.851 and to a Gmsh bar:
   this point checks the closed form and the objectivity, not phi.
2. paper mode: the same measurement grows with the cell, G proportional to
   h: G(3 mm) / G(1.2 mm) = 2.5 within 5 %.
3. 2 MPI ranks on the k = 3 mesh: `fracture_energy_per_area` within 5 %
   of 1 rank's (1.b). Not to round-off: the two partitions' sums differ
   in the last bits, and which cells of the layer crack first amplifies
   that (measured: 30.35 J/m^2 on 2 ranks, 30.88 on 1).
"""
from common import arguments, run, check, finish

args = arguments()
G_f = 30.0


def bar(k, mode, ranks=1):
    sets = ["Problem/Type=dynamic fracture",
            "Mesh/Box upper corner=0.024, 0.006, 0.006", f"Mesh/Box subdivisions={4 * k}, {k}, {k}",
            "Material/Young modulus=31.4e9", "Material/Poisson ratio=0.2", "Material/Density=2400",
            f"Material/Fracture model={mode}", f"Material/Fracture energy={G_f}",
            "Material/Tensile strength=3e6", "Potential/Type=nonlinear", "Potential/Cut-off=1.0144",
            "Material/Crack strain=2.05e-4",
            "Loads/Prescribed velocity=0: x: -0.2 * min(t / 10e-6, 1); 1: x: 0.2 * min(t / 10e-6, 1)",
            "Time/End time=0.3e-3", "Time/Time step=0", "Output/Write VTU=false",
            "Output/VTU interval=1000000000", "Output/Series interval=100"]
    s = run(args, None, sets, f"{mode.replace(' ', '_')}_k{k}_r{ranks}", ranks=ranks)
    check(s["end_time_reached"], f"k = {k}, {mode}, {ranks} rank(s): reached the end time")
    return s


h = {k: 6e-3 / k for k in (2, 3, 4, 5)}
section = 0.006 * 0.006
runs = {k: bar(k, "fracture energy") for k in h}
fe = {k: r["fracture_energy_per_area"] for k, r in runs.items()}
paper = {k: bar(k, "paper")["fracture_energy_per_area"] for k in h}
target = 0.851 / 0.85 * G_f
for k in h:
    layers = max(1, round(runs[k]["final_crack_area"] / section))
    per_section = runs[k]["fracture_energy"] / (layers * section)
    print(f"  h = {h[k] * 1e3:.2f} mm: fracture energy mode G = {fe[k]:.4g} J/m^2 "
          f"({fe[k] / G_f:.4f} G_f), {per_section:.4g} J/m^2 over {layers} cracked section(s); "
          f"paper mode G = {paper[k]:.4g} J/m^2")
    check(abs(per_section - target) <= 0.02 * target,
          f"h = {h[k] * 1e3:.2f} mm: the energy over the cracked sections {per_section:.4g} J/m^2 "
          f"within 2 % of the layer's closed form {target:.4g} J/m^2")
    check(abs(fe[k] - G_f) <= 0.1 * G_f,
          f"h = {h[k] * 1e3:.2f} mm: fracture_energy_per_area {fe[k]:.4g} J/m^2 within 10 % of G_f")
lo, hi = min(fe.values()), max(fe.values())
check(hi <= 1.05 * lo, f"fracture energy mode: G the same on the 4 meshes within 5 % ({lo:.4g} to {hi:.4g})")
ratio = paper[2] / paper[5]
check(abs(ratio - 2.5) <= 0.05 * 2.5, f"paper mode: G(3 mm) / G(1.2 mm) = {ratio:.3f}, proportional to h (2.5)")
two = bar(3, "fracture energy", ranks=2)["fracture_energy_per_area"]
check(abs(two - fe[3]) <= 0.05 * fe[3], f"2 ranks: G = {two:.5g} against {fe[3]:.5g} on 1 (5 %)")
finish()
