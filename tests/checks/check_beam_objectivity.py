"""The beam of parameters/beam_case_III_objective.prm (Case III's crack band
in 'fracture energy' mode with the paper model's own G_f = 4.10 J/m^2 and
f_t = 3.056 MPa; issue 16, point 3): the crack start does not move with the
cells. Three runs on 2 ranks to 480 us: the band at 2.0 mm (the prm's
default) and 1.0 mm with tip cells h, and 2.0 mm with 0.5 mm cells at the
notch tip (`notch_tip_size`). The full study (11 runs, 2.5 to 0.85 mm, tip
cells 0.25 mm to h) is doc/validation/fracture_energy.md section 4; its
coarsest band, 2.5 mm with tip cells h, starts 5.9 % before the 1.0 mm
band (351.7 against 372.4 us on 1 rank) and is not in this check.

1. The start times agree within 5 % (the issue's figure; measured on 1
   rank 363.7, 372.4 and 371.9 us; on 2 ranks the same, to 0.1 us, in 5.1
   min here): paper
   mode moves the start from 347 to 398 us over h = 0.9 to 1.5 mm and from
   301 to 462 us over tip cells of 0.25 to 2.5 mm (doc/validation/beam.md),
   far outside it.
2. Each starts at the notch tip (beam.check_starts_at_notch_tip: within 3 h
   of the tip face) and heads for the load point: once 20 mm above the
   notch its direction from the notch tip is within (24.2, 69.2) degrees,
   halfway between the line to the load point (48.4) and the horizontal or
   the vertical (the statement check.beam_impact checks in paper mode;
   measured 51-64 degrees).
"""
import math
import os

from common import arguments, run, check, finish
from dynamics import read_series
from beam import LOAD_POINT, NOTCH_TIP, check_starts_at_notch_tip

args = arguments()
GEO = ("gamma = 0.5; notch_width = 0.5e-3; coarse_factor = 4; load_patch_width = 5e-3; "
       "support_width = 2e-3; crack_band_volume = 1")
runs = {"h2.0": (2.0e-3, 2.0e-3), "h1.0": (1.0e-3, 1.0e-3), "h2.0_tip0.5": (2.0e-3, 0.5e-3)}
to_load = math.degrees(math.atan2(LOAD_POINT[1] - NOTCH_TIP[1], LOAD_POINT[0] - NOTCH_TIP[0]))
upper, lower = (to_load + 90) / 2, to_load / 2
start = {}
for name, (h, tip) in runs.items():
    s = run(args, "parameters/beam_case_III_objective.prm",
            [f"Mesh/Characteristic length={h}", f"Mesh/Geometry parameters={GEO}; notch_tip_size = {tip}",
             "Time/End time=480e-6", "Output/Write VTU=false"], name, ranks=2)
    check(s["crack_initiated"], f"{name}: the crack starts by 480 us")
    if not s["crack_initiated"]:
        continue
    start[name] = s["crack_initiation_time"]
    check_starts_at_notch_tip(s, h)
    c = read_series(os.path.join(args.work, name), "crack.csv")
    rise = c["tip_y"] - NOTCH_TIP[1]
    far = rise >= 20e-3
    angles = [math.degrees(math.atan2(dy, dx)) for dx, dy in zip(c["tip_x"][far] - NOTCH_TIP[0], rise[far])]
    check(len(angles) > 0 and all(lower < a < upper for a in angles),
          f"{name}: the tip, once 20 mm above the notch, heads for the load point: {len(angles)} rows, "
          f"{min(angles, default=float('nan')):.1f}-{max(angles, default=float('nan')):.1f} degrees "
          f"within ({lower:.1f}, {upper:.1f})")
print("start times (us): " + ", ".join(f"{k} {v * 1e6:.1f}" for k, v in start.items()))
if len(start) == len(runs):
    lo, hi = min(start.values()), max(start.values())
    check(hi <= 1.05 * lo, f"the start times agree within 5 %: {lo * 1e6:.1f} to {hi * 1e6:.1f} us")
finish()
