"""The issue's acceptance of the notched beam (paper Section 7.1) at the
paper's mesh size: parameters/beam_case_III.prm with Mesh/Characteristic
length = 1.15 mm (207,961 cells; the paper: 210,653), 2 ranks, run to 440 us.

- The first over-stretched cells appear by 440 us and not before 330 us, the
  issue's window about the paper's 363 us (measured: 367.0 us). The start
  time depends on the cells at the notch tip, which are of the mesh size h
  here (doc/validation/beam.md has the study: 462, 422, 398 and 367 us at
  h = 2.5, 2, 1.5 and 1.15 mm; 322 us with 0.5 mm cells at the tip).
- They appear at the notch tip, within 3 h of the tip face
  (beam.check_starts_at_notch_tip says why 3 h).
- The paper's dt = 0.05 us is within 0.9 of clbc's stable estimate at the
  start (doc/cookbooks/beam.md; with cells of the notch width at the tip it
  is not: 0.9 x 0.048 us).
"""
from common import arguments, run, check, finish
from beam import check_starts_at_notch_tip

args = arguments()
h = 1.15e-3

s = run(args, "parameters/beam_case_III.prm",
        ["Output/Write VTU=false", f"Mesh/Characteristic length={h}", "Time/End time=440e-6"],
        "case_III_paper_mesh", ranks=2)
check(180e3 < s["n_cells"] < 240e3, f"{s['n_cells']} cells, the paper's mesh size (210,653)")
check(s["crack_initiated"], "Case III: the crack starts by 440 us")
if s["crack_initiated"]:
    t = s["crack_initiation_time"]
    check(330e-6 <= t <= 440e-6, f"it starts at {t * 1e6:.1f} us, within 330-440 us (paper: 363)")
    check_starts_at_notch_tip(s, h)
dt0 = s["stable_time_step_initial"]
check(0.9 * dt0 >= 0.05e-6,
      f"the paper's dt = 0.05 us is within 0.9 of the stable estimate {dt0 * 1e6:.4f} us")
finish()
