#!/usr/bin/env python3
"""Plots stress_strain.csv files of clbc runs into one PNG (needs Debian's
python3-matplotlib, which the tests do not).

    scripts/plot_stress_strain.py out.png DIR[=label] [DIR[=label] ...]

DIR is a run's Output/Directory; the peak of each curve is marked.
"""
import csv
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def main():
    if len(sys.argv) < 3:
        sys.exit(__doc__)
    fig, ax = plt.subplots(figsize=(6.4, 4.2))
    for arg in sys.argv[2:]:
        directory, _, label = arg.partition("=")
        path = os.path.join(directory, "stress_strain.csv")
        try:
            with open(path) as f:
                rows = list(csv.DictReader(f))
        except OSError as e:
            sys.exit(f"cannot read {path}: {e}")
        strain = [float(r["nominal_strain"]) * 1e3 for r in rows]
        stress = [float(r["nominal_stress_Pa"]) / 1e6 for r in rows]
        line, = ax.plot(strain, stress, ".-", label=label or directory)
        k = max(range(len(stress)), key=stress.__getitem__)
        ax.plot(strain[k], stress[k], "o", color=line.get_color(), mfc="none", ms=9)
        ax.annotate(f"{stress[k]:.2f} MPa", (strain[k], stress[k]), textcoords="offset points",
                    xytext=(6, 6), fontsize=8)
    ax.set_xlabel("nominal strain (1e-3)")
    ax.set_ylabel("nominal stress (MPa)")
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8)
    ax.set_title("Uniaxial tension of the discrete material (4,994-cell cube)", fontsize=9)
    fig.tight_layout()
    fig.savefig(sys.argv[1], dpi=120)
    print("wrote", sys.argv[1])


if __name__ == "__main__":
    main()
