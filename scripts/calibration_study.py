#!/usr/bin/env python3
"""The calibration study (paper Section 6, Table 1): the unit cube meshed by
Gmsh from about 250 to over 400,000 tetrahedra, for nu = 0.05, 0.10, ..., 0.30,
each run the calibration check (parameters/calibration_check.prm).

Writes doc/validation/calibration_study.csv and the table section of
doc/validation/calibration_study.md, beside the paper's published values.

    scripts/calibration_study.py [--ranks 2] [--lengths 0.25,0.15,...] [--nus ...] [--merge]

Each characteristic length is meshed once (its .geo run writes cube.msh to
its output directory); the other Poisson ratios reuse that .msh.
"""
import argparse
import csv
import json
import os
import subprocess
import sys
import time

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(HERE)

# Table 1 of the paper (clbc-model.md §5): NUC -> {nu: (E* GPa, nu_x*, nu_y*)}
PAPER = {
    52565: {0.05: (9.66, 0.0441, 0.0455), 0.20: (9.48, 0.1938, 0.1917), 0.25: (9.16, 0.2497, 0.2449)},
    115262: {0.05: (9.71, 0.0454, 0.0448), 0.20: (9.80, 0.1858, 0.1846), 0.25: (9.72, 0.2360, 0.2344)},
    231846: {0.05: (9.73, 0.0447, 0.0447), 0.20: (9.83, 0.1849, 0.1848), 0.25: (9.75, 0.2352, 0.2349)},
    433047: {0.05: (9.72, 0.0445, 0.0446), 0.20: (9.80, 0.1853, 0.1856), 0.25: (9.70, 0.2355, 0.2361)},
}


def run(clbc, ranks, out, sets):
    cmd = [clbc, os.path.join(ROOT, "parameters", "calibration_check.prm"), "--set", "Output/Directory=" + out,
           "--set", "Output/Write VTU=false", "--set", "Output/Verbosity=0"]
    for s in sets:
        cmd += ["--set", s]
    if ranks > 1:
        cmd = ["mpirun", "-np", str(ranks), "--allow-run-as-root", "--oversubscribe"] + cmd
    t = time.time()
    r = subprocess.run(cmd, capture_output=True, text=True)
    if r.returncode != 0:
        sys.exit(f"failed: {' '.join(cmd)}\n{r.stderr}")
    with open(os.path.join(out, "summary.json")) as f:
        s = json.load(f)
    s["_wall"] = time.time() - t
    return s


def main():
    p = argparse.ArgumentParser()
    p.add_argument("--clbc", default=os.path.join(ROOT, "build", "clbc"))
    p.add_argument("--ranks", type=int, default=2)
    p.add_argument("--lengths", default="0.4,0.3,0.25,0.15,0.1,0.07,0.05,0.035,0.028,0.022")
    p.add_argument("--nus", default="0.05,0.10,0.15,0.20,0.25,0.30")
    p.add_argument("--work", default=os.path.join(ROOT, "output", "calibration_study"))
    p.add_argument("--merge", action="store_true",
                   help="keep the rows of the existing CSV for sizes and ratios not run now")
    a = p.parse_args()
    lengths = [float(x) for x in a.lengths.split(",")]
    nus = [float(x) for x in a.nus.split(",")]
    rows = []
    for h in lengths:
        mesh = None
        for nu in nus:
            out = os.path.join(a.work, f"h{h}_nu{nu}")
            sets = [f"Material/Poisson ratio={nu}"]
            if mesh:
                sets += [f"Mesh/Input file={mesh}"]
            else:
                sets += [f"Mesh/Characteristic length={h}"]
            s = run(a.clbc, a.ranks, out, sets)
            if not mesh:
                mesh = os.path.join(out, "cube.msh")
            r = s
            row = dict(characteristic_length=h, nu=nu, n_cells=r["n_cells"],
                       E_GPa=r["apparent_young_modulus"] / 1e9, nu_x=r["apparent_poisson_ratio_x"],
                       nu_y=r["apparent_poisson_ratio_y"], newton=r["newton_iterations"],
                       cg=r["linear_iterations"], wall_s=round(s["wall_time_s"], 2), ranks=a.ranks)
            rows.append(row)
            print(f"h={h} nu={nu}: {row['n_cells']} cells  E*={row['E_GPa']:.4f} GPa  "
                  f"nu_x*={row['nu_x']:.4f} nu_y*={row['nu_y']:.4f}  ({row['wall_s']} s)", flush=True)
    csv_path = os.path.join(ROOT, "doc", "validation", "calibration_study.csv")
    if a.merge and os.path.exists(csv_path):
        done = {(r["characteristic_length"], r["nu"]) for r in rows}
        with open(csv_path) as f:
            old = [dict(r, characteristic_length=float(r["characteristic_length"]), nu=float(r["nu"]),
                        n_cells=int(r["n_cells"]), E_GPa=float(r["E_GPa"]), nu_x=float(r["nu_x"]),
                        nu_y=float(r["nu_y"])) for r in csv.DictReader(f)]
        rows += [r for r in old if (r["characteristic_length"], r["nu"]) not in done]
        rows.sort(key=lambda r: (-r["characteristic_length"], r["nu"]))
    with open(csv_path, "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=list(rows[0]))
        w.writeheader()
        w.writerows(rows)

    lines = ["| NUC (ours) | nu | E* GPa | nu_x* | nu_y* | paper NUC | paper E* | paper nu_x* | paper nu_y* |",
             "|---|---|---|---|---|---|---|---|---|"]
    for r in rows:
        # the paper's mesh closest in size, where it published this nu
        near = min(PAPER, key=lambda n: abs(n - r["n_cells"]))
        ref = PAPER[near].get(round(r["nu"], 2))
        within = 0.6 < r["n_cells"] / near < 1.6
        paper = f"{near:,} | {ref[0]} | {ref[1]} | {ref[2]}" if ref and within else "| | |"
        lines.append(f"| {r['n_cells']:,} | {r['nu']:.2f} | {r['E_GPa']:.3f} | {r['nu_x']:.4f} | {r['nu_y']:.4f} | {paper} |")
    table = "\n".join(lines)
    md_path = os.path.join(ROOT, "doc", "validation", "calibration_study.md")
    with open(md_path) as f:
        text = f.read()
    begin, end = "<!-- table begin -->", "<!-- table end -->"
    text = text[: text.index(begin) + len(begin)] + "\n" + table + "\n" + text[text.index(end):]
    with open(md_path, "w") as f:
        f.write(text)
    print("wrote", csv_path, "and", md_path)


if __name__ == "__main__":
    main()
