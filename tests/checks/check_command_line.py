"""--help, --version, --print-parameters (a complete .prm that reads back), and
--set reaching the entries outside validation scripts use."""
import os
import subprocess

from common import arguments, run, check, finish

args = arguments()


def clbc(*a):
    return subprocess.run([args.clbc, *a], capture_output=True, text=True, cwd=args.work)


r = clbc("--help")
check(r.returncode == 0 and "Usage: clbc" in r.stdout and "--set" in r.stdout, "--help")
r = clbc("--version")
check(r.returncode == 0 and r.stdout.startswith("clbc "), "--version")
r = clbc("--print-parameters")
check(r.returncode == 0, "--print-parameters exits 0")
text = r.stdout
for section, entry in (("Mesh", "Input file"), ("Material", "Poisson ratio"), ("Output", "Directory")):
    check(f"subsection {section}" in text and f"set {entry}" in text, f"{section}/{entry} is listed")
check("(Pa)" in text and "(m)" in text, "units are documented")
defaults = os.path.join(args.work, "defaults.prm")
with open(defaults, "w") as f:
    f.write(text)
s = run(args, defaults, ["Output/Write VTU=false"], "defaults")
check(s["status"] == "completed", "the printed defaults run as an input file")
s = run(args, None, ["Material/Poisson ratio=0.1", "Mesh/Input file=", "Output/Write VTU=false"], "set")
check("Material/Poisson ratio=0.1" in s["overrides"], "overrides are recorded in summary.json")
for key in ("version", "git_revision", "input_file", "n_cells", "n_ranks", "wall_time_s"):
    check(key in s, f"summary.json has {key}")
check(abs(s["apparent_poisson_ratio"] - 0.1) < 0.03, "--set Material/Poisson ratio takes effect")
finish()
