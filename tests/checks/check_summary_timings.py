"""summary.json's ns_per_cell_step on a run of a few steps with field output
at every step, where the output is most of the loop: it once came out
negative (-2.58e3), since the initial and final VTU output, outside the time
loop, was taken off the loop's time. It is now the whole time loop but the
field output and checkpoints written in it, so it must be positive and hold
the parts timed inside the loop (timings_rank0: forces, crack bookkeeping,
series output). On 1 and on 2 ranks; the CSV series must end in whole rows.
"""
import os

from common import arguments, run, check, finish

args = arguments()
STEPS = 6
SETS = [
    "Problem/Type=dynamic fracture", "Mesh/Box subdivisions=8, 4, 4",
    "Potential/Type=nonlinear", "Loads/Initial velocity=1e-2 * (x - 0.5); 0; 0",
    "Time/Time step=1e-7", f"Time/End time={STEPS * 1e-7!r}",
    "Output/Series interval=1", "Output/Progress interval=0", "Output/Write VTU=true",
    "Output/VTU interval=1", "Fracture/Check interval=1"]
for ranks in (1, 2):
    name = f"np{ranks}"
    s = run(args, None, SETS, name, ranks=ranks)
    steps, cells = s["n_time_steps"], s["n_cells"]
    t = s["timings_rank0"]
    ns = s["ns_per_cell_step"]
    per_cell_step = 1e9 * ranks / (cells * steps)  # s on rank 0 -> ns per cell-step and core
    check(steps == STEPS, f"{name}: {steps} steps ({STEPS})")
    check(s["n_vtu_outputs"] == STEPS + 1, f"{name}: {s['n_vtu_outputs']} VTU records ({STEPS + 1})")
    check(ns > 0, f"{name}: ns_per_cell_step {ns:.4g} > 0")
    check(abs(ns - s["stepping_wall_time_s"] * per_cell_step) <= 1e-9 * ns,
          f"{name}: ns_per_cell_step is stepping_wall_time_s x ranks / (cells x steps)")
    slack = 1 + 1e-9  # rounding of the sums
    forces = t["forces_s"] * per_cell_step
    check(forces > 0 and forces <= ns * slack,
          f"{name}: the forces' share {forces:.4g} ns is in ns_per_cell_step {ns:.4g}")
    parts = t["forces_s"] + t["fracture_s"] + t["series_output_s"]
    check(parts <= s["stepping_wall_time_s"] * slack,
          f"{name}: forces + crack bookkeeping + series output {parts:.4g} s "
          f"<= stepping {s['stepping_wall_time_s']:.4g} s")
    check(t["fracture_s"] > 0 and t["series_output_s"] > 0,
          f"{name}: fracture_s {t['fracture_s']:.3g} s and series_output_s {t['series_output_s']:.3g} s timed")
    check(s["stepping_wall_time_s"] <= t["loop_s"] * slack,
          f"{name}: stepping {s['stepping_wall_time_s']:.4g} s <= loop {t['loop_s']:.4g} s")
    for csv in ("energy.csv", "crack.csv"):
        with open(os.path.join(args.work, name, csv)) as f:
            text = f.read()
        lines = text.split("\n")
        width = len(lines[0].split(","))
        check(text.endswith("\n") and len(lines) == STEPS + 3
              and all(len(l.split(",")) == width for l in lines[:-1]),
              f"{name}: {csv}: a header and {STEPS + 1} whole rows")
finish()
