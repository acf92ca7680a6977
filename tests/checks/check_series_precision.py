"""The CSV series of a dynamic run (energy.csv, crack.csv, probes.csv) carry
full double precision, so that the explicit-dynamics checks can compare
values to 1e-12 relative (check.load_ramp, check.mpi_dynamics; they add
the file's rounding to their tolerances until this passes).

A double needs 17 significant digits to round-trip (max_digits10), and a
shortest round-trip printer needs 16 or 17 for a generic value. The run
uses dt = 1e-7 / 3 so that the times themselves have full mantissas
(t = n dt), and an initial velocity so that the energies and displacements
are generic numbers. Each file must show at least 16 significant digits in
its widest value; 10 digits (std::setprecision(10)) resolve only 5e-10 to
5e-11 relative.
"""
from common import arguments, run, check, finish
from dynamics import read_series, check_full_precision

args = arguments()
s = run(args, None, [
    "Problem/Type=dynamic fracture", "Mesh/Box subdivisions=2, 2, 2", "Potential/Type=linear",
    "Loads/Initial velocity=1e-3 * (x - 0.5); 1e-3 * (y - 0.5); 0",
    f"Time/Time step={1e-7 / 3!r}", f"Time/End time={20 * 1e-7 / 3!r}",
    "Output/Probe points=1, 1, 1", "Output/Series interval=1", "Output/Write VTU=false",
    "Output/VTU interval=1000000000"], "series")
check(s["n_time_steps"] == 20, f"{s['n_time_steps']} steps (20)")
out = args.work + "/series"
for name, columns in (("energy.csv", ["time", "kinetic", "strain", "external_work", "residual"]),
                      ("crack.csv", ["time"]),
                      ("probes.csv", ["time", "p0_ux", "p0_uy", "p0_uz"])):
    check_full_precision(read_series(out, name), name, columns)
finish()
