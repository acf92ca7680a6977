"""The issue's acceptance of the notched beam (paper Section 7.1): Case III
(parameters/beam_case_III.prm) starts its crack within 330-440 us, the
issue's window about the paper's 363 us, at the notch tip, with the paper's
dt = 0.05 us within 0.9 of clbc's stable estimate. Two meshes:

--mesh paper (validation, ctest -L validation): the paper's mesh size,
  Mesh/Characteristic length = 1.15 mm (207,961 cells; the paper: 210,653),
  2 ranks, to 440 us (measured: 367.0 us).
--mesh coarse (the default suite): the prm's coarse 2.5 mm mesh with cells of
  the paper's size at the notch tip (notch_tip_size = 1.15 mm, about 10x fewer
  cells). The start time is a function of the cells at the notch tip, not of
  the mesh size elsewhere (doc/validation/beam.md: with 0.5 mm tip cells
  321-323 us on the 2.5, 1.5 and 1.15 mm meshes; 462, 422, 398, 367 us with
  tip cells of h = 2.5, 2, 1.5, 1.15 mm), so the same window applies.

- The first over-stretched cells appear by 440 us and not before 330 us.
- They appear at the notch tip, within 3 h of the tip face, h the size of the
  cells there (beam.check_starts_at_notch_tip says why 3 h).
- The paper's dt = 0.05 us is within 0.9 of clbc's stable estimate at the
  start (doc/cookbooks/beam.md; with cells of the notch width at the tip it
  is not: 0.9 x 0.048 us). The estimate is set by the smallest cells, those
  at the tip on both meshes.
"""
import os
import re

from common import arguments, run, check, finish
from beam import check_starts_at_notch_tip

args = arguments(lambda p: p.add_argument("--mesh", choices=("paper", "coarse"), required=True))
prm = "parameters/beam_case_III.prm"
h_tip = 1.15e-3  # the paper's mesh size: of the cells at the notch tip on both meshes
if args.mesh == "paper":
    sets, cells = [f"Mesh/Characteristic length={h_tip}"], (180e3, 240e3)
else:
    # the prm's own geometry parameters (its entry, continuation lines
    # joined) and its 2.5 mm, with the tip cells of the paper's size
    with open(os.path.join(args.source, prm)) as f:
        text = f.read().replace("\\\n", " ")
    geometry = re.search(r"^\s*set Geometry parameters\s*=\s*(.*)$", text, re.M).group(1).strip()
    # more cells than the plain 2.5 mm mesh (22,246), fewer than a quarter
    # of the paper's: a case at least 4x cheaper
    sets, cells = [f"Mesh/Geometry parameters={geometry}; notch_tip_size = {h_tip}"], (22246, 52e3)

s = run(args, prm, ["Output/Write VTU=false", "Time/End time=440e-6"] + sets,
        f"case_III_{args.mesh}", ranks=2)
check(cells[0] < s["n_cells"] < cells[1], f"{s['n_cells']} cells, within {cells[0]:.0f}-{cells[1]:.0f}")
check(s["crack_initiated"], "Case III: the crack starts by 440 us")
if s["crack_initiated"]:
    t = s["crack_initiation_time"]
    check(330e-6 <= t <= 440e-6, f"it starts at {t * 1e6:.1f} us, within 330-440 us (paper: 363)")
    check_starts_at_notch_tip(s, h_tip)
dt0 = s["stable_time_step_initial"]
check(0.9 * dt0 >= 0.05e-6,
      f"the paper's dt = 0.05 us is within 0.9 of the stable estimate {dt0 * 1e6:.4f} us")
finish()
