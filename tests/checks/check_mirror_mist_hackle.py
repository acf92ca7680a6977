"""The mirror-mist-hackle plate (parameters/mirror_mist_hackle.prm,
doc/validation/mirror_mist_hackle.md), 2 ranks, no VTU, on two meshes:
--mesh paper (validation, ctest -L validation): the paper's mesh size, the
prm as it is (h = 0.095 mm, 180,237 cells), every statement below;
--mesh coarse (the default suite): h = 0.13 mm (about 0.4x the cells), all
but the two marked [paper]: with coarser cells at the notch tip the crack
starts later (3.05 us against 2.10 us, as in the beam), so by 6 us it has
run a second less and reaches 3.53 mm, and the roughness past 2 mm stays at
the floor (0.045 mm at 2.75 mm, measured 2026-12-20): the hackle needs the
paper's cells. Every bound is in h or is physics:

- the crack starts at the notch tip (within 2 cells of the tip face's centre
  line x = 1 mm, y = 2.5 mm) before the bulk reaches eps_t: the strain rate is
  40 /s from t = 0, so the bulk is at eps_t = 2.05e-4 at 5.1 us, and only the
  notch's concentration starts a crack earlier;
- [paper] the crack crosses most of the 4 mm ligament by 6 us (front
  position at least 3.5 mm); its mean speed is below c_R (no crack runs
  faster);
- mirror, then [paper] hackle: the area-weighted RMS roughness of the
  windows from 0.5 to 1.75 mm is at most the mesh's floor, and some window
  past 2 mm is at least twice it. The floor is half the longest bond, which
  in this Gmsh mesh is at most 1.5 characteristic lengths: 0.75 h, 0.071 mm
  at h = 0.095 mm (a flat
  crack's facets zig-zag by up to half a bond; fracture.crack_front bounds
  it).
"""
import os

import numpy as np

from common import arguments, run, check, finish
from dynamics import read_series

args = arguments(lambda p: p.add_argument("--mesh", choices=("paper", "coarse"), required=True))
h = 0.095e-3 if args.mesh == "paper" else 0.13e-3
sets = ["Output/Write VTU=false"] + ([f"Mesh/Characteristic length={h}"] if args.mesh == "coarse" else [])
s = run(args, "parameters/mirror_mist_hackle.prm", sets, "plate", ranks=2)
out = os.path.join(args.work, "plate")
floor = 0.75 * h
c_r = s["rayleigh_wave_speed"]

check(s["crack_initiated"], "a crack starts")
if s["crack_initiated"]:
    x, y, _ = s["crack_initiation_position"]
    t0 = s["crack_initiation_time"]
    check(abs(x - 1e-3) <= 2 * h and abs(y - 2.5e-3) <= 2 * h,
          f"at the notch tip: ({x * 1e3:.3f}, {y * 1e3:.3f}) mm, the tip at (1, 2.5) mm")
    check(t0 < 2.05e-4 / 40, f"at {t0 * 1e6:.2f} us, before the bulk reaches eps_t at 5.1 us")
    c = read_series(out, "crack.csv")
    m = np.isfinite(c["front_position"])
    reach = c["front_position"][m].max() if m.any() else 0.
    t_end = c["time"][-1]
    if args.mesh == "paper":
        check(reach >= 3.5e-3, f"the front reaches {reach * 1e3:.2f} mm of the 4 mm ligament by 6 us")
    v = reach / (t_end - t0)
    check(v < c_r, f"mean front speed {v:.0f} m/s = {v / c_r:.2f} c_R < c_R")

r = read_series(out, "roughness.csv")
mirror = (r["window_start"] >= 0.5e-3) & (r["window_end"] <= 1.75e-3 + 1e-12)
later = r["window_start"] >= 2e-3
if mirror.any() and later.any():
    rms_mirror = np.sqrt(np.sum(r["facet_area"][mirror] * r["rms_roughness"][mirror] ** 2) /
                         np.sum(r["facet_area"][mirror]))
    check(rms_mirror <= floor,
          f"mirror: RMS {rms_mirror * 1e3:.3f} mm over 0.5-1.75 mm, at most the floor {floor * 1e3:.3f} mm")
    k = np.argmax(np.where(later, r["rms_roughness"], 0.))
    if args.mesh == "paper":
        check(r["rms_roughness"][k] >= 2 * floor,
              f"hackle: RMS {r['rms_roughness'][k] * 1e3:.3f} mm in the window at "
              f"{r['window_start'][k] * 1e3:.2f} mm, at least twice the floor")
else:
    check(False, "roughness.csv has windows from 0.5 to 1.75 mm and past 2 mm")
finish()
