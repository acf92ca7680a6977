"""Checkpoint and restart of a dynamic run (Checkpoint/*, clbc --restart).
Three ctest tests, by --part (apart, each is within half its timeout on the
slowest CI machine): bitwise (check.checkpoint_restart): 1; ranks
(check.checkpoint_restart_ranks): 2 and 5; signals
(check.checkpoint_restart_signals): 3 and 4.

The run: the breaking bar of check.mpi_dynamics (0.04 x 0.01 x 0.01 m, 1280
cells, both ends pulled apart, 190 steps of 0.12 us; the crack initiates at
step 177), VTU every 20 steps, a CSV row every step, two probes.

1. Bit for bit, on 1 and on 2 ranks: 190 steps straight (no checkpoint)
   against the same with checkpoints every 95 steps (writing one must not
   change the run) and against 95 steps + restart from checkpoint_000095.h5
   + 95 steps. Every output file of the restarted run (CSV series, PVD, PVTU
   and VTU pieces: solution and crack surface) must equal the straight run's
   byte for byte but for deal.II's date line, summary.json must agree in
   every key but timings, dates and the checkpoint keys, and the whole state
   at step 190 (the restarted run's checkpoint_000190.h5 against the
   straight run's: every dataset and attribute) byte for byte.
   The same state at step 181 of a run with a row every 10 steps, restarted from
   step 180: 181 is no crack check, so its facets are those restored.
   The same with 'Output/Format = vtu and hdf5' and the VTU pieces written in
   the background, on 1 rank: solution.xdmf and crack_surface.xdmf too byte
   for byte, the HDF5 files dataset by dataset (HDF5 stores object times);
   the checkpoint at step 95 must record step 80's VTU piece, still being
   written in the background when it is taken. 2 ranks -> 1 rank with HDF5:
   the .xdmf goes on from the checkpoint's grids, and the steps after the
   restart name a mesh file of their own (the new partition's cell order).

2. Onto other ranks: the checkpoint of the 2-rank run restarted on 1 rank,
   of the 1-rank run on 2 and of the 2-rank run on 3 (onto more ranks than
   wrote it, each rank reads DoFs another rank wrote). The state comes back
   exactly (the rows up to step 95 are the checkpoint's own, byte for byte);
   later the nodal force sums and the MPI sums of K, U, W run in another
   order, a relative few 1e-16 per step, amplified by the softening cells
   near the crack exactly as between a 1-rank and a 2-rank run from t = 0
   (check.mpi_dynamics measures up to 1e-12 and allows 1e-8 for the same
   bar). So: energies, probes and the state at step 190 within 1e-8 of their
   scale, the crack initiation within the check interval, the final crack
   area to 1e-12 (the same facets summed in another order).

3. SIGTERM, on 1 rank (to the process) and on 2 ranks (to the rank that is
   not rank 0 only: every rank must learn of it): a finer bar (24 x 6 x 6,
   4320 cells, whose time step adapts twice), the signal sent at the first
   progress line. The run must write a checkpoint at the next step, exit
   with code 3, summary.json 'interrupted'; the restart in the same
   directory must then end with every output equal to the straight run's
   (as in 1).

4. 'Every wall seconds' (a checkpoint every step) and 'Keep = 2': of 29
   checkpoints the last two remain; a stale checkpoint of a later step (an
   abandoned continuation) is left alone.

5. Which program wrote it. A checkpoint records the writer's version,
   revision and build (written_by/*, with the vector width); a restart by
   the same build says nothing more (and 1. shows it is bit for bit). One
   written under the test hook CLBC_TEST_CHECKPOINT_BUILD (another build
   string) restarts with a warning that the run is no longer bit-identical,
   and goes on (here it still is: the program is the same). A format 3
   checkpoint (before the record; made from a format 4 one by removing
   written_by and setting format_version = 3, which is all that differs)
   restarts with a warning that its build is unknown.
"""
import glob
import json
import os
import re
import shutil
import signal
import subprocess
import sys
import time

import h5py
import numpy as np

from common import arguments, check, fail, finish
from dynamics import read_series

args = arguments(lambda p: p.add_argument("--part", choices=("bitwise", "ranks", "signals"), required=True))
dt = 1.2e-7
N = 95
STEPS = 2 * N
CHECK_INTERVAL = 5
BASE = [
    "Problem/Type=dynamic fracture",
    "Mesh/Box upper corner=0.04, 0.01, 0.01", "Mesh/Box subdivisions=16, 4, 4",
    "Material/Young modulus=50e9", "Material/Poisson ratio=0.2", "Material/Density=2400",
    "Material/Crack strain=1.3e-4", "Potential/Type=nonlinear", "Potential/Cut-off=1.0114",
    "Loads/Prescribed velocity=0: x: -0.5 * min(t / 2e-6, 1); 1: x: 0.5 * min(t / 2e-6, 1)",
    f"Time/Time step={dt}", f"Time/End time={STEPS * dt}",
    "Fracture/Thickness=0.01", "Fracture/Notch tip=0.02, 0.005, 0.005", "Fracture/Tip direction=0, 1, 0",
    f"Fracture/Check interval={CHECK_INTERVAL}",
    "Output/Probe points=0.01, 0.005, 0.005; 0.03, 0.005, 0.005",
    "Output/Series interval=1", "Output/VTU interval=20", "Output/Progress interval=1e-4"]
# summary.json keys that differ between runs of the same state
VOLATILE = {"started", "overrides", "wall_time_s", "peak_memory_MiB_all_ranks", "ns_per_cell_step",
            "stepping_wall_time_s", "timings_rank0", "timings_max_over_ranks",
            "n_cells_rechecked",  # this invocation's trips only
            "n_stability_checks_skipped",  # this invocation's only
            "restarted_from", "restarted_at_step",
            "checkpoints_written", "last_checkpoint", "restart_same_build", "restart_written_by"}
DATE_LINE = re.compile(rb"^.*generated by the deal\.II library.*$\n?", re.M)


def command(ranks):
    if ranks == 1:
        return [args.clbc]
    return [args.mpiexec, "-n", str(ranks), "--allow-run-as-root", "--oversubscribe", args.clbc]


logs = {}  # run name -> its stdout and stderr


def clbc(name, sets, ranks=1, restart=None, expect=0, env=None):
    """Runs clbc into work/name (with `env` added to the environment);
    returns summary.json."""
    directory = os.path.join(args.work, name)
    cmd = command(ranks)
    for s in sets + ["Output/Directory=" + directory]:
        cmd += ["--set", s]
    if restart:
        cmd += ["--restart", restart]
    r = subprocess.run(cmd, capture_output=True, text=True, cwd=args.work,
                       env=dict(os.environ, **(env or {})))
    logs[name] = r.stdout + r.stderr
    if r.returncode != expect:
        sys.stdout.write(r.stdout + r.stderr)
        fail(f"{' '.join(cmd)} exited with {r.returncode}, expected {expect}")
    with open(os.path.join(directory, "summary.json")) as f:
        return json.load(f)


def output_files(directory):
    """The run's outputs but checkpoints and the records of its input."""
    out = []
    for path in glob.glob(os.path.join(directory, "**", "*"), recursive=True):
        name = os.path.relpath(path, directory)
        if os.path.isfile(path) and not name.startswith("checkpoint_") and name not in (
                "summary.json", "parameters_used.prm"):
            out.append(name)
    return sorted(out)


def content(path):
    if path.endswith(".h5"):
        return repr(sorted(h5_items(path).items())).encode()
    with open(path, "rb") as f:
        return DATE_LINE.sub(b"", f.read())


def same_outputs(ref, new, label, only_after=None):
    """Every output of `new` equals `ref`'s byte for byte (but the date
    line). With only_after (a restart into an empty directory): `new` holds
    exactly the series and the VTU records of steps after it."""
    a, b = output_files(ref), output_files(new)
    if only_after is not None:
        def step(name):
            m = re.search(r"_(\d{5})\.", name)
            # the HDF5 output's static mesh: written with the first step
            return int(m.group(1)) if m else 0 if name == "hdf5/solution_mesh.h5" else None
        a = [f for f in a if step(f) is None or step(f) > only_after]
    check(a == b, f"{label}: the same {len(a)} output files ({len(set(a) ^ set(b))} differ in name)")
    differ = [f for f in b if f in a and content(os.path.join(ref, f)) != content(os.path.join(new, f))]
    check(not differ, f"{label}: every file byte for byte ({len(differ)} differ: {differ[:4]})")
    leftovers = glob.glob(os.path.join(new, "**", "*.tmp*"), recursive=True)
    check(not leftovers, f"{label}: no temporary files left ({leftovers[:3]})")


def same_summary(a, b, label):
    keys = sorted((set(a) | set(b)) - VOLATILE)
    differ = [k for k in keys if a.get(k) != b.get(k)]
    check(not differ, f"{label}: summary.json equal in {len(keys)} keys ({differ} differ)")


def h5_items(path):
    """Every dataset and attribute of an HDF5 file: name -> (dtype, shape, bytes)."""
    items = {}
    with h5py.File(path, "r") as f:
        for k, v in f.attrs.items():
            v = np.asarray(v)
            items["@" + k] = (str(v.dtype), v.shape, v.tobytes())

        def visit(name, obj):
            if isinstance(obj, h5py.Dataset):
                v = obj[()]
                items[name] = (str(v.dtype), v.shape, v.tobytes())
        f.visititems(visit)
    return items


def same_state(a, b, label, step=STEPS):
    A, B = h5_items(a), h5_items(b)
    differ = sorted(k for k in set(A) | set(B) if A.get(k) != B.get(k))
    check(not differ and len(A) > 50,
          f"{label}: the whole state at step {step}, {len(A)} datasets and attributes, byte for byte "
          f"({differ[:5]} differ)")


def checkpoint(directory, step):
    return os.path.join(args.work, directory, f"checkpoint_{step:06d}.h5")


runs, restarts = {}, {}  # by ranks: the straight runs with checkpoints, their restarts


def part_bitwise():
    # 1. bit for bit on 1 and on 2 ranks
    for ranks in (1, 2):
        r = f"_{ranks}"
        plain = clbc("plain" + r, BASE, ranks)
        straight = clbc("straight" + r, BASE + [f"Checkpoint/Every steps={N}", "Checkpoint/Keep=5"], ranks)
        check(plain["crack_initiated"] and plain["n_time_steps"] >= STEPS,
              f"{ranks} rank(s): {STEPS} steps, the bar breaks")
        check(straight["checkpoints_written"] == 2 and os.path.isfile(checkpoint("straight" + r, N))
              and os.path.isfile(checkpoint("straight" + r, STEPS)),
              f"{ranks} rank(s): checkpoint_{N:06d}.h5 and checkpoint_{STEPS:06d}.h5 written")
        same_outputs(os.path.join(args.work, "plain" + r), os.path.join(args.work, "straight" + r),
                     f"{ranks} rank(s), writing checkpoints against none")
        same_summary(plain, straight, f"{ranks} rank(s), writing checkpoints against none")
        restarted = clbc("restarted" + r, BASE + [f"Checkpoint/Every steps={N}"], ranks,
                         restart=checkpoint("straight" + r, N))
        check(restarted["restarted_at_step"] == N and restarted["status"] == "completed",
              f"{ranks} rank(s): restarted at step {N}, completed")
        same_outputs(os.path.join(args.work, "straight" + r), os.path.join(args.work, "restarted" + r),
                     f"{ranks} rank(s), {N} + restart + {N} against {STEPS} straight", only_after=N)
        same_summary(straight, restarted, f"{ranks} rank(s), {N} + restart + {N} against {STEPS} straight")
        same_state(checkpoint("straight" + r, STEPS), checkpoint("restarted" + r, STEPS),
                   f"{ranks} rank(s), {N} + restart + {N} against {STEPS} straight")
        runs[ranks], restarts[ranks] = straight, restarted

    # 1b. the crack bookkeeping between two crack checks: with a row every 10
    # steps, step 181 (check interval 5) sees the facets of the check at step
    # 180; restarted from 180 they must be the restored ones
    SPARSE = [s for s in BASE if not s.startswith("Output/Series")] + ["Output/Series interval=10"]
    clbc("sparse_90", SPARSE + ["Checkpoint/Every steps=90"])
    clbc("sparse_181", SPARSE + ["Checkpoint/Every steps=181"])
    clbc("sparse_restarted", SPARSE + ["Checkpoint/Every steps=181"], restart=checkpoint("sparse_90", 180))
    with h5py.File(checkpoint("sparse_181", 181), "r") as f:
        n_facets = f["facets/data"].shape[0]
    check(n_facets > 0, f"step 181 holds {n_facets} crack facets")
    same_state(checkpoint("sparse_181", 181), checkpoint("sparse_restarted", 181), "restarted at step 180", 181)

    # 1c. the HDF5 + XDMF output and background VTU writes
    H5 = BASE + ["Output/Format=vtu and hdf5", "Output/Write in background=true"]
    plain = clbc("plain_h5", H5)
    straight = clbc("straight_h5", H5 + [f"Checkpoint/Every steps={N}", "Checkpoint/Keep=5"])
    restarted = clbc("restarted_h5", H5, restart=checkpoint("straight_h5", N))
    d = {k: os.path.join(args.work, k) for k in ("plain_h5", "straight_h5", "restarted_h5")}


    def xdmf_files(directory, name):
        """The heavy-data files each <Grid> of an .xdmf names, in order."""
        with open(os.path.join(directory, name + ".xdmf")) as f:
            grids = re.findall(r'GridType="Uniform">(.*?)</Grid>', f.read(), re.S)
        return [sorted(set(re.findall(r"(hdf5/[\w.]+\.h5):", g))) for g in grids]


    n_pvd = len(re.findall(r"<DataSet ", open(os.path.join(d["plain_h5"], "solution.pvd")).read()))
    check(n_pvd == STEPS // 20 + 2 and len(xdmf_files(d["plain_h5"], "solution")) == n_pvd,
          f"HDF5: solution.pvd and solution.xdmf list the {n_pvd} output steps")
    same_outputs(d["plain_h5"], d["straight_h5"], "HDF5 + background VTU, writing checkpoints against none")
    same_outputs(d["straight_h5"], d["restarted_h5"],
                 f"HDF5 + background VTU, {N} + restart + {N} against {STEPS} straight", only_after=N)
    same_summary(straight, restarted, f"HDF5 + background VTU, {N} + restart + {N} against {STEPS} straight")
    # the last step: the stable-step watch shortens the step once the bar
    # has broken (its fragments recoil), so the run takes more than STEPS
    last = clbc("straight_h5_2", H5 + [f"Checkpoint/Every steps={N}"], 2)["n_time_steps"]
    clbc("restarted_h5_2_to_1", H5, 1, restart=checkpoint("straight_h5_2", N))
    before, after = xdmf_files(os.path.join(args.work, "straight_h5_2"), "solution"), \
        xdmf_files(os.path.join(args.work, "restarted_h5_2_to_1"), "solution")
    n_before = N // 20 + 1
    check(len(after) == len(before) and after[:n_before] == before[:n_before],
          f"HDF5, 2 -> 1 rank: solution.xdmf lists the {len(before)} steps, the first {n_before} the checkpoint's")
    new_mesh = "hdf5/solution_mesh_%05d.h5" % (20 * (n_before))
    check(all(new_mesh in g for g in after[n_before:]) and all("hdf5/solution_mesh.h5" in g for g in before),
          f"HDF5, 2 -> 1 rank: the steps after the restart name {new_mesh}, those before solution_mesh.h5")


    def displacement_by_point(directory, mesh, step):
        """A step's displacements sorted by the point of the mesh file that the
        .xdmf pairs them with (each cell's own copies of its vertices)."""
        with h5py.File(os.path.join(directory, mesh), "r") as m, \
                h5py.File(os.path.join(directory, "hdf5/solution_%05d.h5" % step), "r") as f:
            x, u = m["nodes"][()], f["displacement"][()]
        order = np.lexsort(x.T[::-1])
        return x[order], u[order]


    xa, ua = displacement_by_point(os.path.join(args.work, "straight_h5_2"), "hdf5/solution_mesh.h5", last)
    xb, ub = displacement_by_point(os.path.join(args.work, "restarted_h5_2_to_1"), new_mesh, last)
    ok = xa.shape == xb.shape and np.array_equal(xa, xb)
    d_u = float(np.abs(ua - ub).max() / np.abs(ua).max()) if ok else np.inf
    check(ok and d_u <= 1e-8, f"HDF5, 2 -> 1 rank: {new_mesh} and the step {last} file pair every point with its "
          f"displacement (within {d_u:.1e} <= 1e-8 of max |u| of the 2-rank run)")



def part_ranks():
    # the straight runs and a restart on as many ranks, as in 1.
    for ranks in (1, 2):
        runs[ranks] = clbc(f"straight_{ranks}", BASE + [f"Checkpoint/Every steps={N}", "Checkpoint/Keep=5"], ranks)
    restarts[1] = clbc("restarted_1", BASE + [f"Checkpoint/Every steps={N}"], 1, restart=checkpoint("straight_1", N))

    # 2. onto other ranks: 2 -> 1, 1 -> 2, 2 -> 3
    def other_ranks(writer, reader):
        label = f"{writer} -> {reader} rank(s)"
        ref = runs[writer]
        name = f"restarted_{writer}_to_{reader}"
        other = clbc(name, BASE + [f"Checkpoint/Every steps={N}"], reader, restart=checkpoint(f"straight_{writer}", N))
        check(other["n_ranks"] == reader and other["restarted_at_step"] == N and other["status"] == "completed",
              f"{label}: restarted at step {N} on {reader} rank(s), completed")
        check("warning: checkpoint" not in logs[name], f"{label}: no warning about the build (the same)")
        t_restart = N * dt * (1 + 1e-9)
        for series in ("energy.csv", "probes.csv", "crack.csv"):
            A = read_series(os.path.join(args.work, f"straight_{writer}"), series)
            B = read_series(os.path.join(args.work, name), series)
            ok = np.array_equal(A["time"], B["time"])
            check(ok, f"{label}, {series}: the same {len(A['time'])} rows")
            if not ok:
                continue
            before = A["time"] <= t_restart
            columns = [c for c in A if c not in ("time", "_text")]
            check(all(A["_text"][c][i] == B["_text"][c][i] for c in columns for i in np.flatnonzero(before)),
                  f"{label}, {series}: the {before.sum()} rows up to step {N} byte for byte (the checkpoint's)")
            if series == "crack.csv":
                continue
            worst, where = 0.0, None
            for c in columns:
                # a probe's scale is its largest |u| (its lateral components are
                # round-off zeros); the residual's the external work
                if series == "probes.csv":
                    scale = max(np.abs(A[k]).max() for k in columns if k.split("_")[0] == c.split("_")[0])
                else:
                    scale = np.nanmax(np.abs(A["external_work" if c == "residual" else c]))
                d = float(np.nanmax(np.abs(A[c] - B[c]))) / scale if scale > 0 else 0.0
                if d >= worst:
                    worst, where = d, c
            check(worst <= 1e-8, f"{label}, {series}: every column within 1e-8 of its scale "
                  f"(the largest difference {worst:.1e}, {where})")
        for k in ("final_kinetic_energy", "final_strain_energy", "final_external_work"):
            d = abs(ref[k] - other[k]) / abs(ref[k])
            check(d <= 1e-8, f"{label}: {k} rel {d:.1e} <= 1e-8")
        check(other["crack_initiated"] and abs(other["crack_initiation_time"] - ref["crack_initiation_time"])
              <= CHECK_INTERVAL * dt * (1 + 1e-9), f"{label}: the crack initiates within the check interval")
        check(abs(other["final_crack_area"] - ref["final_crack_area"]) <= 1e-12 * ref["final_crack_area"],
              f"{label}: final crack area {other['final_crack_area']:.16e} vs {ref['final_crack_area']:.16e}")
        with h5py.File(checkpoint(f"straight_{writer}", STEPS), "r") as a, \
                h5py.File(checkpoint(name, STEPS), "r") as b:
            ka, kb = a["dofs/key"][:, 0], b["dofs/key"][:, 0]
            ia, ib = np.argsort(ka), np.argsort(kb)
            check(np.array_equal(ka[ia], kb[ib]), f"{label}: the state at step {STEPS} holds the same DoFs")
            for v in ("u", "v"):
                x, y = a["dofs/" + v][:, 0][ia], b["dofs/" + v][:, 0][ib]
                d = float(np.abs(x - y).max() / np.abs(x).max())
                check(d <= 1e-8, f"{label}: {v} at step {STEPS} within {d:.1e} <= 1e-8 of max |{v}|")


    for writer, reader in ((2, 1), (1, 2), (2, 3)):
        other_ranks(writer, reader)

    # 5. which program wrote it
    HOOK = "CLBC_TEST_CHECKPOINT_BUILD"
    with h5py.File(checkpoint("straight_1", N), "r") as f:
        build = f["written_by/build"][()].tobytes().decode()
        version = f["written_by/version"][()].tobytes().decode()
    check("simd width " in build and version, f"the checkpoint records its writer: {version}, {build}")
    check("warning: checkpoint" not in logs["restarted_1"], "a restart by the same build: no warning")
    # summary.json: restart_same_build true/false/null, restart_written_by
    same = restarts[1]
    check(runs[1].get("restart_same_build", "absent") is None and runs[1].get("restart_written_by", "absent") is None,
          "summary.json of a run from t = 0: restart_same_build and restart_written_by null")
    check(same.get("restart_same_build") is True and build in (same.get("restart_written_by") or ""),
          f"summary.json of a restart by the same build: restart_same_build true, written by "
          f"'{same.get('restart_written_by')}'")
    clbc("hooked", BASE + [f"Checkpoint/Every steps={N}", "Checkpoint/Keep=5"], env={HOOK: "another build"})
    with h5py.File(checkpoint("hooked", N), "r") as f:
        hooked = f["written_by/build"][()].tobytes().decode()
    check(hooked == "another build", f"the test hook {HOOK} sets the recorded build: '{hooked}'")
    hooked_summary = clbc("restarted_hooked", BASE + [f"Checkpoint/Every steps={N}"], restart=checkpoint("hooked", N))
    warned = [line for line in logs["restarted_hooked"].splitlines() if "warning: checkpoint" in line]
    check(len(warned) == 1 and "another build" in warned[0] and "no longer bit-identical" in warned[0]
          and build in warned[0],
          f"another build: one warning naming both builds and that the run is no longer bit-identical: {warned}")
    check(hooked_summary.get("restart_same_build") is False
          and (hooked_summary.get("restart_written_by") or "").endswith(", another build"),
          f"summary.json of a restart by another build: restart_same_build false, written by "
          f"'{hooked_summary.get('restart_written_by')}'")
    same_outputs(os.path.join(args.work, "straight_1"), os.path.join(args.work, "restarted_hooked"),
                 "another build (the same program under the hook): it goes on", only_after=N)
    old_format = os.path.join(args.work, "format3.h5")
    shutil.copy(checkpoint("straight_1", N), old_format)
    with h5py.File(old_format, "r+") as f:
        old_revision = f["written_by/git_revision"][()].tobytes().decode()  # format 3 had no diff
        del f["written_by"]
        f.attrs.modify("format_version", np.uint64(3))
    old_summary = clbc("restarted_format3", BASE + [f"Checkpoint/Every steps={N}"], restart=old_format)
    warned = [line for line in logs["restarted_format3"].splitlines() if "warning: checkpoint" in line]
    check(len(warned) == 1 and "format 3" in warned[0] and "does not record the build" in warned[0]
          and version in warned[0],
          f"a format 3 checkpoint restarts, with a warning that its build is unknown: {warned}")
    check(old_summary.get("restart_same_build") is False
          and old_summary.get("restart_written_by") == f"clbc {version} ({old_revision})",
          f"summary.json of a format 3 restart: restart_same_build false, written by "
          f"'{old_summary.get('restart_written_by')}' (no build)")
    same_outputs(os.path.join(args.work, "straight_1"), os.path.join(args.work, "restarted_format3"),
                 "a format 3 checkpoint: it goes on", only_after=N)


def part_signals():
    # 3. SIGTERM at a step boundary, then the restart in the same directory
    FINE = [s for s in BASE if not s.startswith(("Mesh/Box subdivisions", "Output/Series", "Output/Progress",
                                                 "Output/VTU"))] + [
        "Mesh/Box subdivisions=24, 6, 6", "Output/Series interval=10", "Output/Progress interval=0",
        "Output/VTU interval=50"]
    PROGRESS = re.compile(r"^\s+\d+\s+\d\.\d{4}e[-+]\d+\s")
    for ranks in (1, 2):
        label = f"SIGTERM, {ranks} rank(s)"
        ref = clbc(f"fine_{ranks}", FINE, ranks)
        directory = os.path.join(args.work, f"interrupted_{ranks}")
        cmd = command(ranks)
        for s in FINE + ["Output/Directory=" + directory]:
            cmd += ["--set", s]
        p = subprocess.Popen(cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, cwd=args.work,
                             start_new_session=True)
        rank0, target, lines = None, None, []
        for line in p.stdout:
            lines.append(line)
            m = re.search(r"rank 0: pid (\d+)", line)
            if m:
                rank0 = int(m.group(1))
            if PROGRESS.match(line) and rank0 is not None:
                if ranks == 1:
                    target = p.pid
                else:
                    # a rank but rank 0 (mpirun would kill the ranks after
                    # forwarding a signal: clbc's ranks get it directly)
                    children = subprocess.run(["pgrep", "-P", str(p.pid)], capture_output=True, text=True)
                    others = [int(x) for x in children.stdout.split() if int(x) != rank0]
                    target = others[0] if others else None
                if target:
                    os.kill(target, signal.SIGTERM)
                break
        try:
            stdout, stderr = p.communicate(timeout=120)
        except subprocess.TimeoutExpired:
            os.killpg(p.pid, signal.SIGKILL)
            fail(f"{label}: no exit within 120 s after the signal")
        stdout = "".join(lines) + stdout
        check(target is not None, f"{label}: sent to pid {target} (rank 0 is pid {rank0})")
        check(p.returncode == 3, f"{label}: exit code {p.returncode} (3: stopped by a signal after a checkpoint)")
        check("stopped by SIGTERM" in stderr and "--restart" in stderr, f"{label}: stderr says so: {stderr.strip()}")
        with open(os.path.join(directory, "summary.json")) as f:
            stopped = json.load(f)
        last = stopped.get("last_checkpoint") or ""
        check(stopped["status"] == "interrupted" and stopped["interrupted"] and os.path.isfile(last)
              and 0 < stopped["n_time_steps"] < ref["n_time_steps"],
              f"{label}: summary 'interrupted' at step {stopped['n_time_steps']} of {ref['n_time_steps']}, "
              f"checkpoint {os.path.basename(last)}")
        check(last.endswith(f"checkpoint_{stopped['n_time_steps']:06d}.h5"),
              f"{label}: the checkpoint is of the step it stopped at")
        resumed = clbc(f"interrupted_{ranks}", FINE, ranks, restart=last)
        same_outputs(os.path.join(args.work, f"fine_{ranks}"), directory, f"{label}: stopped + restarted against straight")
        same_summary(ref, resumed, f"{label}: stopped + restarted against straight")
        check(ref["n_time_step_reductions"] > 0, f"{label}: the time step adapted ({ref['n_time_step_reductions']} times)")

    # 4. 'Every wall seconds' and 'Keep'
    directory = os.path.join(args.work, "rotation")
    os.makedirs(directory)
    stale = os.path.join(directory, "checkpoint_000500.h5")
    with open(stale, "w") as f:
        f.write("a later step of an abandoned continuation")
    s = clbc("rotation", BASE + [f"Time/End time={30 * dt}", "Checkpoint/Every wall seconds=1e-9", "Checkpoint/Keep=2",
                                 "Output/Write VTU=false"])
    left = sorted(os.path.basename(f) for f in glob.glob(os.path.join(directory, "checkpoint_*")))
    check(s["checkpoints_written"] == 29, f"a checkpoint at every step but the last: {s['checkpoints_written']} of 29")
    check(left == ["checkpoint_000028.h5", "checkpoint_000029.h5", "checkpoint_000500.h5"],
          f"Keep = 2: the last two remain, the later stale one is left alone: {left}")



{"bitwise": part_bitwise, "ranks": part_ranks, "signals": part_signals}[args.part]()
finish()
