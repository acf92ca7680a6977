"""A dynamic run that breaks gives the serial answer on 2 MPI ranks:
energy.csv, crack.csv and probes.csv row by row, and summary.json.

The run: bar 0.04 x 0.01 x 0.01 m (16 x 4 x 4 hexahedra, 1280 cells),
fracture Case I (E = 50 GPa, r0 = 1.0114, eps_t = 1.3e-4), both end faces
pulled apart at v(t) = 0.5 min(t / 2 us, 1) m/s, dt = 0.12 us fixed (half
the stable estimate), to 22.8 us (190 steps). Each end sends a tension wave
of strain v/c = 1.0e-4, below the peak strain 1.3e-4; where the waves cross
the strain doubles, the lattice softens past its peak and the bar breaks
(initiation at 21.2 us, two full cross-sections, 2e-4 m^2). crack_initiated
must be true on both.

Why the two runs are not bitwise equal, and how far apart they may be.
Each nodal force is a sum over the cells around the node; the 2-rank run
adds them in another order (its own Cuthill-McKee numbering, and the ghost
contributions added after the owner's own in the compress at the partition
boundary), and K, U, W are MPI sums in another order. Each step thus
perturbs the forces by a relative few x 1e-16.
- Elastic part, before the two wave fronts meet (t < L / (2 x 5000 m/s)
  = 4 us, 5000 m/s above this lattice's bar speed sqrt(1.11 E / rho) =
  4.8e3 m/s): the strain is at most v/c = 1.0e-4 < 1.3e-4 everywhere, the
  tangent is positive, and the perturbations of a stable system add up at
  most linearly: n x (about 10 terms) x 1.1e-16 = 4e-14 after n = 33 steps.
  We allow 1e-12 relative (measured: <= 3e-15).
- After the fronts meet, softening cells have a negative tangent: the
  difference grows like exp(gamma t), gamma = sqrt(|k_t| / m). Measured
  here through summary.json (17 digits) at end times 2.4 ... 24 us:
  1e-15 up to 12 us, 1e-14 at 14.4 us, 1e-13 at 16.8 us, 8e-13 at 20.4 us
  (gamma about 0.1 per step), 2e-12 to 6e-12 after the separation, where the
  fragments are elastic again and the growth stops. We allow 1e-8: three
  more decades of amplification (30 more softening steps at the measured
  rate) for another mesh or partition, while a real parallel error (a ghost
  force lost or counted twice, a probe read from the wrong owner, a rank's
  work or kinetic energy missing from a sum) is 1e-3 to O(1) at once.
- The crack: the cell test (3 bonds past 1 + 10 eps_t) runs every
  'Fracture/Check interval' = 5 steps; a difference of 1e-8 moves a stretch
  across the threshold only if it is that close to it at a check, so the
  initiation times must agree to within the check interval (5 dt), and the
  crack area, the number of over-stretched cells (exactly), the crack speed
  and the tip's reach along 'Fracture/Tip direction' (tip_y) of every row
  must equal the other run's within that shift (to 1e-12 of the column's
  scale: the same facets, summed in another order). tip_x and tip_z are not
  compared: the tip is the facet of largest reach, and many facets of this
  regular mesh tie, so which of them is reported may depend on the order.
Comparisons are relative to the column's scale (the largest |value| of
the column; for the probes the largest |u| of the probe, since the lateral
displacements on the axis are round-off zeros of 1e-18 m; for the residual
the largest |W_ext|).

Resolution of the files: the CSV series are printed with 10 significant
digits (check.series_precision), so two values equal to 1e-15 may still
print one unit apart in the last digit; every row comparison adds one unit
in the last printed place to its tolerance. The elastic 1e-12 is therefore
asserted at full precision through summary.json (a run stopped at 3.6 us,
K, U and W_ext to 17 digits), and the CSV rows resolve about 1e-10 of
their values until the series carry full precision.
"""
import os

import numpy as np

from common import arguments, run, check, finish
from dynamics import read_series, printed_digits, half_unit

args = arguments()
L, v1, t1, dt = 0.04, 0.5, 2e-6, 1.2e-7
t_meet = L / (2 * 5000.0)
check_interval = 5
base = [
    "Problem/Type=dynamic fracture",
    f"Mesh/Box upper corner={L}, 0.01, 0.01", "Mesh/Box subdivisions=16, 4, 4",
    "Material/Young modulus=50e9", "Material/Poisson ratio=0.2", "Material/Density=2400",
    "Material/Crack strain=1.3e-4", "Potential/Type=nonlinear", "Potential/Cut-off=1.0114",
    f"Loads/Prescribed velocity=0: x: -{v1} * min(t / {t1}, 1); 1: x: {v1} * min(t / {t1}, 1)",
    f"Time/Time step={dt}",
    "Fracture/Thickness=0.01", "Fracture/Notch tip=0.02, 0.005, 0.005", "Fracture/Tip direction=0, 1, 0",
    f"Fracture/Check interval={check_interval}",
    "Output/Probe points=0.01, 0.005, 0.005; 0.03, 0.005, 0.005",
    "Output/Series interval=1", "Output/Write VTU=false", "Output/VTU interval=1000000000",
    # progress lines write the CSVs collectively: with a 0.1 ms interval the
    # ranks' clocks disagree at some step; rank 0's must decide (else a hang)
    "Output/Progress interval=1e-4"]


def pair(name, end_time):
    sets = base + [f"Time/End time={end_time}"]
    a = run(args, None, sets, name + "_1")
    b = run(args, None, sets, name + "_2", ranks=2)
    check(a["n_ranks"] == 1 and b["n_ranks"] == 2, f"{name}: ran on 1 and 2 ranks")
    check(a["end_time_reached"] and b["end_time_reached"] and a["n_time_steps"] == b["n_time_steps"],
          f"{name}: both reached {end_time} s in {a['n_time_steps']} steps")
    return a, b


def summary_differences(a, b):
    keys = ("final_kinetic_energy", "final_strain_energy", "final_external_work")
    return {k: abs(a[k] - b[k]) / abs(a[k]) for k in keys}


# 1. the elastic part at full precision
a, b = pair("elastic", 30 * dt)
for k, d in summary_differences(a, b).items():
    check(d <= 1e-12, f"elastic, {a['n_time_steps']} steps (t < {t_meet * 1e6:.1f} us): {k} 1 vs 2 ranks "
                      f"rel {d:.2e} <= 1e-12")

# 2. the whole run through the crack
a, b = pair("crack", 190 * dt)
check(a["crack_initiated"] and b["crack_initiated"], "crack initiated on 1 and 2 ranks")
for k, d in summary_differences(a, b).items():
    check(d <= 1e-8, f"after the crack: {k} 1 vs 2 ranks rel {d:.2e} <= 1e-8")
if a["crack_initiated"] and b["crack_initiated"]:
    dti = abs(a["crack_initiation_time"] - b["crack_initiation_time"])
    check(dti <= check_interval * dt * (1 + 1e-9),
          f"initiation at {a['crack_initiation_time']:.6e} s and {b['crack_initiation_time']:.6e} s "
          f"(within the check interval {check_interval} dt)")
fa, fb = a["final_crack_area"], b["final_crack_area"]
check(abs(fa - fb) <= 1e-12 * abs(fa) and fa > 0, f"final crack area {fa:.16e} vs {fb:.16e} m^2")

d1, d2 = (os.path.join(args.work, n) for n in ("crack_1", "crack_2"))
elastic_rows = None
for name in ("energy.csv", "probes.csv", "crack.csv"):
    A, B = read_series(d1, name), read_series(d2, name)
    ok = len(A["time"]) == len(B["time"]) and np.array_equal(A["time"], B["time"])
    check(ok, f"{name}: the same {len(A['time'])} rows at the same times")
    if not ok:
        continue
    t = A["time"]
    elastic_rows = t < t_meet
    columns = [c for c in A if c not in ("time", "_text")]
    if name == "crack.csv":
        # equal within the check interval: each row matches the other run's
        # value at a row at most check_interval steps away
        # (the tip is NaN until there is a facet: NaN matches NaN)
        for c, rel in (("crack_area", 1e-12), ("n_overstretched_cells", 0.0), ("crack_speed", 1e-12),
                       ("tip_y", 1e-12)):
            scale = np.nanmax(np.abs(A[c])) if np.isfinite(A[c]).any() else 0.0
            digits = printed_digits(A, c)
            bad = 0
            for i in range(len(t)):
                lo, hi = max(0, i - check_interval), min(len(t), i + check_interval + 1)
                if np.isnan(A[c][i]):
                    bad += not np.isnan(B[c][lo:hi]).any()
                    continue
                tol = rel * scale + 2 * half_unit(A[c][i], digits)
                if not (np.abs(B[c][lo:hi] - A[c][i]) <= tol).any():
                    bad += 1
            check(bad == 0, f"crack.csv {c}: every row equals the other run's within {check_interval} steps "
                            f"({bad} rows do not)")
        continue
    for c in columns:
        if name == "probes.csv":
            p = c.split("_")[0]
            scale = max(np.abs(A[k]).max() for k in A if k.startswith(p + "_"))
        elif c == "residual":
            scale = np.abs(A["external_work"]).max()
        else:
            scale = np.abs(A[c]).max()
        digits = min(printed_digits(A, c), printed_digits(B, c))
        rounding = 2 * half_unit(np.maximum(np.abs(A[c]), np.abs(B[c])), digits)
        d = np.abs(A[c] - B[c])
        for rows, rel, label in ((elastic_rows, 1e-12, "elastic rows"), (~elastic_rows, 1e-8, "later rows")):
            if not rows.any():
                continue
            excess = d[rows] - rounding[rows]
            worst = float((d[rows] / scale).max()) if scale > 0 else 0.0
            check((excess <= rel * scale).all(),
                  f"{name} {c}, {label} ({rows.sum()}): max |1 rank - 2 ranks| = {worst:.2e} of the scale "
                  f"{scale:.3e} (tolerance {rel:g} + one unit in the {digits}th digit)")
finish()
