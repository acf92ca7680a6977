"""The notched beam under impact of the paper's Section 7.1
(parameters/beam_case_{I,II,III}.prm, doc/validation/beam.md) on the prm
files' own coarse mesh (h = 2.5 mm everywhere on the crack path, the notch
tip included; 22,246 cells), 2 ranks. The statements checked are the paper's,
with bounds from the set-up (the start time itself at the paper's mesh size:
check_beam_initiation.py):

1. Case III to 600 us (the prm as it is):
   - the crack starts at the notch tip, within 3 h of the tip face
     (beam.check_starts_at_notch_tip says why 3 h);
   - it runs towards the load point (mixed mode), not straight up (mode I):
     it gets 20 mm above the notch by 600 us, and whenever the tip is 20 mm
     or more above it, its direction from the notch tip is nearer the line
     to the load point (48.4 degrees from the x axis) than the vertical (90),
     i.e. below 69.2 degrees, and above the horizontal half of that angle
     (24.2). The crack leaves the notch in mode I and turns over its first
     10-15 mm (seen from the notch tip up to 70-72 degrees there, on the
     2.5 mm and the 1.15 mm mesh alike), so the direction is judged from
     20 mm on, a third of the way to the top face. And the tip is the
     crack's (no facet far from it): between two rows of crack.csv it moves
     at most c_R dt plus 4 h (10 mm): a new facet may appear up to two cells
     ahead of the front, and cells have edges up to 2 h (the largest jump
     measured is 6.8 mm), so a facet appearing elsewhere, e.g. under the
     load patch, fails;
   - the mean apparent crack speed is below the paper's 0.35 c_R;
   - the energy balance holds through the fracture (the lattice is
     conservative: cut bonds store their energy, none is lost): residual
     below 1e-3 of the external work, the issue's bound for elastic runs
     (measured: 6e-5; a lost or doubled term of the balance is of the order of
     the kinetic or strain energy, 0.2-0.8 of the work).
2. The paper's ordering of the start times (only initiation is needed, so
   Cases I and II stop at Case III's start time: one that has not started
   by then fails): a larger eps_t starts later (Case I before Case II, same
   E) and a larger E earlier (Case II before Case III, same eps_t and r0).
"""
import math
import os

import numpy as np

from common import arguments, run, check, finish
from dynamics import read_series
from beam import LOAD_POINT, NOTCH_TIP, check_starts_at_notch_tip

args = arguments()
h = 2.5e-3  # the prm's Mesh/Characteristic length
quiet = ["Output/Write VTU=false"]

s3 = run(args, "parameters/beam_case_III.prm", quiet, "case_III", ranks=2)
check(s3["crack_initiated"], "Case III: the crack starts by 600 us")
if s3["crack_initiated"]:
    check_starts_at_notch_tip(s3, h)

    c = read_series(os.path.join(args.work, "case_III"), "crack.csv")
    c_r = s3["rayleigh_wave_speed"]
    to_load = math.degrees(math.atan2(LOAD_POINT[1] - NOTCH_TIP[1], LOAD_POINT[0] - NOTCH_TIP[0]))
    upper, lower = (to_load + 90) / 2, to_load / 2
    rise = c["tip_y"] - NOTCH_TIP[1]
    far = rise >= 20e-3
    angles = [math.degrees(math.atan2(dy, dx))
              for dx, dy in zip(c["tip_x"][far] - NOTCH_TIP[0], rise[far])]
    check(len(angles) > 0 and all(lower < a < upper for a in angles),
          f"the tip, once 20 mm above the notch, heads for the load point: {len(angles)} rows, "
          f"directions {min(angles, default=float('nan')):.1f}-{max(angles, default=float('nan')):.1f} "
          f"degrees, within ({lower:.1f}, {upper:.1f}); the load point is at {to_load:.1f}")
    ok = np.isfinite(c["tip_x"]) & np.isfinite(c["tip_y"])
    t, tx, ty = c["time"][ok], c["tip_x"][ok], c["tip_y"][ok]
    jump = (np.hypot(np.diff(tx), np.diff(ty)) - c_r * np.diff(t)) if len(t) > 1 else np.zeros(1)
    check(jump.max() <= 4 * h,
          f"the tip moves continuously: at most {jump.max() * 1e3:.1f} mm beyond c_R dt between rows "
          f"(<= {4 * h * 1e3:.1f})")
    check(np.nanmax(rise) >= 20e-3, f"the tip rises {np.nanmax(rise) * 1e3:.1f} mm above the notch by 600 us (>= 20)")
    v = s3["mean_crack_speed_over_rayleigh"]
    check(0 < v < 0.35, f"mean crack speed {v:.3f} c_R (paper: below 0.35 c_R)")
    r = s3["max_energy_residual_relative"]
    check(r < 1e-3, f"energy balance residual {r:.2e} of the external work (< 1e-3)")

start = {"III": s3["crack_initiation_time"] if s3["crack_initiated"] else math.inf}
end = min(start["III"], 600e-6)
for case in ("I", "II"):
    s = run(args, f"parameters/beam_case_{case}.prm", quiet + [f"Time/End time={end:.6e}"],
            f"case_{case}", ranks=2)
    start[case] = s["crack_initiation_time"] if s["crack_initiated"] else math.inf
print("start times (us): " + ", ".join(f"{k} {v * 1e6:.1f}" for k, v in start.items()))
check(start["I"] < start["II"],
      f"a larger eps_t starts later: Case I {start['I'] * 1e6:.1f} us before Case II {start['II'] * 1e6:.1f} us")
check(start["II"] < start["III"],
      f"a larger E starts earlier: Case II {start['II'] * 1e6:.1f} us before Case III {start['III'] * 1e6:.1f} us")
finish()
