#!/usr/bin/env python3
"""Plots the fracture series of a clbc dynamic-fracture run (needs Debian's
python3-matplotlib, which the tests do not).

    scripts/plot_fracture.py OUTPUT_DIR
        writes OUTPUT_DIR/crack_area.png, crack_speed.png, energy.png and (with
        the front columns in crack.csv) crack_front.png, (with roughness.csv)
        roughness.png from OUTPUT_DIR/crack.csv, energy.csv, roughness.csv and
        (optional) summary.json

    scripts/plot_fracture.py --compare DIR[=label] [DIR[=label] ...] --out FILE.png
        overlays the crack area of several runs (e.g. Cases I-III)

crack.csv:   time, crack_area, n_overstretched_cells, crack_speed, tip_x, tip_y, tip_z
             (and front_position, n_branches: used when present)
energy.csv:  time, kinetic, strain, external_work, residual
(SI units). summary.json keys used when present: rayleigh_wave_speed (m/s),
crack_initiation_time (s). A CSV with a header and no rows (no crack yet) gives
an empty plot marked as such. Each PNG is written to a temporary name in the
same directory and renamed, so a reader never sees a half-written file.
Exit status: 0 done, 1 a directory or CSV is missing or unreadable.
"""
import argparse
import csv
import json
import math
import os
import sys
import tempfile

try:
    import matplotlib
except ImportError:
    sys.exit("plot_fracture.py: error: needs matplotlib (Debian: apt-get install "
             "python3-matplotlib, then run it with /usr/bin/python3)")

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

CRACK_COLUMNS = ["time", "crack_area", "n_overstretched_cells", "crack_speed",
                 "tip_x", "tip_y", "tip_z"]
ENERGY_COLUMNS = ["time", "kinetic", "strain", "external_work", "residual"]
FRONT_COLUMNS = ["time", "front_position", "n_branches"]
ROUGHNESS_COLUMNS = ["window_start", "window_end", "n_facets", "facet_area", "rms_roughness",
                     "mean_time_appeared"]


class InputError(Exception):
    pass


def read_series(path, columns):
    """Returns {column: [float, ...]} for the given columns of a CSV file with a
    header line; an empty file or a header alone gives empty lists."""
    if not os.path.isfile(path):
        raise InputError(f"{path} not found")
    try:
        with open(path, newline="") as f:
            rows = list(csv.reader(f))
    except OSError as e:
        raise InputError(f"cannot read {path}: {e}")
    rows = [r for r in rows if any(c.strip() for c in r)]
    if not rows:
        return {c: [] for c in columns}
    header = [h.strip() for h in rows[0]]
    missing = [c for c in columns if c not in header]
    if missing:
        raise InputError(f"{path}: missing column(s) {', '.join(missing)} "
                         f"(header: {', '.join(header)})")
    index = {c: header.index(c) for c in columns}
    data = {c: [] for c in columns}
    for n, r in enumerate(rows[1:], start=2):
        try:
            values = {c: float(r[i]) for c, i in index.items()}
        except (IndexError, ValueError):
            # a short or garbled last line of a file being written: skip it
            print(f"plot_fracture.py: warning: {path} line {n} skipped: {','.join(r)}",
                  file=sys.stderr)
            continue
        for c in columns:
            data[c].append(values[c])
    return data


def read_summary(directory):
    """summary.json as a dict; {} (with a warning) if absent or unreadable."""
    path = os.path.join(directory, "summary.json")
    if not os.path.isfile(path):
        return {}
    try:
        with open(path) as f:
            summary = json.load(f)
        return summary if isinstance(summary, dict) else {}
    except (OSError, ValueError) as e:
        print(f"plot_fracture.py: warning: {path} ignored: {e}", file=sys.stderr)
        return {}


def number(summary, key):
    """A finite float from summary[key], or None."""
    try:
        value = float(summary.get(key))
    except (TypeError, ValueError):
        return None
    return value if math.isfinite(value) else None


def save_atomically(fig, path):
    directory = os.path.dirname(os.path.abspath(path))
    fd, tmp = tempfile.mkstemp(prefix="." + os.path.basename(path) + ".", suffix=".tmp",
                               dir=directory)
    try:
        with os.fdopen(fd, "wb") as f:
            fig.savefig(f, format="png", dpi=120)
        os.chmod(tmp, 0o644)
        os.replace(tmp, path)
    except BaseException:
        if os.path.exists(tmp):
            os.remove(tmp)
        raise
    finally:
        plt.close(fig)
    print("wrote", path)


def finish_plot(fig, ax, title, path):
    """Title, grid and legend as every plot here has them, then the PNG."""
    ax.set_title(title, fontsize=9)
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8, loc="upper left")
    fig.tight_layout()
    save_atomically(fig, path)


def style(n):
    """Markers when there are too few points to see a line."""
    return {"marker": "o", "ms": 4} if n <= 3 else {}


def mark_no_data(ax, text="no data yet"):
    ax.text(0.5, 0.5, text, transform=ax.transAxes, ha="center", va="center",
            fontsize=11, color="0.4")


def mark_initiation(ax, summary):
    t0 = number(summary, "crack_initiation_time")
    if t0 is not None:
        ax.axvline(t0 * 1e6, color="0.5", ls=":", lw=1,
                   label=f"crack initiation {t0 * 1e6:.1f} us")


def energy_unit(values):
    peak = max((abs(v) for v in values if math.isfinite(v)), default=0.0)
    for unit, scale in (("J", 1.0), ("mJ", 1e-3), ("uJ", 1e-6)):
        if peak >= scale:
            return unit, scale
    return "uJ", 1e-6


def plot_run(directory):
    if not os.path.isdir(directory):
        raise InputError(f"output directory {directory} not found")
    crack = read_series(os.path.join(directory, "crack.csv"), CRACK_COLUMNS)
    energy = read_series(os.path.join(directory, "energy.csv"), ENERGY_COLUMNS)
    summary = read_summary(directory)
    name = os.path.basename(os.path.normpath(directory))
    t_us = [t * 1e6 for t in crack["time"]]

    # Crack area
    fig, ax = plt.subplots(figsize=(6.4, 4.2))
    area = [a * 1e6 for a in crack["crack_area"]]
    ax.plot(t_us, area, "-", color="C0", label="crack area", **style(len(t_us)))
    mark_initiation(ax, summary)
    if not t_us:
        mark_no_data(ax, "no crack data yet")
    ax.set_xlabel("time (us)")
    ax.set_ylabel("crack area (mm$^2$)")
    finish_plot(fig, ax, f"{name}: crack surface area", os.path.join(directory, "crack_area.png"))

    # Crack speed, against 0.35 c_R (the paper: no branching below it)
    fig, ax = plt.subplots(figsize=(6.4, 4.2))
    ax.plot(t_us, crack["crack_speed"], "-", color="C1", label="apparent crack speed",
            **style(len(t_us)))
    c_r = number(summary, "rayleigh_wave_speed")
    if c_r is not None and c_r > 0:
        ax.axhline(0.35 * c_r, color="k", ls="--", lw=1,
                   label=f"0.35 $c_R$ = {0.35 * c_r:.0f} m/s ($c_R$ = {c_r:.0f} m/s)")
        right = ax.secondary_yaxis("right", functions=(lambda v: v / c_r, lambda r: r * c_r))
        right.set_ylabel("speed / $c_R$")
        if not crack["crack_speed"]:
            ax.set_ylim(0, 0.5 * c_r)
    else:
        ax.text(0.99, 0.98, "c_R not in summary.json: no 0.35 c_R line", transform=ax.transAxes,
                ha="right", va="top", fontsize=7, color="0.4")
    mark_initiation(ax, summary)
    if not t_us:
        mark_no_data(ax, "no crack data yet")
    ax.set_xlabel("time (us)")
    ax.set_ylabel("crack speed (m/s)")
    finish_plot(fig, ax, f"{name}: apparent crack speed (area rate / thickness)",
                os.path.join(directory, "crack_speed.png"))

    # Crack front and branches (crack.csv of clbc with crack-front tracking)
    try:
        front = read_series(os.path.join(directory, "crack.csv"), FRONT_COLUMNS)
    except InputError:
        front = None
    if front is not None:
        fig, ax = plt.subplots(figsize=(6.4, 4.2))
        tf = [t * 1e6 for t in front["time"]]
        ax.plot(tf, [p * 1e3 for p in front["front_position"]], "-", color="C0",
                label="front position", **style(len(tf)))
        ax.set_xlabel("time (us)")
        ax.set_ylabel("front position from the notch tip (mm)")
        right = ax.twinx()
        right.step(tf, front["n_branches"], where="post", color="C3", lw=1, label="branches")
        right.set_ylabel("branches cut by the section", color="C3")
        right.set_ylim(0, max([2] + front["n_branches"]) + 1)
        fb = number(summary, "first_branch_time")
        if fb is not None:
            ax.axvline(fb * 1e6, color="C3", ls=":", lw=1,
                       label=f"first branch seen, {fb * 1e6:.1f} us")
        mark_initiation(ax, summary)
        if not tf:
            mark_no_data(ax, "no crack data yet")
        finish_plot(fig, ax, f"{name}: crack front and branches",
                    os.path.join(directory, "crack_front.png"))

    # Roughness against crack length (the crack speed is in crack_front.png)
    rough_csv = os.path.join(directory, "roughness.csv")
    if os.path.isfile(rough_csv):
        r = read_series(rough_csv, ROUGHNESS_COLUMNS)
        fig, ax = plt.subplots(figsize=(6.4, 4.2))
        mid = [0.5 * (a + b) * 1e3 for a, b in zip(r["window_start"], r["window_end"])]
        ax.plot(mid, [v * 1e3 for v in r["rms_roughness"]], "o-", color="C0", ms=3,
                label="RMS roughness")
        ax.set_xlabel("crack length from the notch tip (mm)")
        ax.set_ylabel("RMS roughness (mm)")
        if not mid:
            mark_no_data(ax, "no facets")
        finish_plot(fig, ax, f"{name}: crack-face roughness per window",
                    os.path.join(directory, "roughness.png"))

    # Energies
    fig, ax = plt.subplots(figsize=(6.4, 4.2))
    te_us = [t * 1e6 for t in energy["time"]]
    keys = [("kinetic", "kinetic"), ("strain", "strain"),
            ("external_work", "external work"), ("residual", "residual (balance error)")]
    unit, scale = energy_unit([v for k, _ in keys for v in energy[k]])
    for (key, label), color in zip(keys, ("C0", "C1", "C2", "C3")):
        ax.plot(te_us, [v / scale for v in energy[key]], "-", color=color, label=label,
                **style(len(te_us)))
    mark_initiation(ax, summary)
    if not te_us:
        mark_no_data(ax)
    ax.set_xlabel("time (us)")
    ax.set_ylabel(f"energy ({unit})")
    finish_plot(fig, ax, f"{name}: energy balance", os.path.join(directory, "energy.png"))


def plot_compare(specs, out):
    runs = []
    for spec in specs:
        directory, _, label = spec.partition("=")
        if not os.path.isdir(directory):
            raise InputError(f"output directory {directory} not found")
        crack = read_series(os.path.join(directory, "crack.csv"), CRACK_COLUMNS)
        runs.append((directory, label or os.path.basename(os.path.normpath(directory)),
                     crack, read_summary(directory)))
    out_dir = os.path.dirname(os.path.abspath(out))
    if not os.path.isdir(out_dir):
        raise InputError(f"directory of --out {out} not found")
    fig, ax = plt.subplots(figsize=(6.4, 4.2))
    for k, (directory, label, crack, summary) in enumerate(runs):
        color = f"C{k % 10}"
        t_us = [t * 1e6 for t in crack["time"]]
        t0 = number(summary, "crack_initiation_time")
        if t0 is not None:
            label += f" (initiation {t0 * 1e6:.0f} us)"
            ax.axvline(t0 * 1e6, color=color, ls=":", lw=1)
        if not t_us:
            label += " (no crack data)"
        ax.plot(t_us, [a * 1e6 for a in crack["crack_area"]], "-", color=color, label=label,
                **style(len(t_us)))
    ax.set_xlabel("time (us)")
    ax.set_ylabel("crack area (mm$^2$)")
    finish_plot(fig, ax, "Crack surface area", out)


def main():
    parser = argparse.ArgumentParser(
        description="Plots crack.csv / energy.csv of clbc dynamic-fracture runs.",
        epilog="See doc/cookbooks/beam.md.")
    parser.add_argument("directory", nargs="?", help="a run's Output/Directory")
    parser.add_argument("--compare", nargs="+", metavar="DIR[=label]",
                        help="overlay the crack area of these runs into --out")
    parser.add_argument("--out", help="the PNG written by --compare")
    args = parser.parse_args()
    try:
        if args.compare:
            if args.directory:
                parser.error("give either a directory or --compare, not both")
            if not args.out:
                parser.error("--compare needs --out FILE.png")
            plot_compare(args.compare, args.out)
        else:
            if not args.directory:
                parser.error("give an output directory (or --compare ... --out ...)")
            if args.out:
                parser.error("--out is only for --compare")
            plot_run(args.directory)
    except InputError as e:
        sys.exit(f"plot_fracture.py: error: {e}")


if __name__ == "__main__":
    main()
