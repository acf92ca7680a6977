#!/usr/bin/env python3
"""A parameter study: clbc on every combination of the values given for some
entries of an input file, runs in parallel where the cores allow, their
summary.json keys collected into one CSV and, on request, one key plotted
against one entry.

    scripts/study.py parameters/beam_case_I.prm \\
        --vary "Material/Poisson ratio" 0.10 0.20 0.25 \\
        --set "Time/End time=300e-6" \\
        --keys crack_initiation_time max_crack_speed_over_rayleigh \\
        --plot crack_initiation_time --against "Material/Poisson ratio" \\
        --out output/study_nu

Every --vary adds an axis of the grid (its entry, then its values); --set
entries apply to every run. Run i writes to OUT/run_<i>/ (its summary.json,
series and log.txt); OUT/study.csv has one row per run: the run, its
directory, exit code and status, the varied entries' values, then the keys
(nested keys as "a.b"; lists as JSON). A run that does not complete keeps its
row (clbc's status, or "failed", the exit code, its log) and makes the script
exit with 2 after the others have run. --resume reuses runs whose
summary.json says "completed" with the same input file and entries (an
edited input file is not noticed: use a new --out).

Each run is `clbc INPUT --set ...` (under `mpirun -np R` with --ranks R);
--jobs runs that many at once (default: the cores divided by the ranks).
"""
import argparse
import concurrent.futures
import csv
import itertools
import json
import os
import shutil
import subprocess
import sys
import tempfile
import time

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(HERE)

DEFAULT_KEYS = ["n_cells", "crack_initiated", "crack_initiation_time", "mean_crack_speed_over_rayleigh",
                "max_crack_speed_over_rayleigh", "final_crack_area", "wall_time_s"]


def parse_args(argv):
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0],
                                formatter_class=argparse.RawDescriptionHelpFormatter, epilog=__doc__)
    p.add_argument("input", help="the .prm file every run starts from")
    p.add_argument("--vary", nargs="+", action="append", default=[], metavar=("ENTRY", "VALUE"),
                   help='an entry path ("Section/Entry") and its values; repeat for more axes')
    p.add_argument("--set", action="append", default=[], metavar="ENTRY=VALUE",
                   help="an override for every run (as clbc --set)")
    p.add_argument("--keys", nargs="+", default=None,
                   help="summary.json keys for the CSV (default: %s)" % " ".join(DEFAULT_KEYS))
    p.add_argument("--out", default=os.path.join("output", "study"), help="the study's directory")
    p.add_argument("--ranks", type=int, default=1, help="MPI ranks per run")
    p.add_argument("--jobs", type=int, default=0, help="runs at once (0: cores / ranks)")
    p.add_argument("--clbc", default=os.path.join(ROOT, "build", "clbc"))
    p.add_argument("--mpiexec", default="mpirun")
    p.add_argument("--resume", action="store_true", help="reuse completed runs with the same entries")
    p.add_argument("--plot", metavar="KEY", help="plot KEY against --against into OUT/study.png")
    p.add_argument("--against", metavar="ENTRY", help="the varied entry on the plot's x axis (default: the first)")
    a = p.parse_args(argv)
    for v in a.vary:
        if "=" in v[0]:
            p.error(f"--vary {v[0]!r}: give the entry and its values as separate words, "
                    f"e.g. --vary \"Material/Poisson ratio\" 0.1 0.2")
        if len(v) < 2:
            p.error('--vary needs an entry and at least one value, e.g. --vary "Material/Poisson ratio" 0.1 0.2')
    entries = [v[0] for v in a.vary]
    if len(set(entries)) != len(entries):
        p.error("an entry is given to --vary twice")
    for s in a.set:
        if "=" not in s:
            p.error(f"--set {s!r}: expected ENTRY=VALUE")
        if s.split("=", 1)[0].strip() in entries:
            p.error(f"--set {s!r}: the entry is also varied")
        if s.split("=", 1)[0].strip() == "Output/Directory":
            p.error("--set Output/Directory: each run's directory is OUT/run_<i>")
    if a.against is not None and a.against not in entries:
        p.error(f"--against {a.against!r} is not a varied entry ({', '.join(entries) or 'none'})")
    if a.plot and not entries:
        p.error("--plot needs a varied entry")
    if not os.path.isfile(a.input):
        p.error(f"input file {a.input!r} does not exist")
    if not os.access(a.clbc, os.X_OK):
        p.error(f"clbc executable {a.clbc!r} not found (build it, or give --clbc)")
    if a.ranks < 1 or a.jobs < 0:
        p.error("--ranks must be at least 1 and --jobs at least 0")
    if a.ranks > 1 and shutil.which(a.mpiexec) is None:
        p.error(f"--ranks {a.ranks}: MPI launcher {a.mpiexec!r} not found (give --mpiexec)")
    return a


def flatten(d, prefix=""):
    out = {}
    for k, v in d.items():
        if isinstance(v, dict):
            out.update(flatten(v, prefix + k + "."))
        else:
            out[prefix + k] = v
    return out


def run_one(a, index, combo, entries):
    out = os.path.join(a.out, f"run_{index:03d}")
    sets = [f"{e}={v}" for e, v in zip(entries, combo)] + a.set
    summary_file = os.path.join(out, "summary.json")
    if a.resume and os.path.isfile(summary_file):
        try:
            with open(summary_file) as f:
                s = json.load(f)
            if s.get("status") == "completed" and s.get("input_file") == os.path.abspath(a.input) and sorted(
                    s.get("overrides", [])) == sorted(sets + ["Output/Directory=" + os.path.abspath(out)]):
                return index, 0, s, "reused"
        except (OSError, ValueError):
            pass
    os.makedirs(out, exist_ok=True)
    if os.path.exists(summary_file):
        os.remove(summary_file)  # never read a previous run's summary as this one's
    cmd = [a.clbc, a.input, "--set", "Output/Directory=" + os.path.abspath(out)]
    for s in sets:
        cmd += ["--set", s]
    if a.ranks > 1:
        cmd = [a.mpiexec, "-np", str(a.ranks), "--oversubscribe"] + (
            ["--allow-run-as-root"] if os.geteuid() == 0 else []) + cmd
    with open(os.path.join(out, "log.txt"), "w") as log:
        log.write(" ".join(f"'{c}'" if " " in c else c for c in cmd) + "\n")
        log.flush()
        # a TMPDIR per run: Open MPI's session directory lives there, and runs
        # side by side that share one race in MPI_Init (open-mpi/ompi#8510)
        try:
            with tempfile.TemporaryDirectory(prefix="clbc-study-") as tmp:
                rc = subprocess.run(cmd, stdout=log, stderr=subprocess.STDOUT,
                                    env=dict(os.environ, TMPDIR=tmp)).returncode
        except OSError as e:  # the program could not be started
            log.write(f"cannot run {cmd[0]}: {e}\n")
            rc = 127
    s = {}
    if os.path.isfile(summary_file):
        try:
            with open(summary_file) as f:
                s = json.load(f)
        except (OSError, ValueError):
            s = {}
    return index, rc, s, "ran"


def write_csv(path, header, rows):
    tmp = path + ".part"
    with open(tmp, "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(header)
        w.writerows(rows)
    os.replace(tmp, path)


def cell(v):
    if v is None:
        return ""
    if isinstance(v, bool):
        return json.dumps(v)
    if isinstance(v, (list, dict)):
        return json.dumps(v)
    return v


def plot(a, entries, grid, results, path):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    x_entry = a.against or entries[0]
    xi = entries.index(x_entry)
    others = [i for i in range(len(entries)) if i != xi]
    series = {}
    for index, combo in enumerate(grid):
        s = results.get(index, {})
        y = flatten(s).get(a.plot) if s.get("status") == "completed" else None
        try:
            x, y = float(combo[xi]), float(y)
        except (TypeError, ValueError):
            continue
        label = ", ".join(f"{entries[i].split('/')[-1]} = {combo[i]}" for i in others)
        series.setdefault(label, []).append((x, y))
    fig, ax = plt.subplots(figsize=(6, 4))
    for label, pts in series.items():
        pts.sort()
        ax.plot([p[0] for p in pts], [p[1] for p in pts], "o-", label=label or None)
    ax.set_xlabel(x_entry)
    ax.set_ylabel(a.plot)
    if any(series):
        ax.legend()
    ax.grid(True, alpha=0.3)
    fig.tight_layout()
    fig.savefig(path + ".part.png", dpi=120)
    plt.close(fig)
    os.replace(path + ".part.png", path)


def main(argv):
    a = parse_args(argv)
    entries = [v[0] for v in a.vary]
    grid = list(itertools.product(*[v[1:] for v in a.vary])) if a.vary else [()]
    fixed = ["run", "directory", "exit_code", "status"]
    keys = [k for k in (a.keys or DEFAULT_KEYS) if k not in fixed and k not in entries]
    jobs = a.jobs or max(1, (os.cpu_count() or 1) // a.ranks)
    if jobs * a.ranks > (os.cpu_count() or 1):
        print(f"note: {jobs} runs of {a.ranks} rank(s) on {os.cpu_count()} cores: they will share cores",
              file=sys.stderr)
    os.makedirs(a.out, exist_ok=True)
    print(f"study: {len(grid)} run(s) of {a.input}, {jobs} at once, {a.ranks} rank(s) each; in {a.out}")
    results, codes, how = {}, {}, {}
    t0 = time.time()
    with concurrent.futures.ThreadPoolExecutor(max_workers=jobs) as pool:
        futures = [pool.submit(run_one, a, i, combo, entries) for i, combo in enumerate(grid)]
        for done, fut in enumerate(concurrent.futures.as_completed(futures), 1):
            index, rc, s, h = fut.result()
            results[index], codes[index], how[index] = s, rc, h
            status = s.get("status", "no summary.json") + (f" (exit {rc})" if rc else "")
            print(f"  [{done}/{len(grid)}] run_{index:03d} "
                  + ", ".join(f"{e} = {v}" for e, v in zip(entries, grid[index]))
                  + f": {status}{' (reused)' if h == 'reused' else ''}  [{time.time() - t0:.0f} s]", flush=True)
    header = fixed + entries + keys
    rows = []
    for index, combo in enumerate(grid):
        s, rc = results[index], codes[index]
        flat = flatten(s)
        # clbc's own status where it wrote one (completed, incomplete,
        # interrupted, failed), else failed
        status = s.get("status", "failed")
        rows.append([index, os.path.join(a.out, f"run_{index:03d}"), rc, status] + list(combo)
                    + [cell(flat.get(k)) for k in keys])
    csv_path = os.path.join(a.out, "study.csv")
    write_csv(csv_path, header, rows)
    print(f"wrote {csv_path}")
    unknown = [k for k in keys if not any(k in flatten(s) for s in results.values())]
    if unknown:
        print("note: no run's summary.json has the key(s) " + ", ".join(unknown), file=sys.stderr)
    code = 0
    failed = [i for i in codes if codes[i] != 0 or results[i].get("status") != "completed"]
    if failed:
        print(f"error: {len(failed)} of {len(grid)} run(s) did not complete: "
              + ", ".join(f"run_{i:03d} (exit {codes[i]}, {results[i].get('status', 'no summary.json')}, see "
                          f"{os.path.join(a.out, f'run_{i:03d}', 'log.txt')})" for i in sorted(failed)),
              file=sys.stderr)
        code = 2
    if a.plot:
        png = os.path.join(a.out, "study.png")
        try:
            plot(a, entries, grid, results, png)
            print(f"wrote {png}")
        except ImportError:
            print("error: --plot needs matplotlib (Debian: python3-matplotlib); study.csv is written",
                  file=sys.stderr)
            code = code or 1
    return code


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
