"""The issue's acceptance of the notched beam (paper Section 7.1) at the
paper's mesh size: parameters/beam_case_III.prm with Mesh/Characteristic
length = 1.15 mm (207,961 cells; the paper: 210,653), 2 ranks, run to 440 us.

- The first over-stretched cells appear by 440 us and not before 330 us, the
  issue's window about the paper's 363 us (measured: 367.0 us). The start
  time depends on the cells at the notch tip, which are of the mesh size h
  here (doc/validation/beam.md has the study: 462, 422, 398 and 367 us at
  h = 2.5, 2, 1.5 and 1.15 mm; 322 us with 0.5 mm cells at the tip).
- They appear at the notch tip: crack_initiation_position, the centroid of
  the facets found at the first check, lies within 3 h of the tip face
  (0.5 mm wide at x = 63.5 mm, y = 19.05 mm): those cells touch the face,
  cells there have edges up to 2 h (measured: 2.0 h), and 3 h leaves room for
  a few of them; the supports and the load patch are 50 mm or more away.
- The paper's dt = 0.05 us is within 0.9 of clbc's stable estimate at the
  start (doc/cookbooks/beam.md; with cells of the notch width at the tip it
  is not: 0.9 x 0.048 us).
"""
from common import arguments, run, check, finish

args = arguments()
h = 1.15e-3
notch_width = 0.5e-3
notch_tip = (0.0635, 0.01905)

s = run(args, "parameters/beam_case_III.prm",
        ["Output/Write VTU=false", f"Mesh/Characteristic length={h}", "Time/End time=440e-6"],
        "case_III_paper_mesh", ranks=2)
check(180e3 < s["n_cells"] < 240e3, f"{s['n_cells']} cells, the paper's mesh size (210,653)")
check(s["crack_initiated"], "Case III: the crack starts by 440 us")
if s["crack_initiated"]:
    t = s["crack_initiation_time"]
    check(330e-6 <= t <= 440e-6, f"it starts at {t * 1e6:.1f} us, within 330-440 us (paper: 363)")
    x, y, _ = s["crack_initiation_position"]
    check(abs(x - notch_tip[0]) <= notch_width / 2 + 3 * h and abs(y - notch_tip[1]) <= 3 * h,
          f"at the notch tip: ({x * 1e3:.2f}, {y * 1e3:.2f}) mm, the tip at (63.5, 19.05) mm")
dt0 = s["stable_time_step_initial"]
check(0.9 * dt0 >= 0.05e-6,
      f"the paper's dt = 0.05 us is within 0.9 of the stable estimate {dt0 * 1e6:.4f} us")
finish()
