"""scripts/study.py: a 2 x 2 grid of the built-in calibration check (Poisson
ratio x box size) run two at a time; each CSV row must hold its own run's
summary.json values (the measured Poisson ratio follows the one set), the
plot must be written, --resume must reuse the completed runs, and a grid
with an impossible Poisson ratio must keep the good run, mark the bad one
failed and exit 2."""
import csv
import json
import os
import subprocess
import sys

from common import arguments, check, finish

args = arguments()
study = os.path.join(args.source, "scripts", "study.py")
prm = os.path.join(args.work, "box.prm")
os.makedirs(args.work, exist_ok=True)
with open(prm, "w") as f:
    f.write("subsection Output\n  set Write VTU = false\nend\n")


def run_study(*extra):
    cmd = [sys.executable, study, prm, "--clbc", args.clbc, "--jobs", "2", *extra]
    return subprocess.run(cmd, capture_output=True, text=True)


def rows(out):
    with open(os.path.join(out, "study.csv")) as f:
        return list(csv.DictReader(f))


out = os.path.join(args.work, "grid")
grid = ["--vary", "Material/Poisson ratio", "0.1", "0.25",
        "--vary", "Mesh/Box subdivisions", "2, 2, 2", "3, 3, 3",
        "--keys", "apparent_poisson_ratio", "n_cells",
        "--plot", "apparent_poisson_ratio", "--against", "Material/Poisson ratio", "--out", out]
r = run_study(*grid)
check(r.returncode == 0, "the study runs: " + r.stderr[-500:])
table = rows(out)
check(len(table) == 4, "one row per run")
check(set(table[0]) >= {"run", "directory", "exit_code", "status", "Material/Poisson ratio",
                        "Mesh/Box subdivisions", "apparent_poisson_ratio", "n_cells"}, "the CSV's columns")
for row in table:
    with open(os.path.join(row["directory"], "summary.json")) as f:
        s = json.load(f)
    check(f"Material/Poisson ratio={row['Material/Poisson ratio']}" in s["overrides"]
          and f"Mesh/Box subdivisions={row['Mesh/Box subdivisions']}" in s["overrides"],
          f"run {row['run']} ran with its row's entries")
    check(float(row["apparent_poisson_ratio"]) == s["apparent_poisson_ratio"],
          f"run {row['run']}: the CSV holds its summary.json value")
    n = int(row["Mesh/Box subdivisions"].split(",")[0])
    check(int(row["n_cells"]) == 5 * n ** 3, f"run {row['run']}: the varied box size took effect")
# the measured Poisson ratio follows the one set (these boxes are too small to
# reproduce it: their free faces soften it), on each box size
nu = {(r["Mesh/Box subdivisions"], r["Material/Poisson ratio"]): float(r["apparent_poisson_ratio"]) for r in table}
for box in ("2, 2, 2", "3, 3, 3"):
    check(nu[(box, "0.25")] > nu[(box, "0.1")] + 0.02, f"box {box}: the varied Poisson ratio took effect")
png = os.path.join(out, "study.png")
check(os.path.isfile(png) and open(png, "rb").read(8) == b"\x89PNG\r\n\x1a\n", "the plot is a PNG")

stamp = {row["run"]: os.path.getmtime(os.path.join(row["directory"], "summary.json")) for row in table}
r = run_study(*grid, "--resume")
check(r.returncode == 0 and r.stdout.count("(reused)") == 4, "--resume reuses the completed runs")
check(all(os.path.getmtime(os.path.join(row["directory"], "summary.json")) == stamp[row["run"]]
          for row in rows(out)), "--resume leaves their files alone")

bad = os.path.join(args.work, "bad")
r = run_study("--vary", "Material/Poisson ratio", "0.2", "0.7", "--out", bad)
check(r.returncode == 2, "a failed run makes the study exit 2")
check("run_001" in r.stderr and "log.txt" in r.stderr, "the failure names the run and its log")
table = rows(bad)
check([row["status"] for row in table] == ["completed", "failed"], "the good run is kept, the bad one marked")
with open(os.path.join(table[1]["directory"], "log.txt")) as f:
    check("Poisson" in f.read(), "the failed run's log has clbc's message")

r = run_study("--vary", "Material/Poisson ratio=0.2", "--out", bad)
check(r.returncode == 2 and "separate words" in r.stderr, "a malformed --vary is refused")
finish()
