#!/usr/bin/env python3
"""Tabulates the branching of clbc dynamic-fracture runs against the paper's
Section 7.3 statements, from each run's summary.json and crack.csv:

    scripts/branching_report.py DIR [DIR ...]

Per run: crack start time and place, the crack speed before the first branch
(the least-squares slope of crack.csv front_position against time from the
start to the time the front passed the branch point, over c_R), the local
speed before the branch (the paper: it drops just before a branch): the
slope over a sliding 3 us window (the front moves in jumps of about a cell,
0.8 mm, every 0.5-1 us, so 3 us hold a few of them), its peak in the 8 us
before the branch point was passed and its lowest value after that peak,
the first branch's time and place, and the most branches.
Markdown on standard output; exit 1 if a directory lacks its files.
"""
import csv
import json
import math
import os
import sys


def slope(ts, xs):
    n = len(ts)
    if n < 3:
        return float("nan")
    mt, mx = sum(ts) / n, sum(xs) / n
    stt = sum((t - mt) ** 2 for t in ts)
    return sum((t - mt) * (x - mx) for t, x in zip(ts, xs)) / stt if stt > 0 else float("nan")


def report(directory):
    with open(os.path.join(directory, "summary.json")) as f:
        s = json.load(f)
    rows = []
    with open(os.path.join(directory, "crack.csv"), newline="") as f:
        for r in csv.DictReader(f):
            rows.append((float(r["time"]), float(r["front_position"])))
    c_r = s["rayleigh_wave_speed"]
    t0 = s.get("crack_initiation_time")
    tb = s.get("first_branch_time")
    out = {"run": os.path.basename(os.path.normpath(directory)), "cells": s.get("n_cells"),
           "start_us": t0 * 1e6 if t0 is not None else float("nan"),
           "start_mm": [v * 1e3 for v in s["crack_initiation_position"]] if t0 is not None else None,
           "branch_us": tb * 1e6 if tb is not None else float("nan"),
           "branch_mm": [v * 1e3 for v in s["first_branch_position"]] if tb is not None else None,
           "max_branches": s.get("max_branches"), "v": float("nan"), "v_peak": float("nan"),
           "t_peak": float("nan"), "v_dip": float("nan"), "t_dip": float("nan"), "t_pass": float("nan")}
    if t0 is not None:
        notch = None
        with open(os.path.join(directory, "parameters_used.prm")) as f:
            text = f.read()
        # the reach of the branch point: along the tip direction from the notch tip
        def vec(key):
            for line in text.splitlines():
                if line.strip().startswith("set " + key):
                    return [float(v) for v in line.split("=", 1)[1].split(",")]
        notch, d = vec("Notch tip"), vec("Tip direction")
        n = math.sqrt(sum(v * v for v in d))
        d = [v / n for v in d]
        end = float("inf")
        if tb is not None:
            reach = sum((p - q) * e for p, q, e in zip(s["first_branch_position"], notch, d))
            passed = [t for t, x in rows if not math.isnan(x) and x >= reach]
            end = passed[0] if passed else tb
            out["t_pass"] = end * 1e6
        pts = [(t, x) for t, x in rows if t0 <= t <= end and not math.isnan(x)]
        if pts:
            out["v"] = slope([t for t, _ in pts], [x for _, x in pts]) / c_r
            # the local speed: a 3 us sliding slope every 0.25 us
            local = []
            tc = t0 + 1.5e-6
            while tc <= end:
                w = [(t, x) for t, x in pts if tc - 1.5e-6 <= t < tc + 1.5e-6]
                local.append((tc, slope([t for t, _ in w], [x for _, x in w]) / c_r))
                tc += 0.25e-6
            before = [(t, v) for t, v in local if t >= end - 8e-6 and not math.isnan(v)]
            if before:
                k = max(range(len(before)), key=lambda i: before[i][1])
                out["v_peak"], out["t_peak"] = before[k][1], before[k][0] * 1e6
                dip = min(before[k:], key=lambda p: p[1])
                out["v_dip"], out["t_dip"] = dip[1], dip[0] * 1e6
    return out


def fmt(p):
    return "-" if p is None else "(" + ", ".join(f"{v:.1f}" for v in p) + ")"


def main():
    if len(sys.argv) < 2:
        sys.exit(__doc__)
    print("| run | cells | start (us) | start at (mm) | v before 1st branch / c_R | "
          "local peak / c_R (us) | then lowest / c_R (us) | branch point passed (us) | "
          "1st branch seen (us) | branch point (mm) | max branches |")
    print("|---|---|---|---|---|---|---|---|---|---|---|")
    for d in sys.argv[1:]:
        try:
            r = report(d)
        except (OSError, KeyError, ValueError) as e:
            print(f"branching_report.py: error: {d}: {e}", file=sys.stderr)
            sys.exit(1)
        print(f"| {r['run']} | {r['cells']} | {r['start_us']:.1f} | {fmt(r['start_mm'])} | "
              f"{r['v']:.2f} | {r['v_peak']:.2f} ({r['t_peak']:.1f}) | {r['v_dip']:.2f} ({r['t_dip']:.1f}) | "
              f"{r['t_pass']:.1f} | {r['branch_us']:.1f} | {fmt(r['branch_mm'])} | {r['max_branches']} |")


if __name__ == "__main__":
    main()
