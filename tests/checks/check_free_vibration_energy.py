"""Velocity Verlet (the explicit central differences) keeps the energy of an
elastic free vibration within its O(dt^2) bound for 10^4 steps, without
drift: linear potential, and the nonlinear one at small amplitude.

Box 0.1 x 0.02 x 0.02 m (12 x 3 x 3 hexahedra, 540 cells), no constraints,
initial velocity v0 = (0, V cos(2 pi x / L), 0), V = 1e-3 m/s (strain about
V / c = 5e-7): zero net momentum (each x-plane of the box carries the same
lumped mass, and a cosine over a full period sums to zero), no angular
momentum about the centre (odd x - L/2 times even cosine), u(0) = 0.
dt = s * dt_est with s = 0.5, dt_est = 2 / omega_bound the solver's own
stable estimate (omega_bound >= omega_max, so omega_max dt <= 2 s).

The bound. Linear lumped-mass system, modes j (M-orthonormal, frequencies
omega_j). For x'' = -omega^2 x velocity Verlet conserves exactly
Q = v^2/2 + (1 - (omega dt)^2/4) omega^2 x^2/2, so the true energy
E = K + U = Q + (omega dt)^2/4 U. With u(0) = 0 every mode starts with
E_j(0) = Q_j, hence
    E_n - E_0 = sum_j (omega_j dt)^2 / 4 * U_j(n) >= 0,
    U_j(n) <= Q_j / (1 - (omega_j dt)^2/4) = Q_j / (1 - s^2) at worst,
and with w_j = Q_j / E_0 (the share of mode j in v0: sum w_j = 1) and
sum_j w_j omega_j^2 = R, the Rayleigh quotient v0.K.v0 / v0.M.v0:
    0 <= (E_n - E_0)/E_0 <= B = dt^2 R / (4 (1 - s^2)).
R is measured, not assumed: a one-step run with the displacement field
u = eps v0/V held on every vertex (eps = 1e-8 m) gives U(eps v0/V) =
eps^2 v0.K.v0 / (2 V^2) in its first energy row, the main run gives
K0 = v0.M.v0/2. (dt^2 R / 4 is the brief's (omega dt)^2/4 with the
excited omega, not omega_max: (omega_max dt)^2/4 <= s^2 would be useless.)
We assert |E_n - E_0| / E_0 <= B at every step.

No drift. Mode j moves as x_j = A sin(theta_j n), sin(theta_j/2) =
omega_j dt / 2, so U_j(n) = U_j,max sin^2(theta_j n): the mean of sin^2 over
N consecutive steps is 1/2 within 1/(2 N sin theta_j), sin theta_j =
omega_j dt sqrt(1 - (omega_j dt/2)^2). Two windows of N = 1000 steps then
differ by at most
    D = sum_j w_j omega_j dt / (4 N (1 - s^2)^(3/2))
      <= dt sqrt(R) / (4 N (1 - s^2)^(3/2))        (Cauchy-Schwarz),
about 2 % of B here: |mean(last 1000) - mean(first 1000)| / E_0 <= D.
And the mean over all 10^4 steps is sharp: between dt^2 R / 8 - D' and
dt^2 R / (8 (1 - s^2)) + D' (D' the same with N = 10^4, halved): an energy
error of the right size and sign, not merely a small one.

Nonlinear potential (p = 12, q = 6, r0 = 1.05, g = 0.8): the same to
leading order; its anharmonic terms change the stiffness by about
strain / h0^2 = 5e-7 / 0.05^2 = 2e-4 relative, far inside the margins (B
is a worst case, the mean bound has the (1 - s^2) slack). Its R is measured
with the nonlinear potential (0.5 % above the linear one's: the two
potentials' angle stiffnesses differ on non-ideal cells).
The printed 10 digits of energy.csv limit E_n / E_0 to 1e-9: negligible.
A 1 % error of the lumped mass in K, an energy read at the half-step
velocity (O(omega dt) = 5e-2 relative), a non-symplectic update (drift)
or a step beyond the stable limit all fail.
"""
import numpy as np

from common import arguments, run, check, finish
from dynamics import read_series

args = arguments()
L, V, eps, s = 0.1, 1e-3, 1e-8, 0.5
N_steps, N_window = 10000, 1000
shape = f"cos(6.283185307179586 * x / {L})"
box = ["Problem/Type=dynamic fracture", f"Mesh/Box upper corner={L}, 0.02, 0.02",
       "Mesh/Box subdivisions=12, 3, 3", "Output/Write VTU=false",
       # not every step an output step (each rewrites every CSV series)
       "Output/VTU interval=1000000000"]

for potential in ("linear", "nonlinear"):
    pot = [f"Potential/Type={potential}"]
    # R = v0.K.v0 / v0.M.v0 from the strain energy of u = eps v0 / V
    pre = run(args, None, box + pot + [
        f"Mesh/Node sets=all: 0, 0, 0, {L}, 0.02, 0.02",
        f"Loads/Prescribed displacement=all: y: {eps} * {shape}",
        "Time/Time step=1e-7", "Time/End time=1e-7"], potential + "_R")
    U_eps = read_series(args.work + f"/{potential}_R", "energy.csv")["strain"][0]
    dt = s * pre["stable_time_step_initial"] * (1 - 1e-3)
    main = run(args, None, box + pot + [
        f"Loads/Initial velocity=0; {V} * {shape}; 0",
        f"Time/Time step={dt!r}", f"Time/End time={N_steps * dt!r}",
        "Output/Series interval=1"], potential)
    e = read_series(args.work + f"/{potential}", "energy.csv")
    check(main["end_time_reached"] and main["n_time_steps"] == N_steps,
          f"{potential}: {main['n_time_steps']} steps ({N_steps})")
    check(not main["crack_initiated"], f"{potential}: no crack")
    h = main["time_step"]
    s_run = h / main["stable_time_step_initial"]
    E = e["kinetic"] + e["strain"]
    E0 = E[0]
    R = (U_eps / eps ** 2) / (e["kinetic"][0] / V ** 2)
    B = h ** 2 * R / (4 * (1 - s_run ** 2))
    D = h * R ** 0.5 / (4 * N_window * (1 - s_run ** 2) ** 1.5)
    Dall = h * R ** 0.5 / (8 * N_steps * (1 - s_run ** 2) ** 1.5)
    r = (E - E0) / E0
    print(f"{potential}: dt = {h:.4e} s = {s_run:.4f} dt_est, R = {R:.4e} s^-2 "
          f"(sqrt R dt = {R ** 0.5 * h:.4f}), K0 + U0 = {E0:.6e} J")
    check(np.abs(r).max() <= B,
          f"{potential}: max |E - E0|/E0 = {np.abs(r).max():.4e} <= B = dt^2 R/(4(1-s^2)) = {B:.4e} "
          f"(min over steps >= 1: {r[1:].min():.2e}, >= 0 in theory)")
    first, last = r[:N_window].mean(), r[-N_window:].mean()
    check(abs(last - first) <= D,
          f"{potential}: drift |mean(last {N_window}) - mean(first {N_window})|/E0 = "
          f"{abs(last - first):.3e} <= D = {D:.3e} (means {first:.6e}, {last:.6e})")
    lo = h ** 2 * R / 8 - Dall
    hi = h ** 2 * R / (8 * (1 - s_run ** 2)) + Dall
    check(lo <= r.mean() <= hi,
          f"{potential}: mean (E - E0)/E0 = {r.mean():.5e} in [dt^2 R/8 - D', dt^2 R/(8(1-s^2)) + D'] "
          f"= [{lo:.5e}, {hi:.5e}]")
finish()
