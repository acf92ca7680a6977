"""Signals as batch systems send them (io::StopSignals).

The run: the breaking bar of check.checkpoint_restart (1280 cells), run on
for 1900 steps (about 1.3 s of stepping on 2 ranks here), a progress line
every 10 steps. The signal goes out when the test reads the first progress
line, which mpirun's output forwarding may deliver late on a loaded
machine: with the bar's 190 steps (0.13 s) the run was over before the
signal under ctest -j3 beside two heavy checks; 1900 steps leave a margin.

1. SIGTERM to both ranks at once, then SIGTERM again to both while the
   checkpoint is being written (Slurm signals every process and mpirun
   forwards the same signal: the repeat comes seconds later, during the
   write of a large checkpoint). The write is made slow by the test hook
   CLBC_TEST_CHECKPOINT_DELAY_S (every rank waits with the file written
   under its temporary name); the repeat is sent once that temporary file
   exists. The run must still end with exit code 3, summary.json
   'interrupted', the checkpoint complete under its name (no temporary file
   left), and the restart from it must finish the run with the same
   energy.csv as a straight run, byte for byte.
2. SIGUSR1 (Slurm's '--signal=USR1@120') to the process on 1 rank, and to
   mpirun on 2 ranks (Open MPI forwards SIGUSR1 to the ranks): a checkpoint,
   exit code 3, "stopped by SIGUSR1", a restart that completes.

Every run has 60 s (a few seconds each): a hang fails the check.
"""
import glob
import json
import os
import re
import signal
import subprocess
import threading
import time

from common import arguments, check, fail, finish

args = arguments()
dt = 1.2e-7
STEPS = 1900
BAR = [
    "Problem/Type=dynamic fracture",
    "Mesh/Box upper corner=0.04, 0.01, 0.01", "Mesh/Box subdivisions=16, 4, 4",
    "Material/Young modulus=50e9", "Material/Poisson ratio=0.2", "Material/Density=2400",
    "Material/Crack strain=1.3e-4", "Potential/Type=nonlinear", "Potential/Cut-off=1.0114",
    "Loads/Prescribed velocity=0: x: -0.5 * min(t / 2e-6, 1); 1: x: 0.5 * min(t / 2e-6, 1)",
    f"Time/Time step={dt}", f"Time/End time={STEPS * dt}",
    "Fracture/Thickness=0.01", "Fracture/Notch tip=0.02, 0.005, 0.005", "Fracture/Tip direction=0, 1, 0",
    "Output/Series interval=10", "Output/Write VTU=false", "Output/Progress interval=0"]
PROGRESS = re.compile(r"^\s+\d+\s+\d\.\d{4}e[-+]\d+\s")
TIMEOUT = 60


def command(ranks, directory, restart=None):
    cmd = [args.clbc] if ranks == 1 else [args.mpiexec, "-n", str(ranks), "--allow-run-as-root",
                                          "--oversubscribe", args.clbc]
    for s in BAR + ["Output/Directory=" + directory]:
        cmd += ["--set", s]
    return cmd + (["--restart", restart] if restart else [])


def wait(p, label):
    try:
        out, err = p.communicate(timeout=TIMEOUT)
    except subprocess.TimeoutExpired:
        os.killpg(p.pid, signal.SIGKILL)
        p.communicate()
        fail(f"{label}: no exit within {TIMEOUT} s; killed")
    return out, err


def run(ranks, directory, restart=None, env=None):
    p = subprocess.Popen(command(ranks, directory, restart), stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                         text=True, cwd=args.work, env=env, start_new_session=True)
    out, err = wait(p, directory)
    return p.returncode, out, err


def ranks_of(p, ranks):
    """The pids of the clbc processes (mpirun's children, or the process)."""
    if ranks == 1:
        return [p.pid]
    r = subprocess.run(["pgrep", "-P", str(p.pid)], capture_output=True, text=True)
    return [int(x) for x in r.stdout.split()]


def interrupted(label, ranks, directory, first, repeat=None, to_mpirun=False, delay=0):
    """Runs the bar, sends `first` at the first progress line (to mpirun, or
    to every rank), and `repeat` to every rank once the checkpoint's
    temporary file exists; returns summary.json after the checks."""
    env = dict(os.environ)
    if delay:
        env["CLBC_TEST_CHECKPOINT_DELAY_S"] = str(delay)
    p = subprocess.Popen(command(ranks, directory), stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
                         cwd=args.work, env=env, start_new_session=True)
    # a run that hangs before its first progress line would block the read
    # below: the watchdog kills it
    watchdog = threading.Timer(TIMEOUT, lambda: os.killpg(p.pid, signal.SIGKILL))
    watchdog.start()
    start, pids, repeated = time.time(), [], False
    for line in p.stdout:
        if PROGRESS.match(line):
            pids = [p.pid] if to_mpirun else ranks_of(p, ranks)
            for pid in pids:
                os.kill(pid, first)
            break
    if repeat:
        while time.time() - start < TIMEOUT and p.poll() is None:
            if glob.glob(os.path.join(directory, "checkpoint_*.h5.tmp")):
                for pid in ranks_of(p, ranks):
                    os.kill(pid, repeat)
                repeated = True
                break
            time.sleep(0.02)
    out, err = wait(p, label)
    watchdog.cancel()
    check(len(pids) == (1 if to_mpirun else ranks), f"{label}: {signal.Signals(first).name} sent to {pids}")
    if repeat:
        check(repeated, f"{label}: {signal.Signals(repeat).name} repeated to every rank during the checkpoint write")
    check(p.returncode == 3, f"{label}: exit code {p.returncode} (3: stopped after a checkpoint); {err.strip()}")
    name = signal.Signals(first).name
    check(f"stopped by {name}" in err and "--restart" in err, f"{label}: stderr says 'stopped by {name}'")
    with open(os.path.join(directory, "summary.json")) as f:
        s = json.load(f)
    last = s.get("last_checkpoint") or ""
    left = glob.glob(os.path.join(directory, "*.tmp*"))
    check(s["status"] == "interrupted" and os.path.isfile(last) and not left and 0 < s["n_time_steps"] < STEPS,
          f"{label}: summary 'interrupted' at step {s['n_time_steps']}, {os.path.basename(last)} complete, "
          f"no temporary file ({left})")
    return s


def energy(directory):
    with open(os.path.join(directory, "energy.csv")) as f:
        return f.read()


straight = {}
for ranks in (1, 2):
    d = os.path.join(args.work, f"straight_{ranks}")
    code, out, err = run(ranks, d)
    check(code == 0, f"straight run on {ranks} rank(s): exit code {code}")
    straight[ranks] = energy(d)

# 1. a repeated SIGTERM during a slow checkpoint write
d = os.path.join(args.work, "repeated_sigterm")
s = interrupted("SIGTERM twice, 2 ranks", 2, d, signal.SIGTERM, repeat=signal.SIGTERM, delay=3)
code, out, err = run(2, d, restart=s["last_checkpoint"])
check(code == 0 and energy(d) == straight[2],
      f"SIGTERM twice, 2 ranks: the restart completes (exit {code}) with the straight run's energy.csv")

# 2. SIGUSR1
for ranks in (1, 2):
    label = f"SIGUSR1, {ranks} rank(s)" + (" via mpirun" if ranks > 1 else "")
    d = os.path.join(args.work, f"sigusr1_{ranks}")
    s = interrupted(label, ranks, d, signal.SIGUSR1, to_mpirun=True)
    code, out, err = run(ranks, d, restart=s["last_checkpoint"])
    check(code == 0 and energy(d) == straight[ranks],
          f"{label}: the restart completes (exit {code}) with the straight run's energy.csv")
finish()
