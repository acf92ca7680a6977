"""Tensile strength as a material input (issue 16, points 2 and 3): the
relaxed uniaxial peak of 'fracture energy' mode is Material/Tensile strength
on 4 Gmsh meshes 2.5x apart in cell size.

parameters/stress_strain_case_III.prm (a 1 m Gmsh cube, lateral faces free,
the energy minimised by Newton every 1e-5 of strain) at characteristic
lengths 0.25, 0.2, 0.15, 0.1 m (390 to 4,994 cells), f_t = 3.056 MPa (the
paper's Case III peak), G_f = 1000 J/m^2 (so that the coarsest mesh's bonds
are allowed; s >= 2.8 on the finest).

1. Every mesh peaks within 3 % of f_t: the strength factor kappa was measured
   on the 0.1 m mesh in paper mode (the other three meshes are not fitted),
   and the post-peak stretch, which starts where a bond's force has fallen
   to 0.8 of its peak, must not raise it (stretched from the peak itself, it
   gave +2 to +9 % on these meshes). 3 %: the 1e-5 strain steps sample a
   curve flat at its peak to 0.1 %, and paper mode on these meshes spreads
   by 2.7 % (2.986 to 3.068 MPa), the meshes' own scatter.
2. The curve passed its peak on every mesh (Newton followed the softening
   start: the stretched law has no force jump).
3. Meshes as coarse as the law allows, where most bonds soften from their
   force peak itself (s1 < 1; doc/theory.md section 10): the 0.25 and 0.1 m
   meshes with G_f = 1680 h J/m^2 (l_f = 1.74 h; 53-76 % of the bonds
   past l_t, the worst cell 3.9 and 5.7 % over G_f) peak within 10 % of
   f_t, the issue's tolerance, and not above it by more than 3 %: a law
   that softens faster from the peak may lower the bulk's strength, never
   raise it. Measured -3.5 % and -6.0 %, both lower bounds: Newton stops
   at the limit point (the peak is not passed), as on the coarse meshes of
   the unnotched bar (doc/validation/fracture_energy.md section 3).
4. The built-in box, whose regular lattice has a strength of its own
   (doc/theory.md section 10): a 40 x 10 x 10 mm bar of (4k, k, k) cubes
   pulled along x, k = 2, 3, 4, 5 (cells 5 to 2 mm, 2.5x). Its strength
   factor is derived (Cauchy-Born, exact on the box), not measured, and
   with it every bar peaks within 3 % of f_t; with the unstructured
   lattice's factor they peaked 27 % above. In paper mode the bar's peak is
   the one the derivation predicts, `box_lattice_peak_stress`, within 1 %
   (measured -0.2 %: the free surfaces and the fixed end).
"""
from common import arguments, run, check, finish

args = arguments()
f_t = 3.056e6
for h in (0.25, 0.2, 0.15, 0.1):
    s = run(args, "parameters/stress_strain_case_III.prm",
            [f"Mesh/Characteristic length={h}", "Material/Fracture model=fracture energy",
             "Material/Fracture energy=1000", f"Material/Tensile strength={f_t}",
             "Output/Write VTU=false"], f"h{h}")
    peak = s["peak_stress"]
    check(s["past_peak"], f"h = {h} m ({s['n_cells']} cells): the curve passed its peak")
    check(abs(peak - f_t) <= 0.03 * f_t,
          f"h = {h} m: peak {peak / 1e6:.4f} MPa within 3 % of f_t = {f_t / 1e6} MPa "
          f"({(peak / f_t - 1) * 100:+.1f} %)")
for h in (0.25, 0.1):
    G_f = 1680 * h
    s = run(args, "parameters/stress_strain_case_III.prm",
            [f"Mesh/Characteristic length={h}", "Material/Fracture model=fracture energy",
             f"Material/Fracture energy={G_f}", f"Material/Tensile strength={f_t}",
             "Output/Write VTU=false"], f"coarse_h{h}", expect_exit=(0, 2))
    peak = s["peak_stress"]
    check(s["status"] in ("completed", "incomplete"), f"h = {h} m: status {s['status']} (exit 2: the peak not passed)")
    check(0.9 * f_t <= peak <= 1.03 * f_t,
          f"h = {h} m, G_f = {G_f:.0f} J/m^2 (bonds softening from the peak): peak {peak / 1e6:.4f} MPa "
          f"within -10/+3 % of f_t ({(peak / f_t - 1) * 100:+.1f} %)")
box = ["Mesh/Input file=", "Mesh/Box lower corner=0,0,0", "Mesh/Box upper corner=0.04,0.01,0.01",
       "Boundary conditions/Fixed=0: x", "Boundary conditions/Pinned points=0, 0, 0: yz; 0, 0.01, 0: z",
       "Boundary conditions/Loaded boundary=1", "Boundary conditions/Loaded component=x",
       "Boundary conditions/Prescribed displacement=2.4e-5", "Output/Write VTU=false"]
for k in (2, 3, 4, 5):
    s = run(args, "parameters/stress_strain_case_III.prm",
            box + [f"Mesh/Box subdivisions={4 * k},{k},{k}", "Material/Fracture model=fracture energy",
                   "Material/Fracture energy=100", f"Material/Tensile strength={f_t}"], f"box_k{k}")
    peak = s["peak_stress"]
    check(s["past_peak"], f"box bar, {10 / k:.1f} mm cubes ({s['n_cells']} cells): the curve passed its peak")
    check(abs(peak - f_t) <= 0.03 * f_t,
          f"box bar, {10 / k:.1f} mm cubes: peak {peak / 1e6:.4f} MPa within 3 % of f_t "
          f"({(peak / f_t - 1) * 100:+.1f} %)")
s = run(args, "parameters/stress_strain_case_III.prm", box + ["Mesh/Box subdivisions=16,4,4"], "box_paper")
predicted = s["box_lattice_peak_stress"]
check(abs(s["peak_stress"] - predicted) <= 0.01 * predicted,
      f"box bar, paper mode: peak {s['peak_stress'] / 1e6:.4f} MPa within 1 % of the box lattice's "
      f"derived {predicted / 1e6:.4f} MPa ({(s['peak_stress'] / predicted - 1) * 100:+.2f} %), "
      f"{predicted / f_t:.3f} times the unstructured lattice's f_t")
finish()
