#!/usr/bin/env python3
"""The crack start, place and path of notched-beam runs (parameters/beam.geo,
gamma = 0.5) side by side, as a Markdown table: the mesh study of
doc/validation/fracture_energy.md section 4.

    scripts/beam_objectivity.py LABEL=RUN_DIR [LABEL=RUN_DIR ...]

Each RUN_DIR is a clbc output directory (summary.json, crack.csv). Columns:
cells, the crack initiation time and place (the facets' centroid at the
first check), its distance from the notch tip face's centre, the direction
of the tip from the notch tip once it is 20 mm or more above the notch
(min-max over crack.csv's rows, degrees from the x axis; the load point is
at 48.4, straight up 90: the statement check.beam_impact checks), the tip's
rise above the notch at the end, fracture_energy_per_area, the number of
crack sites, and the wall time. Exit status 1 if a directory has no
summary.json.
"""
import csv
import json
import math
import os
import sys

NOTCH_TIP = (0.0635, 0.01905)
LOAD_POINT = (0.1143, 0.0762)


def series(path):
    with open(path) as f:
        rows = list(csv.reader(f))
    head, body = rows[0], rows[1:]
    return {c: [float(r[k]) for r in body] for k, c in enumerate(head)}


def row(label, d):
    s = json.load(open(os.path.join(d, "summary.json")))
    c = series(os.path.join(d, "crack.csv"))
    angles, rise = [], float("nan")
    for x, y in zip(c["tip_x"], c["tip_y"]):
        if math.isfinite(x) and math.isfinite(y):
            r = y - NOTCH_TIP[1]
            rise = r if not math.isfinite(rise) else max(rise, r)
            if r >= 20e-3:
                angles.append(math.degrees(math.atan2(r, x - NOTCH_TIP[0])))
    t0 = s["crack_initiation_time"] if s["crack_initiated"] else float("nan")
    p = s["crack_initiation_position"] if s["crack_initiated"] else [float("nan")] * 3
    dist = math.hypot(p[0] - NOTCH_TIP[0], p[1] - NOTCH_TIP[1])
    path = f"{min(angles):.1f}-{max(angles):.1f}" if angles else "-"
    g = s.get("fracture_energy_per_area")
    return (f"| {label} | {s['n_cells']:,} | {t0 * 1e6:.1f} us | ({p[0] * 1e3:.1f}, {p[1] * 1e3:.1f}, "
            f"{p[2] * 1e3:.1f}) | {dist * 1e3:.1f} mm | {path} | {rise * 1e3:.1f} mm by "
            f"{s['time_reached'] * 1e6:.0f} us | {'-' if g is None else f'{g:.2f}'} | "
            f"{s['n_crack_sites']} | {s['wall_time_s']:.0f} s |")


def main(argv):
    if not argv:
        print(__doc__)
        return 1
    print("| run | cells | crack start | place (mm) | from the tip | tip direction beyond 20 mm (deg) "
          "| rise | fracture_energy_per_area (J/m^2) | crack sites | wall |")
    print("|---|---|---|---|---|---|---|---|---|---|")
    for a in argv:
        label, _, d = a.rpartition("=")
        if not os.path.isfile(os.path.join(d, "summary.json")):
            print(f"beam_objectivity.py: no summary.json in '{d}'", file=sys.stderr)
            return 1
        print(row(label, d))
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
