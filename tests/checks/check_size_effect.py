"""The size-effect check (issue 16, point 3), ctest-sized: a thin
centre-cracked plate in 'fracture energy' mode fails near the LEFM stress
sqrt(E G_f / (pi a)) / F(a / b); the paper's law on a coarser mesh does not.

The specimen of doc/validation/size_effect.md, scaled down:
parameters/size_effect_plate.prm with meshes/cracked_plate.geo for the half
x >= 0 of a plate 2b = 10 mm wide, 2H = 20 mm high, T = 0.3 mm thick (plane
stress), a central slot of length 2a = 4 mm and width 0.1 mm, glass-like
constants E = 72 GPa, nu = 0.2, G_f = 8 J/m^2, f_t = 24 MPa, so that l_ch = E
G_f / f_t^2 = 1 mm, a = 2 l_ch, a / b = 0.4. The cracking cells (h = 0.09
mm = 0.09 l_ch; the law allows bonds up to 0.196 mm) fill a box from 0.5 mm
behind the tip to 2.5 mm ahead of it; the rest is strong (paper law, r0 =
1.1). The ends are pulled by the traction sigma(t) = sigma_LEFM t / 30 us
(4 periods of the plate's lowest stretching mode, 7.3 us), started in the
quasi-static velocity field, to 34.5 us = 1.15 sigma_LEFM (a crack that has
not run by then is outside the tolerance of point 1). 21,795 cells, 9,500
steps, 17-21 s here (half of it the stability watch's per-step trips: the
soft slot's stretched bonds leave their windows on most steps); the
paper-mode run, 9,344 cells, about 3 s.

LEFM: F = (1 - 0.025 l^2 + 0.06 l^4) sqrt(sec(pi l / 2)), l = a / b (Tada's
fit to Isida's centre-cracked strip, within 0.1 %): F(0.4) = 1.1090,
sigma_LEFM = sqrt(E G_f / (pi a)) / F = 8.633 MPa (E' = E, plane stress: T =
0.15 a, free faces).

Failure: the traction at the first crack check at which the main crack's
front (crack.csv front_position: over-stretched cells, measured from the
slot's tip) is 1.5 l_ch ahead of the tip. Under a rising traction a centre
crack is unstable once it grows: here the front jumps from 0.27 to 1.57
l_ch within 0.2 us at 0.984 sigma_LEFM and reaches 2.3 l_ch 1.2 us later
(the load rises 0.35 % per us), then stops at the box's end (2.5 l_ch: the
strong far field holds it). The traction at 1.5 l_ch is thus the onset of
the run; the box confines the crack only after it. (The validation plates,
with a 6 mm box, show the same onset followed by a run through the box.)

1. 'fracture energy' mode: sigma_f within 15 % of sigma_LEFM (measured:
   0.984). The tolerance, from the departures from LEFM that the
   validation page measured (doc/validation/size_effect.md):
   - the energy the lattice's crack takes is not exactly G_f (phi = 0.85
     was fitted to 0.80-0.98 G_f on a notched bar; these plates' running
     cracks hold 1.18 G_f per facet area): sigma ~ sqrt(G), about +9 %;
   - the process zone of this law is long (about 2 l_ch when the crack
     runs) and a = 2 l_ch is not much longer: the equivalent crack a +
     c_f lowers sigma by sqrt(a / (a + c_f)), -11 % for c_f = 0.5 l_ch;
     the validation plates' sigma_f / sigma_LEFM rose from 1.10 at a = 5
     l_ch to 1.19 at a = 10 l_ch on this mesh;
   - inertia: this ramp (4 periods) fails 4.6 % higher than one twice as
     slow (0.984 against 0.941, measured on this plate); the front's run
     to 1.5 l_ch adds about +1 %; the lattice's modulus E* is 1.5-3 %
     below E (sigma ~ sqrt(E*), -1 %);
   these cancel in part here; each is below 15 % and their sum too, so
   |sigma_f / sigma_LEFM - 1| <= 15 % (the issue's own figure). A law
   whose energy were 2 G_f instead (a G_f read twice too large) does not
   fail by 1.2 sigma_LEFM: tried by hand (Material/Fracture energy = 16
   against the prediction for 8, End time 1.2 t_1), this check fails.
2. paper mode with the same strength (r0 of the law, 1.02655) on a mesh of
   twice the cell size (h = 0.18 mm, which 'fracture energy' mode refuses):
   its energy grows with the bond length (doc/theory.md section 10), to
   about 2 x 9.4 J/m^2 here, so it fails far above sigma_LEFM (1.28
   sigma_LEFM measured with the run taken to 1.3 sigma_LEFM; here: not by
   1.15), outside the 15 %. On the 0.09 mm mesh the paper law's plane
   energy, 9.4 J/m^2, happens to equal the law's G_f / phi, and it would
   pass (1.194 against 1.188 on the validation plate): the check needs the
   other mesh.
"""
import csv
import math
import os

from common import arguments, run, check, finish

args = arguments()
E, nu, G_f = 72e9, 0.2, 8.0
l_ch = 1e-3
a, b, H, T = 2e-3, 5e-3, 10e-3, 0.3e-3
lam = a / b
F = (1 - 0.025 * lam ** 2 + 0.06 * lam ** 4) * math.sqrt(1 / math.cos(math.pi * lam / 2))
sigma_lefm = math.sqrt(E * G_f / (math.pi * a)) / F
t_lefm = 30e-6
rate = sigma_lefm / t_lefm
e_y, e_x = rate / E, -nu * rate / E


def plate(mode, h, out):
    sets = [f"Mesh/Characteristic length={h}",
            f"Mesh/Geometry parameters=crack_half_length = {a}; plate_half_width = {b}; "
            f"plate_half_height = {H}; thickness = {T}; slot_width = 0.1e-3; coarse_size = 0.35e-3; "
            "fine_ahead = 2.5e-3; fine_halfheight = 0.5e-3",
            f"Loads/Traction=3: y: {rate} * t; 2: y: -{rate} * t",
            f"Loads/Initial velocity={e_x} * x; {e_y} * (y - {H}); {e_x} * (z - {T / 2})",
            f"Time/End time={1.15 * t_lefm}", f"Fracture/Thickness={T}",
            f"Fracture/Notch tip={a}, {H}, {T / 2}", "Output/Series interval=50"]
    if mode == "paper":
        sets += ["Material/Fracture model=paper", "Potential/Cut-off=1.02655",
                 "Material/Crack strain=6.99521e-4"]
    s = run(args, "parameters/size_effect_plate.prm", sets, out)
    check(s["end_time_reached"], f"{out}: reached the end time ({s['n_cells']} cells)")
    with open(os.path.join(args.work, out, "crack.csv")) as f:
        rows = list(csv.DictReader(f))
    t = next((float(r["time"]) for r in rows
              if r["front_position"] != "nan" and float(r["front_position"]) >= 1.5 * l_ch), None)
    # None: not failed by 1.15 sigma_LEFM
    return None if t is None else rate * t


fe = plate("fracture energy", 0.09e-3, "fracture_energy")
paper = plate("paper", 0.18e-3, "paper_coarse")
r_fe = None if fe is None else fe / sigma_lefm
r_paper = None if paper is None else paper / sigma_lefm
show = lambda r: "> 1.15 (no run by the end)" if r is None else f"{r:.3f}"
print(f"  sigma_LEFM = {sigma_lefm / 1e6:.3f} MPa (F = {F:.4f}); sigma_f / sigma_LEFM: "
      f"'fracture energy' mode {show(r_fe)}, paper mode on the 0.18 mm mesh {show(r_paper)}")
check(r_fe is not None and abs(r_fe - 1) <= 0.15,
      f"fracture energy mode: sigma_f / sigma_LEFM = {show(r_fe)}, within 15 %")
check(r_paper is None or abs(r_paper - 1) > 0.15,
      f"paper mode on the 0.18 mm mesh: sigma_f / sigma_LEFM = {show(r_paper)}, "
      "outside 15 % (the check tells the laws apart)")
finish()
