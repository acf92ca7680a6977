"""A dynamic run stopped early by the stability check (the stable time step
fell below the time step: fragments collide, bonds stiffen in compression)
still writes the energy of its last state: its last energy.csv row and the
summary's final energies equal those of the same state reached by a run
that ends at that step.

The run is check.mpi_dynamics' breaking bar (serial), continued to 30 us
with dt = 0.12 us: after the separation the fragments' compression sets off
the stability check at step 200 (a multiple of 'Time/Stability check
interval' = 20), which is not a series step with 'Output/Series
interval' = 7. The reference run has the same time step (checked bitwise:
End time / steps gives the same double) and ends at that step with a series
row on every step. The strain energy is post-processing (it never feeds the
forces, and the force loop with and without the energy gives the same
forces: K and W_ext of the two runs agree bitwise), so both runs follow the
same trajectory bit for bit, and the last rows must agree: we allow 1e-12
relative (of |W_ext| for the residual).
An energy row of a step whose strain energy was never evaluated shows U = 0
and a residual of about -U (70 % of W_ext here).
"""
import json
import os
import subprocess
import sys

from common import arguments, run, check, finish
from dynamics import read_series

args = arguments()
base = [
    "Problem/Type=dynamic fracture",
    "Mesh/Box upper corner=0.04, 0.01, 0.01", "Mesh/Box subdivisions=16, 4, 4",
    "Material/Young modulus=50e9", "Material/Poisson ratio=0.2", "Material/Density=2400",
    "Material/Crack strain=1.3e-4", "Potential/Type=nonlinear", "Potential/Cut-off=1.0114",
    "Loads/Prescribed velocity=0: x: -0.5 * min(t / 2e-6, 1); 1: x: 0.5 * min(t / 2e-6, 1)",
    "Time/Time step=1.2e-7", "Time/Stability check interval=20", "Time/Adapt time step=false",
    "Fracture/Thickness=0.01", "Fracture/Notch tip=0.02, 0.005, 0.005",
    "Output/Write VTU=false", "Output/VTU interval=1000000000"]
# clbc exits with 2 when a run stops before its end time
a = run(args, None, base + ["Time/End time=3e-5", "Output/Series interval=7"], "stopped", expect_exit=2)
n, dt = a["n_time_steps"], a["time_step"]
check(not a["end_time_reached"] and "stable time step" in a["stop_reason"] and n % 7 != 0,
      f"stopped by the stability check at step {n} (not a series step)")
T = n * dt
check(T / n == dt, f"the reference run's End time {T!r} s / {n} gives the same time step {dt!r} s")
# the reference may itself stop at its last step (the same state meets the
# same check): exit 0 or 2
cmd = [args.clbc]
for item in base + [f"Time/End time={T!r}", "Output/Series interval=1",
                    "Output/Directory=" + os.path.join(args.work, "reference")]:
    cmd += ["--set", item]
r = subprocess.run(cmd, capture_output=True, text=True, cwd=args.work)
sys.stdout.write(r.stdout)
sys.stderr.write(r.stderr)
check(r.returncode in (0, 2), f"reference run exited with {r.returncode} (0, or 2 if it stops at the same step)")
with open(os.path.join(args.work, "reference", "summary.json")) as f:
    b = json.load(f)
check(b["n_time_steps"] == n, f"reference run ends at step {b['n_time_steps']} ({n})")
ea = read_series(os.path.join(args.work, "stopped"), "energy.csv")
eb = read_series(os.path.join(args.work, "reference"), "energy.csv")
# the time is a sum of steps (the reference's last step ends exactly at its
# end time): equal to round-off
check(abs(ea["time"][-1] - eb["time"][-1]) <= 1e-12 * eb["time"][-1],
      f"last rows at t = {ea['time'][-1]:.17e} and {eb['time'][-1]:.17e} s")
scale = abs(eb["external_work"][-1])
for c in ("kinetic", "strain", "external_work", "residual"):
    ref = eb[c][-1]
    # bitwise equal doubles print the same digits: no rounding allowance
    tol = 1e-12 * (scale if c == "residual" else abs(ref))
    check(abs(ea[c][-1] - ref) <= tol,
          f"last energy.csv row, {c}: stopped run {ea[c][-1]:.10e} vs reference {ref:.10e} J")
for k in ("final_kinetic_energy", "final_strain_energy", "final_external_work"):
    check(abs(a[k] - b[k]) <= 1e-12 * abs(b[k]), f"summary {k}: stopped run {a[k]:.12e} vs reference {b[k]:.12e} J")
finish()
