"""parameters/beam_case_III_objective.prm: the crack band of beam.geo
(crack_band_volume = 1) is material id 2, in 'fracture energy' mode with
the paper model's own G_f = 4.10 J/m^2 and f_t = 3.056 MPa, the rest of the
beam material id 1 in paper mode (issue 16, point 3; the mesh study is
doc/validation/fracture_energy.md section 4).

1. At 3.0 mm the band's cells are too large for that G_f and f_t (a cell's
   bonds would take more than 10 % over G_f: doc/theory.md section 10; 23 %
   measured): refused with exit 1 before the first step, naming material
   id 2, its entries and the bond length allowed; summary.json says
   'failed' with that error. (2.5 mm, the coarsest mesh of the issue's
   study, is accepted: its worst cell takes 8.1 % more.)
2. At the prm's own 2.0 mm it sets up and steps: the mesh has material ids
   1 and 2 (Gmsh's physical volumes), the run logs the law it made of id
   2's G_f and f_t, how many of the band's bonds soften from the peak
   itself (longer than l_t = 2.45 mm: measured 17,391 of 33,493) and how
   many are held at the stretch floor (longer than l_f = 4.25 mm: 2), and
   no cell takes more than 10 % over G_f (measured 0.14 %). The bonds
   softening from the peak must be there: without them (the law's first
   form) the band was refused above 1.4 mm.
"""
import json
import os
import re
import subprocess
import sys

from common import arguments, check, finish

args = arguments()
prm = os.path.join(args.source, "parameters/beam_case_III_objective.prm")

out = os.path.join(args.work, "coarse")
r = subprocess.run([args.clbc, prm, "--set", "Mesh/Characteristic length=3.0e-3",
                    "--set", f"Output/Directory={out}"], capture_output=True, text=True, cwd=args.work)
sys.stdout.write(r.stdout + r.stderr)
check(r.returncode == 1, f"h = 3.0 mm: exit {r.returncode} (1: refused)")
for words in ("too coarse", "material id 2", "'Fracture energy' = 4.1", "'Tensile strength' = 3.056e+06",
              "at most"):
    check(words in r.stderr, f"h = 3.0 mm: the message says '{words}'")
f = json.load(open(os.path.join(out, "summary.json")))
check(f["status"] == "failed" and "too coarse" in f.get("error", ""),
      f"h = 3.0 mm: summary.json status '{f['status']}' with the error")

out = os.path.join(args.work, "default")
r = subprocess.run([args.clbc, prm, "--set", "Time/End time=0.5e-6", "--set", "Output/Write VTU=false",
                    "--set", f"Output/Directory={out}"], capture_output=True, text=True, cwd=args.work)
sys.stdout.write(r.stdout + r.stderr)
check(r.returncode == 0, f"h = 2.0 mm: exit {r.returncode}")
s = json.load(open(os.path.join(out, "summary.json")))
check(s["end_time_reached"], "h = 2.0 mm: reached the end time")
check(s["material_ids"] == [1, 2], f"material ids {s['material_ids']} (the band is 2)")
log = r.stdout
m = re.search(r"material id 2, fracture energy law.*?\n.*?\((\d+) of (\d+) over ([0-9.e+-]+) m soften faster "
              r"from the peak\); (\d+) are longer.*?([0-9.e+-]+) % at most", log, re.S)
check(m is not None, "the log states id 2's law, its bonds softening from the peak and those held at the floor")
if m:
    peak, bonds, l_t, held, worst = (int(m.group(1)), int(m.group(2)), float(m.group(3)), int(m.group(4)),
                                     float(m.group(5)))
    check(0.1 * bonds < peak < 0.9 * bonds,
          f"{peak} of {bonds} band bonds (over l_t = {l_t * 1e3:.2f} mm) soften from the peak")
    check(held < 0.01 * bonds and worst <= 10.,
          f"{held} band bonds held at the floor, the worst cell {worst:.2f} % over G_f (<= 10)")
finish()
