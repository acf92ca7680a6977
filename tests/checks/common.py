"""Shared helpers of the physics checks: run clbc, read summary.json."""
import argparse
import json
import os
import shutil
import subprocess
import sys


def arguments(extra=None):
    p = argparse.ArgumentParser()
    p.add_argument("--clbc", required=True)
    p.add_argument("--mpiexec", default="mpiexec")
    p.add_argument("--source", required=True)
    p.add_argument("--work", required=True)
    # entries every run of the check gets (e.g. the reduced path's
    # 'Potential/Reference cosine precision=single'), after its own
    p.add_argument("--set", action="append", default=[], dest="extra_sets")
    if extra:
        extra(p)
    a = p.parse_args()
    if os.path.isdir(a.work):
        shutil.rmtree(a.work)
    os.makedirs(a.work)
    return a


def run(args, prm, sets, out, ranks=1, expect_exit=0):
    """Runs clbc on prm (path relative to the source tree, or None for the
    built-in defaults) with --set overrides; returns summary.json as a dict.
    expect_exit: the exit status required, or a tuple of those allowed."""
    cmd = [args.clbc]
    if ranks > 1:
        cmd = [args.mpiexec, "-n", str(ranks), "--allow-run-as-root", "--oversubscribe"] + cmd
    if prm:
        cmd.append(os.path.join(args.source, prm))
    directory = os.path.join(args.work, out)
    for s in list(sets) + list(getattr(args, "extra_sets", [])) + ["Output/Directory=" + directory]:
        cmd += ["--set", s]
    r = subprocess.run(cmd, capture_output=True, text=True, cwd=args.work)
    sys.stdout.write(r.stdout)
    sys.stderr.write(r.stderr)
    if r.returncode not in (expect_exit if isinstance(expect_exit, tuple) else (expect_exit,)):
        fail(f"{' '.join(cmd)} exited with {r.returncode}, expected {expect_exit}")
    with open(os.path.join(directory, "summary.json")) as f:
        return json.load(f)


failures = []


def check(ok, message):
    print(("PASS " if ok else "FAIL ") + message)
    if not ok:
        failures.append(message)


def fail(message):
    print("FAIL " + message)
    sys.exit(1)


def finish():
    if failures:
        print(f"{len(failures)} check(s) failed")
        sys.exit(1)
    print("all checks passed")
