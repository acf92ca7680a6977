"""Prescribed loads of a dynamic run move their vertices exactly as
prescribed (Loads/Prescribed velocity and Loads/Prescribed displacement on
Mesh/Node sets), read at loaded vertices through Output/Probe points.

Box 0.04 x 0.01 x 0.01 m (8 x 2 x 2 hexahedra), linear potential,
dt = 1e-7 s (the stable estimate is about 1e-6 s), 200 steps to 2e-5 s.

- Node set 'end' (the plane x = 0.04): x velocity v(t) = v1 min(t/t1, 1),
  v1 = 0.5 m/s, t1 = 7.23e-6 s = 72.3 dt. The solver advances a held DoF by
  dt v(t_n + dt/2) (the midpoint rule of the central differences). That is
  exact for a linear v, so before t1 the displacement is exactly
  u(t_n) = v1 t_n^2 / (2 t1); after t1 it is v1 (t_n - t1/2) + delta, where
  delta is the midpoint rule's error on the one step [t_k, t_k+1] that
  contains the kink t1: with tau = t1 - t_k and the midpoint past t1,
  delta = dt v1 - (v1 dt - v1 tau^2 / (2 t1)) = v1 tau^2 / (2 t1)
  (computed in general below; tau = 0.3 dt: 3.1e-11 m, 4e-6 of u, 6e4
  times the tolerance: it must be accounted for). Both are sums of about
  200 terms of relative round-off 1e-16: 1e-12 relative is a safe bound for
  a correct integration. A velocity taken at the step's end or start
  instead of its midpoint is off by v1 dt^2/(2 t1) per step, 1/n relative
  after n steps (1e-2): far outside.
- Node set 'start' (the plane x = 0): y displacement g(t) = d0 sin(w t),
  d0 = 1e-7 m, w = 2e5 rad/s: u(t_n) = g(t_n) to 1e-12 of the amplitude d0
  (not of u itself: the solver's time t_n = t_(n-1) + dt carries a
  round-off of up to n ulp(t)/2, 3e-19 s after 157 steps, which is
  d0 w 3e-19 s = 6e-21 m of u, large relative to u near the zeros of the
  sine but 6e-14 of d0).

Resolution of the file: probes.csv is written with a fixed number of
significant digits (10 today: csv_series.cc). A value printed with d
digits is rounded by up to half a unit in its last place, relative 5e-d to
5e-(d+1); the tolerance is 1e-12 relative plus that rounding, so with 10
digits this check resolves about 5e-10, and 1e-12 itself once the series
carry full precision (check.series_precision asserts that they do).
"""
import math

import numpy as np

from common import arguments, run, check, finish
from dynamics import read_series, printed_digits, half_unit

args = arguments()
L = 0.04
v1, t1 = 0.5, 7.23e-6
d0, w = 1e-7, 2e5
dt, T = 1e-7, 2e-5
s = run(args, None, [
    "Problem/Type=dynamic fracture",
    f"Mesh/Box upper corner={L}, 0.01, 0.01", "Mesh/Box subdivisions=8, 2, 2",
    "Potential/Type=linear",
    f"Mesh/Node sets=end: {L}, 0, 0, {L}, 0.01, 0.01; start: 0, 0, 0, 0, 0.01, 0.01",
    f"Loads/Prescribed velocity=end: x: {v1} * min(t / {t1}, 1)",
    f"Loads/Prescribed displacement=start: y: {d0} * sin({w} * t)",
    f"Time/End time={T}", f"Time/Time step={dt}",
    f"Output/Probe points={L}, 0.005, 0.005; 0, 0.01, 0",
    "Output/Series interval=1", "Output/Write VTU=false", "Output/VTU interval=1000000000"], "ramp")
check(s["end_time_reached"] and s["n_time_steps"] == 200, f"200 steps to {T} s ({s['n_time_steps']})")
p = read_series(args.work + "/ramp", "probes.csv")
n = np.arange(len(p["time"]))
check(len(n) == 201, f"{len(n)} probe rows (201: t = 0 and every step)")
t = n * dt


def V(t):
    """The exact integral of v1 min(t/t1, 1) from 0 to t."""
    return np.where(t <= t1, v1 * t ** 2 / (2 * t1), v1 * (t - t1 / 2))


def v(t):
    return v1 * min(t / t1, 1.0)


# the midpoint rule's error on the step containing t1 (none if t1 is a step)
k = math.floor(t1 / dt)
if abs(t1 / dt - round(t1 / dt)) < 1e-9:
    delta, k = 0.0, round(t1 / dt)
else:
    delta = dt * v((k + 0.5) * dt) - (V(np.array((k + 1) * dt)) - V(np.array(k * dt)))
expected = V(t) + np.where(n >= k + 1, delta, 0.0)
print(f"kink in step {k} -> {k + 1}: delta = {delta:.6e} m "
      f"(closed form v1 tau^2/(2 t1) = {v1 * (t1 - k * dt) ** 2 / (2 * t1):.6e} m)")

for name, col, exact, scale in (("velocity ramp", "p0_ux", expected, np.abs(expected)),
                                ("displacement item", "p1_uy", d0 * np.sin(w * t), d0)):
    u = p[col]
    digits = printed_digits(p, col)
    tol = 1e-12 * scale + half_unit(u, digits)
    err = np.abs(u - exact)
    worst = int(np.argmax(err / np.maximum(tol, 1e-300)))
    check((err <= tol).all(),
          f"{name}: |u - exact| <= 1e-12 {'|u|' if col == 'p0_ux' else 'd0'} + half a unit of the {digits} printed digits at all "
          f"{len(u)} rows (worst row {worst}: error {err[worst]:.3e} m, tolerance {tol[worst]:.3e} m)")
# the kink correction is resolved: without it the check would fail
after = n >= k + 1
u = p["p0_ux"]
check((np.abs(u - V(t))[after] > 10 * (1e-12 * np.abs(u) + half_unit(u, printed_digits(p, "p0_ux")))[after]).all(),
      f"the kink step's delta = {delta:.3e} m is resolved by the data (> 10 x the tolerance after t1)")
# the other vertices of the set move with the probe: the probe is a loaded vertex
check(abs(p["p0_ux"][-1] - expected[-1]) <= 1e-9 * expected[-1], "the probe sits on the loaded set")
finish()
