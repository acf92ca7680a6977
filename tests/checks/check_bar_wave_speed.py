"""The explicit solver carries a longitudinal wave along a bar at the bar
speed of the lattice's own apparent modulus, c* = sqrt(E*/rho).

Bar 0.4 x 0.02 x 0.02 m (built-in box, 80 x 4 x 4 hexahedra, 6400 cells),
linear potential (Eq. 4), E = 10 GPa, nu = 0.2, rho = 2400 kg/m^3.

1. Static: the calibration check on the same mesh, loaded along x (x = 0 face
   held in x, (0,0,0) in y and z, (0,0.02,0) in z: rigid modes removed,
   Poisson contraction free), gives the apparent E* of this bar along x
   (its 5-tet box cells are not the calibration's ideal cell: E* is about
   11.1 GPa, not 10). E* does not depend on the length (40, 80, 160
   subdivisions agree to 1e-5), so there is no end layer to correct for.
2. Dynamic: the x = 0 face driven at v(t) = v1 min(t/t1, 1) along x
   (v1 = 0.01 m/s: strain v1/c ~ 5e-6, linear regime; lateral motion free),
   everything else free. For a non-dispersive bar, behind the ramp and before
   the reflection from the free far end returns,
       u(x, t) = v1 (t - x/c - t1/2),
   so c = v1 (x2 - x1) / (u(x1, t) - u(x2, t)) for stations x1 = 0.05 m and
   x2 = 0.25 m on the axis (y = z = 0.01 m, a vertex line). The ramp's tail
   passes x2 at x2/c + t1 = 186 us; the reflection reaches x2 at
   (2L - x2)/c = 256 us; we use every row of [196, 246] us (10 us margins
   for the spread of the front, below).

Dispersion, all acting on the ramp front of length lambda = c t1 = 0.15 m
(t1 = 70 us), not on the long-wave plateau the measurement uses:
- lateral inertia (Rayleigh-Love, the first term of Pochhammer's
  correction): c(k)/c0 = 1 - nu^2 k^2 r_g^2 / 2, r_g^2 = J/A = a^2/6 for a
  square of side a = 0.02 m; at k = 2 pi / lambda this is
  (pi^2/3) nu^2 (a/lambda)^2 = 2.3e-3 (nu = 0.2; the lattice's nu* = 0.13
  gives 1.0e-3); the brief's nu^2 pi^2 (r/lambda)^2 with the radius of the
  circle of equal area, r = a/sqrt(pi), gives 2.2e-3;
- the lattice: (k h)^2/24 = 1.8e-3 for the hexahedron size h = 5 mm
  (7e-3 if the 5-tet pattern's period of 2 h counts);
- central differences: -(omega dt)^2/24 = -3e-4 at omega = 2 pi / t1.
Spread of the front by the first two (omega = c0 k (1 - beta k^2), Airy
width (3 beta x)^(1/3), beta = nu^2 r_g^2/2 + h^2/24 = 2.4e-6 m^2): about
1.2 cm at x2, i.e. 6 us: inside the 10 us margins. The plateau speed is the k -> 0 limit, exactly c*, so these
bound the error from above; anharmonicity of the response is O(strain) = 5e-6.
Tolerance: 2 % on c (every row of the window and their mean). A wrong lumped
mass (rho V/N with a wrong N), a wrong force scale or a wrong half-step in
the central differences moves c by whole per cent or more.
"""
import numpy as np

from common import arguments, run, check, finish
from dynamics import read_series

args = arguments()
L, a = 0.4, 0.02
rho, v1, t1 = 2400.0, 0.01, 70e-6
x1, x2 = 0.05, 0.25
mesh = ["Mesh/Box upper corner=0.4, 0.02, 0.02", "Mesh/Box subdivisions=80, 4, 4",
        "Potential/Type=linear", "Material/Young modulus=10e9", "Material/Poisson ratio=0.2",
        f"Material/Density={rho}", "Output/Write VTU=false",
        # not every step an output step (each rewrites every CSV series)
        "Output/VTU interval=1000000000"]

static = run(args, None, mesh + [
    "Problem/Type=calibration check",
    "Boundary conditions/Fixed=0: x",
    "Boundary conditions/Pinned points=0, 0, 0: yz; 0, 0.02, 0: z",
    "Boundary conditions/Loaded boundary=1",
    "Boundary conditions/Loaded component=x",
    "Boundary conditions/Prescribed displacement=1e-6"], "static")
E_star = static["apparent_young_modulus"]
c_star = (E_star / rho) ** 0.5
print(f"apparent E* along x = {E_star / 1e9:.5f} GPa, c* = sqrt(E*/rho) = {c_star:.2f} m/s")

t_start = x2 / c_star + t1 + 10e-6
t_end = (2 * L - x2) / c_star - 10e-6
s = run(args, None, mesh + [
    "Problem/Type=dynamic fracture",
    f"Loads/Prescribed velocity=0: x: {v1} * min(t / {t1}, 1)",
    f"Time/End time={t_end}",
    "Time/Time step=0",
    f"Output/Probe points={x1}, 0.01, 0.01; {x2}, 0.01, 0.01",
    "Output/Series interval=1"], "dynamic")
check(s["end_time_reached"], "dynamic run reached its end time")
check(not s["crack_initiated"], "no crack (linear potential)")
p = read_series(args.work + "/dynamic", "probes.csv")
window = p["time"] >= t_start
du = p["p0_ux"][window] - p["p1_ux"][window]
c = v1 * (x2 - x1) / du
print(f"window {t_start * 1e6:.1f} to {p['time'][-1] * 1e6:.1f} us, {window.sum()} rows, "
      f"dt = {s['time_step']:.4e} s")
check(window.sum() >= 20, f"{window.sum()} rows in the window (>= 20)")
err = np.abs(c / c_star - 1)
check(err.max() <= 0.02,
      f"c over the window {c.min():.2f} to {c.max():.2f} m/s vs c* = {c_star:.2f} m/s "
      f"(largest deviation {err.max():.2e}, tolerance 2e-2)")
cm = c.mean()
check(abs(cm / c_star - 1) <= 0.02,
      f"mean c = {cm:.2f} m/s vs c* = {c_star:.2f} m/s (rel {cm / c_star - 1:+.2e}, tolerance 2e-2)")
finish()
