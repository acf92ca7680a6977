"""The energy balance of a loaded elastic run closes (issue point 5):
K + U - K0 - U0 - W_ext, the residual column of energy.csv, stays below
1e-3 of the external work W_ext at every row once W_ext exceeds 1e-3 of its
final value.

Bar 0.1 x 0.02 x 0.02 m (20 x 4 x 4 hexahedra, 1600 cells), nonlinear
potential of the fracture Case I (E = 50 GPa, nu = 0.2, r0 = 1.0114,
eps_t = 1.3e-4), loads all ramped over t1 = 50 us, to 150 us:
- x = 0 face pulled at v(t) = -0.05 min(t/t1, 1) m/s along x (prescribed
  velocity: work of the reactions),
- x = 0.1 face held at u_x = 0 (prescribed displacement: no work),
- y faces pulled apart by tractions +-0.2 MPa min(t/t1, 1) along y (work of
  nodal forces on free DoFs).
The mean axial strain reaches 6e-5, half the peak strain of Case I's
stress-strain curve: softening but elastic. No cell may be over-stretched
(3 bonds past rt = 1 + 10 eps_t): crack_initiated false and
n_overstretched_cells 0 on every row of crack.csv.

What the residual should be. Velocity Verlet on a free DoF gives
K(n+1) - K(n) = (f(n) + f(n+1))/2 . du + dt^2/(8m) (f(n+1)^2 - f(n)^2)
exactly; the solver's work is the same trapezoid ((F(n) + F(n+1))/2 du, F
the traction or the reaction m a_prescribed - f_int of a held DoF), and for
a quadratic U, U(n+1) - U(n) = -(f_int(n) + f_int(n+1))/2 . du exactly. On
held DoFs of a linear velocity ramp the kinetic energy change and the
reaction work cancel exactly (and over the two steps next to t1). So
    residual(n) = dt^2/8 sum_free (f(n)^2 - f(0)^2)/m  + O(anharmonic dt^3),
the shadow-energy term of Verlet. For a ramp front (accelerations v1/t1 on
a length c t), sum m a^2 = rho A c t (v1/t1)^2 against
W = rho A c v1^2 t^3 / (3 t1^2): residual/W = 3 dt^2 / (8 t^2) during the
ramp, dt^2/(8 t1 t) after. Here dt = 0.3 dt_est = 0.146 us and W reaches
1e-3 of its final value near t = 80 dt, where 3/(8 x 80^2) = 6e-5: the
bound 1e-3 leaves a factor 15, for the reflections and the tractions the
estimate ignores. What it catches: a work lacking the m a_prescribed term
(the loaded face's kinetic energy, about (h_x/4)/(c t) = 5e-3 of W), a
rectangle instead of a trapezoid, or a half-step offset between the work
and the state (O(dt/t), 1e-2 at 80 dt): all above 1e-3 at the first rows.
"""
import numpy as np

from common import arguments, run, check, finish
from dynamics import read_series

args = arguments()
t1, T = 50e-6, 150e-6
s = run(args, None, [
    "Problem/Type=dynamic fracture",
    "Mesh/Box upper corner=0.1, 0.02, 0.02", "Mesh/Box subdivisions=20, 4, 4",
    "Material/Young modulus=50e9", "Material/Poisson ratio=0.2", "Material/Density=2400",
    "Material/Crack strain=1.3e-4",
    "Potential/Type=nonlinear", "Potential/Cut-off=1.0114",
    f"Loads/Prescribed velocity=0: x: -0.05 * min(t / {t1}, 1)",
    "Loads/Prescribed displacement=1: x: 0",
    f"Loads/Traction=2: y: -2e5 * min(t / {t1}, 1); 3: y: 2e5 * min(t / {t1}, 1)",
    "Time/Time step=0", "Time/Safety factor=0.3", f"Time/End time={T}",
    "Output/Series interval=5", "Output/Write VTU=false",
    "Output/VTU interval=1000000000"], "balance")
check(s["end_time_reached"], f"reached the end time {T} s")
# the traction's nodal shares add up to the loaded faces (0.1 x 0.02 m^2 each)
check(len(s["traction_areas"]) == 2 and all(abs(a - 2e-3) <= 1e-12 * 2e-3 for a in s["traction_areas"]),
      f"traction areas {s['traction_areas']} m^2 = the faces' 2e-3 m^2")
check(not s["crack_initiated"], "no crack initiated")
c = read_series(args.work + "/balance", "crack.csv")
check((c["n_overstretched_cells"] == 0).all() and s["final_overstretched_cells"] == 0,
      f"no over-stretched cell on any of the {len(c['time'])} crack.csv rows")
e = read_series(args.work + "/balance", "energy.csv")
W, r = e["external_work"], e["residual"]
print(f"dt = {s['time_step']:.4e} s ({s['time_step'] / s['stable_time_step_initial']:.3f} of the stable "
      f"estimate), final W_ext = {W[-1]:.5e} J, K = {e['kinetic'][-1]:.4e} J, U = {e['strain'][-1]:.4e} J")
check(W[-1] > 0, "external work done on the body")
rows = W >= 1e-3 * W[-1]
first = int(np.argmax(rows))
ratio = np.abs(r[rows]) / W[rows]
worst = int(np.argmax(ratio))
print(f"rows from t = {e['time'][first]:.4e} s (step ~ {e['time'][first] / s['time_step']:.0f}): "
      f"|residual|/W = {ratio[0]:.3e} there (3 dt^2/(8 t^2) = "
      f"{3 / 8 * (s['time_step'] / e['time'][first]) ** 2:.3e}), {ratio[-1]:.3e} at the end")
check(ratio.max() <= 1e-3,
      f"|residual| <= 1e-3 W_ext on all {rows.sum()} rows with W_ext >= 1e-3 W_final "
      f"(largest {ratio.max():.3e} at t = {e['time'][rows][worst]:.4e} s)")
finish()
