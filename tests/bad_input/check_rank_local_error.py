"""An error on one rank alone ends the whole job (MPI_Abort), at once.

The other rank goes on into the collective calls of the run and would wait
there for ever; the rank that failed must say so, record 'failed' in
summary.json and abort the job. The error is the driver's test hook
(CLBC_TEST_FAIL_ON_RANK=r: a std::logic_error on rank r right after the
set-up of the mesh), on rank 1 (summary.json written by rank 1) and on rank 0.
Each case has 60 s, far above its few seconds: a hang fails it (the run is
then killed), it does not stall the suite.

  check_rank_local_error.py --list          the case names
  check_rank_local_error.py --case NAME ... run one case
"""
import argparse
import json
import os
import shutil
import signal
import subprocess
import sys

PRM = """subsection Mesh
  set Box subdivisions = 4, 2, 2
  set Node sets = bottom: 0, 0, 0, 1, 1, 0
end
subsection Problem
  set Type = dynamic fracture
end
subsection Loads
  set Prescribed displacement = bottom: z: 0
  set Prescribed velocity = 5: z: 0.01
end
subsection Time
  set End time = 5e-4
  set Time step = 0
end
subsection Output
  set Directory = out
  set Write VTU = false
end
"""
CASES = {"logic_error_on_rank_1": 1, "logic_error_on_rank_0": 0}
TIMEOUT = 60


def main():
    p = argparse.ArgumentParser()
    p.add_argument("--list", action="store_true")
    p.add_argument("--case")
    p.add_argument("--clbc")
    p.add_argument("--mpiexec")
    p.add_argument("--source")
    p.add_argument("--work")
    a = p.parse_args()
    if a.list:
        print("\n".join(CASES))
        return
    rank = CASES[a.case]
    if os.path.isdir(a.work):
        shutil.rmtree(a.work)
    os.makedirs(a.work)
    with open(os.path.join(a.work, "input.prm"), "w") as f:
        f.write(PRM)
    # a stale summary of an earlier run must not survive as the record
    os.makedirs(os.path.join(a.work, "out"))
    with open(os.path.join(a.work, "out", "summary.json"), "w") as f:
        json.dump({"status": "completed"}, f)
    cmd = [a.mpiexec, "-n", "2", "--allow-run-as-root", "--oversubscribe", a.clbc, "input.prm"]
    env = dict(os.environ, CLBC_TEST_FAIL_ON_RANK=str(rank))
    r = subprocess.Popen(cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, cwd=a.work,
                         env=env, start_new_session=True)
    ok = True
    try:
        stdout, stderr = r.communicate(timeout=TIMEOUT)
    except subprocess.TimeoutExpired:
        os.killpg(r.pid, signal.SIGTERM)
        try:
            stdout, stderr = r.communicate(timeout=15)
        except subprocess.TimeoutExpired:
            os.killpg(r.pid, signal.SIGKILL)
            stdout, stderr = r.communicate()
        print(f"FAIL no exit within {TIMEOUT} s (the other rank waits in a collective call); killed")
        ok = False
    print("exit code:", r.returncode)
    print("stdout:", stdout)
    print("stderr:", stderr)
    if r.returncode == 0 or r.returncode is None:
        print(f"FAIL expected a non-zero exit, got {r.returncode}")
        ok = False
    for frag in [f"clbc: error on rank {rank} of 2 alone", "CLBC_TEST_FAIL_ON_RANK", "ending the job"]:
        if frag not in stderr:
            print(f"FAIL the message does not contain '{frag}'")
            ok = False
    with open(os.path.join(a.work, "out", "summary.json")) as f:
        summary = json.load(f)
    if summary.get("status") != "failed" or f"rank {rank} of 2" not in summary.get("error", ""):
        print(f"FAIL summary.json says '{summary.get('status')}', error '{summary.get('error')}'")
        ok = False
    left = [f for f in os.listdir(os.path.join(a.work, "out")) if ".tmp" in f]
    if left:
        print("FAIL temporary files left:", left)
        ok = False
    print("PASS" if ok else "FAILED")
    sys.exit(0 if ok else 1)


if __name__ == "__main__":
    main()
