#!/usr/bin/env python3
"""Plots the objectivity studies of doc/validation/fracture_energy.md: each
measured figure against the cell size h, paper mode against 'fracture
energy' mode (needs Debian's python3-matplotlib: run with /usr/bin/python3).

    /usr/bin/python3 scripts/plot_objectivity.py doc/validation/fracture_energy_study.csv \\
        --out doc/validation/fracture_energy

The CSV (one row per run and figure): study, figure, unit, mode, mesh,
h_mm, value, target. Each study becomes OUT/<study>.png: one line per
(figure, mode, mesh), and where a row gives a target, that value and a
band of +- the study's tolerance (10 %, 15 % for size_effect). The values are
copied from the runs the page's tables list, not recomputed here. Each PNG
is written to a temporary name and renamed. Exit status: 0 done, 1 the CSV
is missing or malformed.
"""
import argparse
import csv
import os
import sys
from collections import defaultdict

TOLERANCE = {"size_effect": 0.15}


def main():
    p = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    p.add_argument("csv")
    p.add_argument("--out", required=True)
    a = p.parse_args()
    try:
        with open(a.csv) as f:
            rows = list(csv.DictReader(f))
        for r in rows:
            r["h_mm"], r["value"] = float(r["h_mm"]), float(r["value"])
    except (OSError, KeyError, ValueError) as e:
        print(f"plot_objectivity.py: cannot read '{a.csv}': {e}", file=sys.stderr)
        return 1
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    os.makedirs(a.out, exist_ok=True)
    studies = defaultdict(list)
    for r in rows:
        studies[r["study"]].append(r)
    for study, rs in studies.items():
        fig, ax = plt.subplots(figsize=(6, 4))
        lines = defaultdict(list)
        for r in rs:
            lines[(r["figure"], r["mode"], r["mesh"])].append((r["h_mm"], r["value"]))
        for (figure, mode, mesh), pts in sorted(lines.items()):
            pts.sort()
            style = "o-" if mode == "fracture energy" else "s--"
            ax.plot([x for x, _ in pts], [y for _, y in pts], style,
                    label=f"{mode} ({mesh}): {figure}")
        targets = {float(r["target"]) for r in rs if r["target"]}
        tol = TOLERANCE.get(study, 0.10)
        for t in targets:
            ax.axhline(t, color="k", lw=0.8)
            ax.axhspan(t * (1 - tol), t * (1 + tol), color="0.9", zorder=0)
        ax.set_xlabel("cell size h (mm)")
        ax.set_ylabel(f"{rs[0]['unit']}")
        ax.set_title(study.replace("_", " "))
        ax.legend(fontsize=6)
        fig.tight_layout()
        path = os.path.join(a.out, f"{study}.png")
        tmp = path + ".part"
        with open(tmp, "wb") as f:
            fig.savefig(f, format="png", dpi=110)
        os.replace(tmp, path)
        plt.close(fig)
        print(f"wrote {path}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
