"""The stable-step watch through fragment collisions (issue 15 point 2,
validation label): the H = 20 mm slab at 2.9 MPa of Section 7.3
(parameters/slab_H20_2.9MPa.prm, the paper's mesh, 150k cells, 2 ranks) to
120 us, well past its branching, where fragments recoil into each other.

The watch before it kept the steps between its checks (every 20 steps);
issue 15 reports this run stopping near 90 us on an AVX2 machine then (on the
AVX-512 machine of this test's session it reached 120 us with 5 reductions,
each keeping the steps before it). Here:
1. the run reaches 120 us;
2. the step was reduced where the bound fell, every reduction undid the step
   that failed, and the periodic backstop found no unstable state the
   per-step test had passed;
3. the energy balance closes: |K + U - K0 - U0 - W_ext| <= 1e-3 W_ext on every
   row once W_ext exceeds 1e-3 of its final value (the criterion and its
   derivation of check_energy_balance.py: Verlet's shadow energy is 3 dt^2 /
   (8 t^2) of W during a ramp, dt^2 / (8 t1 t) after it; here dt / t < 2e-3
   from those rows on). summary.json's max_energy_residual_relative is not
   used: its first rows divide by a W_ext of 1e-9 J (measured 6.7e-3 there,
   5e-5 on these rows).
"""
import numpy as np

from common import arguments, run, check, finish
from dynamics import read_series

args = arguments()
T = 120e-6
s = run(args, "parameters/slab_H20_2.9MPa.prm",
        [f"Time/End time={T}", "Output/Write VTU=false"], "slab", ranks=2)
print(f"{s['n_time_steps']} steps, time step {s['time_step']:.4e} s, min {s['min_time_step']:.4e} s; "
      f"{s['n_time_step_reductions']} reductions, {s['n_steps_rolled_back']} rolled back, "
      f"{s['n_stability_checks']} full checks, {s['n_stability_trips']} trips, "
      f"{s['n_stability_backstop_finds']} backstop finds")
check(s["end_time_reached"], f"reached {T} s (stop reason: '{s['stop_reason']}')")
check(s["n_time_step_reductions"] > 0 and s["n_steps_rolled_back"] == s["n_time_step_reductions"],
      "the step was reduced, and every reduction undid the step that failed")
check(s["n_stability_backstop_finds"] == 0, "the backstop found no unstable state the per-step test passed")
check(s["first_branch_time"] is not None, f"the crack branched (at {s['first_branch_time']} s)")
e = read_series(args.work + "/slab", "energy.csv")
W, r = e["external_work"], e["residual"]
rows = W >= 1e-3 * W[-1]
ratio = np.abs(r[rows]) / W[rows]
check(W[-1] > 0 and ratio.max() <= 1e-3,
      f"|residual| <= 1e-3 W_ext on all {rows.sum()} rows with W_ext >= 1e-3 W_final "
      f"(largest {ratio.max():.3e} at t = {e['time'][rows][int(np.argmax(ratio))]:.4e} s, "
      f"{ratio[-1]:.3e} at the end)")
finish()
