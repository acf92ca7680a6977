"""Loads from t = 0 on: nothing is evaluated before t = 0.

The first step's central differences once asked for g(-dt) of a prescribed
displacement and h(-dt/2) of a prescribed velocity: a ramp sqrt(t / T), NaN
before 0, wrote NaN into energy.csv's external_work and residual, and the run
exited 0. Now those values come from t >= 0 (one-sided differences, see
DynamicLoads::value): a sqrt ramp of either kind must run to the end with
every cell of energy.csv finite and summary.json's energies finite.
"""
import math
import os

from common import arguments, check, finish, run
from dynamics import read_series

args = arguments()
BASE = ["Problem/Type=dynamic fracture", "Mesh/Box subdivisions=4, 2, 2",
        "Mesh/Node sets=bottom: 0, 0, 0, 1, 1, 0", "Time/End time=5e-4", "Time/Time step=0",
        "Output/Write VTU=false", "Output/Series interval=1"]
CASES = {
    "displacement_sqrt": ["Loads/Prescribed displacement=bottom: z: 0; 5: z: 1e-6 * sqrt(t / 196e-6)",
                          "Loads/Prescribed velocity="],
    "velocity_sqrt": ["Loads/Prescribed displacement=bottom: z: 0",
                      "Loads/Prescribed velocity=5: z: 0.01 * sqrt(t / 196e-6)"],
}
for name, sets in CASES.items():
    s = run(args, None, BASE + sets, name)
    e = read_series(os.path.join(args.work, name), "energy.csv")
    columns = [c for c in e if c != "_text"]
    bad = [c for c in columns if not all(math.isfinite(v) for v in e[c])]
    check(s["status"] == "completed" and not bad and len(e["time"]) > 2,
          f"{name}: completed, every cell of energy.csv's {len(e['time'])} rows finite ({bad} are not)")
    finals = [s[k] for k in ("final_kinetic_energy", "final_strain_energy", "final_external_work",
                             "max_energy_residual_relative")]
    check(all(isinstance(v, float) and math.isfinite(v) for v in finals) and s["final_external_work"] != 0,
          f"{name}: summary's final energies and residual finite, work done {s['final_external_work']:.3e} J")
finish()
