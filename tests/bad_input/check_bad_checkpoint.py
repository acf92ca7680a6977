"""One case per refused restart (clbc --restart FILE input.prm) and per failed
checkpoint: clbc must exit non-zero with a message naming the checkpoint and
what is wrong, within the timeout (a rank left in a collective is a failure),
and lose nothing: a refused restart leaves every file of the output
directory as it was (summary.json too); a checkpoint that cannot be written
(a full disk: RLIMIT_FSIZE, SIGXFSZ ignored) leaves the earlier checkpoint
intact and no temporary file.

Each case first runs a valid dynamic run (the built-in box of
check_bad_input's dynamic cases, 6 steps, or 3 to 'Time/End time = 2.5e-4')
that writes checkpoint_000003.h5, then spoils it once.

  check_bad_checkpoint.py --list          the case names (one ctest test each)
  check_bad_checkpoint.py --case NAME ... run one case
"""
import argparse
import glob
import hashlib
import os
import resource
import shutil
import signal
import subprocess
import sys

import h5py
import numpy as np

DYNAMIC = """subsection Mesh
  set {mesh}
  set Node sets = bottom: 0, 0, 0, 1, 1, 0
end
subsection Problem
  set Type = dynamic fracture
end
subsection Loads
  set Prescribed displacement = bottom: z: 0
  set Prescribed velocity = {velocity}
end
subsection Time
  set End time = 5e-4
  set Time step = 0
end
subsection Output
  set Directory = out
  set Write VTU = false
end
subsection Checkpoint
  set Every steps = 3
  set Keep = 5
end
"""
BOX = DYNAMIC.format(mesh="Box subdivisions = 2, 2, 2", velocity="5: z: 0.01")

# Two tetrahedra (a Gmsh 2.2 file): the same input with the second mesh is
# another mesh (one vertex moved) under the same file name.
MSH = """$MeshFormat
2.2 0 8
$EndMeshFormat
$Nodes
5
1 0 0 0
2 1 0 0
3 0 1 0
4 0 0 1
5 1 1 {z}
$EndNodes
$Elements
2
1 4 2 1 1 1 2 3 4
2 4 2 1 1 2 3 4 5
$EndElements
"""
TWO_TETS = DYNAMIC.format(mesh="Input file = two.msh", velocity="")


def ckpt(step):
    return f"out/checkpoint_{step:06d}.h5"


def truncate(work):
    shutil.copy(os.path.join(work, ckpt(3)), os.path.join(work, "truncated.h5"))
    with open(os.path.join(work, "truncated.h5"), "r+b") as f:
        f.truncate(os.path.getsize(f.name) // 2)
    return "truncated.h5"


def text_file(work):
    with open(os.path.join(work, "notes.h5"), "w") as f:
        f.write("not a checkpoint\n" * 100)
    return "notes.h5"


def foreign_hdf5(work):
    with h5py.File(os.path.join(work, "foreign.h5"), "w") as f:
        f["temperature"] = np.linspace(0.0, 1.0, 50)
        f.attrs["step"] = 3
    return "foreign.h5"


def other_version(work):
    shutil.copy(os.path.join(work, ckpt(3)), os.path.join(work, "future.h5"))
    with h5py.File(os.path.join(work, "future.h5"), "r+") as f:
        f.attrs.modify("format_version", np.uint64(99))
    return "future.h5"


def other_mesh(work):
    with open(os.path.join(work, "two.msh"), "w") as f:
        f.write(MSH.format(z=1.2))
    return ckpt(3)


def same(path):
    return lambda work: path


# name: (prm, setup --set, spoil(work) -> FILE for --restart, restart --set,
#        expected message fragments, options)
CASES = {
    "checkpoint_missing": (BOX, [], same("nowhere.h5"), [], ["nowhere.h5", "no such file"], {}),
    "checkpoint_is_a_directory": (BOX, [], same("out"), [], ["'out'", "not a file"], {}),
    "checkpoint_truncated": (BOX, [], truncate, [], ["truncated.h5", "truncated"], {}),
    "checkpoint_text_file": (BOX, [], text_file, [], ["notes.h5", "cannot open it as an HDF5 file"], {}),
    "checkpoint_foreign_hdf5": (BOX, [], foreign_hdf5, [], ["foreign.h5", "not a clbc checkpoint"], {}),
    "checkpoint_other_format_version": (BOX, [], other_version, [], ["future.h5", "format version 99"], {}),
    "checkpoint_other_input": (BOX, [], same(ckpt(3)), ["Material/Young modulus=40e9"],
                               [ckpt(3), "another input", "'Material/Young modulus'"], {}),
    "checkpoint_other_mesh": (TWO_TETS, [], other_mesh, [], [ckpt(3), "another mesh"], {"msh": True}),
    "checkpoint_end_time_before_it": (BOX, [], same(ckpt(6)), ["Time/End time=2.5e-4"],
                                      ["Time/End time", "before", ckpt(6)], {}),
    "checkpoint_static_problem": (BOX, [], same(ckpt(3)), ["Problem/Type=calibration check"],
                                  ["dynamic runs only"], {}),
    # the restart runs on to step 6, where the checkpoint does not fit
    "checkpoint_disk_full": (BOX, ["Time/End time=2.5e-4"], same(ckpt(3)), [],
                             ["checkpoint_000006.h5", "failed", "earlier checkpoints are kept"], {"full": True}),
}
for name in ("checkpoint_truncated", "checkpoint_other_mesh", "checkpoint_other_input", "checkpoint_disk_full"):
    CASES[name + "_2_ranks"] = CASES[name]


def digest(directory):
    out = {}
    for path in glob.glob(os.path.join(directory, "**", "*"), recursive=True):
        if os.path.isfile(path):
            with open(path, "rb") as f:
                out[os.path.relpath(path, directory)] = hashlib.sha256(f.read()).hexdigest()
    return out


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
    prm, setup_sets, spoil, sets, expected, options = CASES[a.case]
    if os.path.isdir(a.work):
        shutil.rmtree(a.work)
    os.makedirs(a.work)
    with open(os.path.join(a.work, "input.prm"), "w") as f:
        f.write(prm)
    if options.get("msh"):
        with open(os.path.join(a.work, "two.msh"), "w") as f:
            f.write(MSH.format(z=1))
    ranks = 2 if a.case.endswith("_2_ranks") else 1
    launcher = [a.mpiexec, "-n", "2", "--allow-run-as-root", "--oversubscribe"] if ranks == 2 else []

    def sets_of(s):
        return [x for e in s for x in ("--set", e)]
    r = subprocess.run(launcher + [a.clbc, "input.prm"] + sets_of(setup_sets), cwd=a.work,
                       capture_output=True, text=True, timeout=120)
    if r.returncode != 0 or not os.path.isfile(os.path.join(a.work, ckpt(3))):
        print(r.stdout, r.stderr)
        print("FAIL the valid run before the case did not write", ckpt(3))
        sys.exit(1)
    restart = spoil(a.work)
    before = digest(os.path.join(a.work, "out"))

    def limits():
        if options.get("full"):
            # a full disk: no file may grow past half the checkpoint's size
            signal.signal(signal.SIGXFSZ, signal.SIG_IGN)
            size = os.path.getsize(os.path.join(a.work, ckpt(3))) // 2
            resource.setrlimit(resource.RLIMIT_FSIZE, (size, size))
    cmd = launcher + [a.clbc, "--restart", restart, "input.prm"] + sets_of(sets)
    # (under the limit Open MPI must keep its own files small: PMIx's store
    # in memory, no shared-memory transport between the ranks)
    env = dict(os.environ, PMIX_MCA_gds="hash", OMPI_MCA_btl="self,tcp") if options.get("full") else None
    r = subprocess.Popen(cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, cwd=a.work,
                         start_new_session=True, preexec_fn=limits, env=env)
    ok = True
    try:
        stdout, stderr = r.communicate(timeout=120)
    except subprocess.TimeoutExpired:
        os.killpg(r.pid, signal.SIGTERM)
        stdout, stderr = r.communicate()
        print("FAIL no exit within 120 s (a rank alone in a collective?); killed")
        ok = False
    print("command:", " ".join(cmd))
    print("exit code:", r.returncode)
    print("stdout:", stdout)
    print("stderr:", stderr)
    if r.returncode <= 0:
        print(f"FAIL expected a clean non-zero exit, got {r.returncode}")
        ok = False
    for frag in expected:
        if frag not in stderr:
            print(f"FAIL the message does not contain '{frag}'")
            ok = False
    for bad in ("Stacktrace", "An error occurred in line", "MPI_ABORT", "HDF5-DIAG"):
        if bad in stderr:
            print(f"FAIL the message carries '{bad}' instead of a plain message")
            ok = False
    after = digest(os.path.join(a.work, "out"))
    if options.get("full"):
        lost = [f for f in (ckpt(3),) if before.get(f[4:]) != after.get(f[4:])]
        new = [f for f in after if f.startswith("checkpoint_000006") or ".tmp" in f]
        if lost or new:
            print(f"FAIL the earlier checkpoint changed ({lost}) or a partial one is left ({new})")
            ok = False
    elif before != after:
        changed = sorted(k for k in set(before) | set(after) if before.get(k) != after.get(k))
        print(f"FAIL a refused restart changed the output directory: {changed}")
        ok = False
    print("PASS" if ok else "FAILED")
    sys.exit(0 if ok else 1)


if __name__ == "__main__":
    main()
