#!/usr/bin/python3
"""The peer, side by side (issue 6 point 3): LAMMPS on the linear CLBC lattice
against our explicit step with the nonlinear potential, on one core.

Needs LAMMPS: `apt-get install lammps` (Debian's binary is `lmp`); this script
installs nothing. Steps:

 1. `bench_peer write`: the mesh's linear lattice as a LAMMPS data file at a
    random deformed state, our forces there, the reference state with an
    initial velocity, and our positions after --steps linear steps.
 2. LAMMPS `run 0` on the deformed state: forces compared with ours,
    max_i |f_lmp - f_ours| / max_i |f_ours| (a norm of the whole field: a
    node's own force may nearly cancel, so per-entry relative errors would
    measure nothing but that cancellation). Then --steps of fix nve from the
    reference state: positions compared with ours, relative to the largest
    displacement (checks masses, time step and integrator too).
 3. Timing, --pairs pairs taken one after the other: LAMMPS (fix nve,
    linear lattice) and `bench_peer time` (ExplicitSolver::step, nonlinear
    potential), each --rounds rounds of --steps steps, median of the rounds;
    ns per cell-step = time / (cells x steps) (one core); the ratio per
    pair and its median.

    benchmarks/peer/run_lammps_comparison.py --mesh /work/meshes/cube_110k.msh
"""
import argparse
import os
import re
import shutil
import statistics
import subprocess
import sys

import numpy as np

LAMMPS_SYSTEM = """\
# the linear CLBC lattice (written by bench_peer write)
units           si
atom_style      angle
atom_modify     map array sort {sort}
boundary        f f f
newton          on
bond_style      harmonic
angle_style     harmonic
fix             mass all property/atom rmass ghost yes
read_data       deformed.data fix mass NULL PerAtomMass
# bonded only: pair_style zero with a cut-off below every bond length builds
# empty neighbour lists; special_bonds only weights pair terms (all zero
# here), bonds and angles are always computed; the skin is far beyond any
# displacement of the run, so the lists are built once (check yes)
pair_style      {pair}
{pair_coeff}
special_bonds   lj/coul 0.0 0.0 0.0
neighbor        {skin:.17g} bin
neigh_modify    every 1 delay 0 check yes binsize {binsize:.17g}
# one rank, fixed boundaries: no ghost atoms either way; a cut-off beyond the
# angle span (two longest bonds), as LAMMPS asks for bonded systems
comm_modify     cutoff {comm:.17g}
thermo_style    custom step time
thermo_modify   norm no
"""

LAMMPS_CHECK = """\
run             0
write_dump      all custom forces_lmp.txt id fx fy fz modify sort id format float %.17g
read_dump       start.dump 0 x y z vx vy vz box no
timestep        {dt:.17g}
fix             nve all nve
run             {steps}
write_dump      all custom final_lmp.txt id x y z modify sort id format float %.17g
"""

LAMMPS_TIME = """\
read_dump       start.dump 0 x y z vx vy vz box no
timestep        {dt:.17g}
fix             nve all nve
thermo          {steps}
run             {steps}
"""


def read_info(path):
    info = {}
    with open(path) as f:
        for line in f:
            k, v = line.split()
            info[k] = float(v)
    return info


def read_by_id(path, skip):
    """Rows sorted by atom id (first column) of a text file with `skip` header lines."""
    a = np.loadtxt(path, skiprows=skip)
    return a[np.argsort(a[:, 0])]


def run_lammps(args, work, script, log):
    with open(os.path.join(work, log + ".in"), "w") as f:
        f.write(script)
    env = dict(os.environ, OMP_NUM_THREADS="1")
    cmd = [args.lmp, "-in", log + ".in", "-log", log + ".log", "-screen", "none"]
    r = subprocess.run(cmd, cwd=work, env=env)
    if r.returncode != 0:
        sys.exit("LAMMPS failed: see " + os.path.join(work, log + ".log"))
    with open(os.path.join(work, log + ".log")) as f:
        return f.read()


def system_script(args, info):
    h = info["min_edge"]
    if args.pair == "none":
        pair, coeff = "none", ""
    else:
        pair, coeff = "zero {:.17g} nocoeff".format(0.1 * h), "pair_coeff      * *"
    # atom sorting bins of the neighbour cut-off's size would be ~1e9 bins
    # here: either off (keep our node order) or in bins of an edge
    sort = "0 0.0" if args.sort == "off" else "1000 {:.17g}".format(2 * h)
    return LAMMPS_SYSTEM.format(pair=pair, pair_coeff=coeff, sort=sort,
                                skin=0.1 * h, binsize=2 * h, comm=2 * info["max_edge"])


def check(args, work, info):
    log = run_lammps(args, work, system_script(args, info) +
                     LAMMPS_CHECK.format(dt=info["dt"], steps=int(info["steps"])), "check")
    f_lmp = read_by_id(os.path.join(work, "forces_lmp.txt"), 9)[:, 1:4]
    f_ours = read_by_id(os.path.join(work, "forces_ours.txt"), 1)[:, 1:4]
    force_err = np.abs(f_lmp - f_ours).max() / np.abs(f_ours).max()
    x_lmp = read_by_id(os.path.join(work, "final_lmp.txt"), 9)[:, 1:4]
    x_ours = read_by_id(os.path.join(work, "final_ours.txt"), 1)[:, 1:4]
    X = read_by_id(os.path.join(work, "start.dump"), 9)[:, 1:4]
    u_max = np.abs(x_ours - X).max()
    traj_err = np.abs(x_lmp - x_ours).max() / u_max
    # LAMMPS integrates the positions themselves, we the displacements: its
    # round-off per step is eps |x|, not eps |u|
    floor = info["steps"] * np.finfo(float).eps * np.abs(X).max() / u_max
    builds = re.findall(r"Neighbor list builds = (\d+)", log)
    print("forces, deformed state:   max|f_lmp - f_ours| / max|f_ours| = %.2e" % force_err)
    print("positions after %d steps: max|x_lmp - x_ours| / max|u_ours|  = %.2e"
          " (bound on the round-off of LAMMPS's positions, steps eps max|x| / max|u|: %.1e)"
          % (info["steps"], traj_err, floor))
    print("LAMMPS neighbour list builds during the runs:", ", ".join(builds))
    return force_err, traj_err


def time_lammps(args, work, info):
    rounds = "".join(
        LAMMPS_TIME.format(dt=info["dt"], steps=args.steps) if r == 0 else
        "run             {} pre no post no\n".format(args.steps)
        for r in range(args.rounds))
    log = run_lammps(args, work, system_script(args, info) + rounds, "time")
    loops = [float(t) for t in re.findall(r"Loop time of (\S+) on 1 procs", log)]
    if len(loops) != args.rounds:
        sys.exit("LAMMPS log: expected %d loop times, found %d" % (args.rounds, len(loops)))
    if any(int(b) != 0 for b in re.findall(r"Neighbor list builds = (\d+)", log)):
        print("warning: LAMMPS rebuilt its neighbour lists during a timed run")
    return statistics.median(1e9 * t / (info["cells"] * args.steps) for t in loops)


def time_ours(args, info):
    out = subprocess.run(
        [args.bench, "time", args.mesh, str(args.steps), str(args.rounds),
         "%.17g" % info["dt"], args.ours],
        env=dict(os.environ, OMP_NUM_THREADS="1"), check=True,
        capture_output=True, text=True).stdout
    get = lambda key: float(re.search(key + r" (\S+)", out).group(1))
    return get("explicit_step_ns_per_cell_step"), get("force_loop_ns_per_cell_step")


def main():
    here = os.path.dirname(os.path.abspath(__file__))
    p = argparse.ArgumentParser(description=__doc__,
                                formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--mesh", required=True, help="Gmsh .msh file")
    p.add_argument("--build", default=os.path.join(here, "..", "..", "build"))
    p.add_argument("--work", help="directory for the inputs and logs (default BUILD/peer)")
    p.add_argument("--lmp", default="lmp", help="the LAMMPS binary")
    p.add_argument("--steps", type=int, default=100, help="steps per round and of the check")
    p.add_argument("--rounds", type=int, default=3, help="timed rounds per run")
    p.add_argument("--pairs", type=int, default=3, help="interleaved LAMMPS / ours pairs")
    p.add_argument("--pair", choices=["zero", "none"], default="zero",
                   help="LAMMPS pair style (no pair interactions either way)")
    p.add_argument("--sort", choices=["off", "on"], default="off",
                   help="LAMMPS atom sorting (off: keep our node order)")
    p.add_argument("--ours", choices=["nonlinear", "linear"], default="nonlinear",
                   help="our potential in the timed runs (LAMMPS: always the linear lattice)")
    p.add_argument("--no-check", action="store_true", help="timing only")
    p.add_argument("--reuse", action="store_true",
                   help="reuse the inputs already in --work (same mesh and steps)")
    args = p.parse_args()
    if shutil.which(args.lmp) is None:
        sys.exit("no LAMMPS binary '%s': apt-get install lammps" % args.lmp)
    args.bench = os.path.join(args.build, "benchmarks", "bench_peer")
    args.mesh = os.path.abspath(args.mesh)
    work = os.path.abspath(args.work or os.path.join(args.build, "peer"))
    if not args.reuse:
        subprocess.run([args.bench, "write", args.mesh, work, str(args.steps)], check=True)
    info = read_info(os.path.join(work, "info.txt"))
    print("mesh %s: %d cells, %d atoms, %d bonds, %d angles, dt %.3e s"
          % (args.mesh, info["cells"], info["atoms"], info["bonds"], info["angles"], info["dt"]))
    if not args.no_check:
        force_err, _ = check(args, work, info)
        if not force_err <= 1e-10:
            sys.exit("the forces differ by more than 1e-10")
    ratios = []
    for k in range(args.pairs):
        t_lmp = time_lammps(args, work, info)
        t_step, t_loop = time_ours(args, info)
        ratios.append(t_lmp / t_step)
        print("pair %d: LAMMPS %.0f ns/cell-step, ours (%s) %.1f ns/cell-step "
              "(force loop %.1f): ratio %.1f"
              % (k + 1, t_lmp, args.ours, t_step, t_loop, ratios[-1]))
        sys.stdout.flush()
    if ratios:
        print("median ratio LAMMPS / ours: %.1f" % statistics.median(ratios))


if __name__ == "__main__":
    main()
