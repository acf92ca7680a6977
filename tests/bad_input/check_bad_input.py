"""One case per rejected input: clbc must exit non-zero with a message that
names the file, line or entry and what would be valid, and leave no
half-written output (no temporary files; summary.json, if any, says failed).
A few cases (ACCEPTED) are inputs close to a rejected one that must run.

  check_bad_input.py --list          the case names (one ctest test each)
  check_bad_input.py --case NAME ... run one case
"""
import argparse
import glob
import json
import os
import shutil
import subprocess
import sys

GOOD = """subsection Mesh
  set Box subdivisions = 2, 2, 2
end
subsection Output
  set Directory = out
  set Write VTU = false
end
"""

MSH_HEADER = "$MeshFormat\n2.2 0 8\n$EndMeshFormat\n"


def msh(nodes, elements):
    s = MSH_HEADER + f"$Nodes\n{len(nodes)}\n"
    s += "".join(f"{i + 1} {x} {y} {z}\n" for i, (x, y, z) in enumerate(nodes))
    s += f"$EndNodes\n$Elements\n{len(elements)}\n"
    s += "".join(f"{i + 1} {t} 2 1 1 {' '.join(map(str, v))}\n" for i, (t, v) in enumerate(elements))
    return s + "$EndElements\n"


TET_NODES = [(0, 0, 0), (1, 0, 0), (0, 1, 0), (0, 0, 1), (0.5, 0.5, 0.0)]
DEGENERATE = msh(TET_NODES, [(4, (1, 2, 3, 4)), (4, (1, 2, 3, 5))])
# A sliver (four nearly coplanar vertices: shape quality q = 2.6e-4) beside a
# small well-shaped tetrahedron (q = 0.77) 800 times smaller: the sliver's
# volume is twice the mean, so a check by volume would pass it.
EPS = 1e-4
SLIVER = msh([(1, 0, EPS), (-1, 0, EPS), (0, 1, -EPS), (0, -1, -EPS),
              (5, 5, 5), (5.01, 5, 5), (5, 5.01, 5), (5, 5, 5.01)],
             [(4, (1, 2, 3, 4)), (4, (5, 6, 7, 8))])


class Source(str):
    """A file copied from the source tree instead of text."""


def msh41_volumes(path):
    """The volumes of the tetrahedra of an ASCII msh 4.1 file."""
    with open(path) as f:
        lines = f.read().split("\n")
    i = lines.index("$Nodes")
    n_blocks = int(lines[i + 1].split()[0])
    x, j = {}, i + 2
    for _ in range(n_blocks):
        n = int(lines[j].split()[3])
        for k in range(n):
            x[int(lines[j + 1 + k])] = [float(c) for c in lines[j + 1 + n + k].split()]
        j += 1 + 2 * n
    i = lines.index("$Elements")
    n_blocks = int(lines[i + 1].split()[0])
    volumes, j = [], i + 2
    for _ in range(n_blocks):
        _, _, kind, n = map(int, lines[j].split())
        for k in range(n if kind == 4 else 0):
            p = [x[int(t)] for t in lines[j + 1 + k].split()[1:]]
            a, b, c = ([p[m][d] - p[0][d] for d in range(3)] for m in (1, 2, 3))
            volumes.append(abs(a[0] * (b[1] * c[2] - b[2] * c[1]) - a[1] * (b[0] * c[2] - b[2] * c[0])
                               + a[2] * (b[0] * c[1] - b[1] * c[0])) / 6)
        j += 1 + n
    return volumes


def check_graded(work):
    """The graded mesh must be one that a check by volume refuses."""
    v = msh41_volumes(os.path.join(work, "graded_10_to_1.msh"))
    ratio = min(v) / (sum(v) / len(v))
    print(f"graded mesh: {len(v)} tetrahedra, smallest volume {ratio:.2g} x mean")
    return ratio < 1e-3


HEX = msh([(0, 0, 0), (1, 0, 0), (1, 1, 0), (0, 1, 0), (0, 0, 1), (1, 0, 1), (1, 1, 1), (0, 1, 1)],
          [(5, (1, 2, 3, 4, 5, 6, 7, 8))])

# name: (files to write {name: text}, prm text or None, extra args, expected fragments of stderr)
CASES = {
    "unknown_entry": ({}, GOOD + "subsection Material\n  set Youngs modulus = 1e9\nend\n", [],
                      ["Youngs modulus", "Line <9>", "input.prm"]),
    "malformed_value": ({}, GOOD + "subsection Material\n  set Young modulus = ten\nend\n", [],
                        ["Young modulus", "ten"]),
    "unknown_subsection": ({}, GOOD + "subsection Materials\n  set Density = 1\nend\n", [], ["Materials"]),
    "missing_input_file": ({}, None, ["does_not_exist.prm"], ["does_not_exist.prm"]),
    "missing_mesh_file": ({}, GOOD.replace("Box subdivisions = 2, 2, 2", "Input file = nothing.msh"), [],
                          ["Mesh/Input file", "nothing.msh"]),
    "wrong_mesh_extension": ({"mesh.stl": "solid"}, GOOD.replace("Box subdivisions = 2, 2, 2", "Input file = mesh.stl"),
                             [], ["Mesh/Input file", ".msh", ".geo"]),
    "broken_mesh_file": ({"broken.msh": "$MeshFormat\n2.2 0 8\n$EndMeshFormat\n$Nodes\n12\n1 0 0\n"},
                         GOOD.replace("Box subdivisions = 2, 2, 2", "Input file = broken.msh"), [], ["broken.msh"]),
    "garbage_mesh_file": ({"garbage.msh": "this is not a mesh\n" * 5},
                          GOOD.replace("Box subdivisions = 2, 2, 2", "Input file = garbage.msh"), [], ["garbage.msh"]),
    "broken_geo_file": ({"broken.geo": "Box(1) = {0, 0, 0, 1, 1;\n"},
                        GOOD.replace("Box subdivisions = 2, 2, 2", "Input file = broken.geo"), [], ["broken.geo"]),
    "degenerate_cell": ({"flat.msh": DEGENERATE},
                        GOOD.replace("Box subdivisions = 2, 2, 2", "Input file = flat.msh"), [],
                        ["flat.msh", "1 of 2 cells", "degenerate", "Degenerate cell tolerance"]),
    "sliver_cell": ({"sliver.msh": SLIVER},
                    GOOD.replace("Box subdivisions = 2, 2, 2", "Input file = sliver.msh"), [],
                    ["sliver.msh", "1 of 2 cells", "degenerate", "shape quality", "Degenerate cell tolerance"]),
    "graded_mesh_accepted": ({"graded_10_to_1.msh": Source("tests/bad_input/meshes/graded_10_to_1.msh")},
                             GOOD.replace("Box subdivisions = 2, 2, 2",
                                          "Input file = graded_10_to_1.msh\n  set Boundary ids = bounding box")
                             + "subsection Boundary conditions\n  set Pinned points = 0, 0, 0: xy; 2, 0, 0: y\nend\n",
                             [], ["423 tetrahedra"]),
    "unsupported_cell_type": ({"hex.msh": HEX},
                              GOOD.replace("Box subdivisions = 2, 2, 2", "Input file = hex.msh"), [],
                              ["hex.msh", "Hex", "only tetrahedral"]),
    "poisson_ratio_too_large": ({}, GOOD + "subsection Material\n  set Poisson ratio = 0.5\nend\n", [],
                                ["Material/Poisson ratio", "-1 < nu < 1/2"]),
    "negative_young_modulus": ({}, GOOD + "subsection Material\n  set Young modulus = -1e9\nend\n", [],
                               ["Material/Young modulus", "> 0"]),
    "zero_density": ({}, GOOD + "subsection Material\n  set Density = 0\nend\n", [], ["Material/Density"]),
    "cutoff_below_one": ({}, GOOD + "subsection Potential\n  set Cut-off = 0.99\nend\n", [],
                         ["Potential/Cut-off", "> 1"]),
    "p_not_above_q": ({}, GOOD + "subsection Potential\n  set p = 5\nend\n", [], ["Potential/p", "larger than q"]),
    "bad_potential_type": ({}, GOOD + "subsection Potential\n  set Type = morse\nend\n", [], ["Type", "morse"]),
    "unknown_option": ({}, GOOD, ["--frobnicate"], ["--frobnicate"]),
    "set_unknown_entry": ({}, GOOD, ["--set", "Material/Stiffness=3"], ["Material/Stiffness=3", "Stiffness"]),
    "set_malformed": ({}, GOOD, ["--set", "Poisson ratio 0.3"], ["--set", "Section/Entry=value"]),
    "set_out_of_range": ({}, GOOD, ["--set", "Solver/Load steps=0"], ["Load steps"]),
    "pinned_point_off_mesh": ({}, GOOD + "subsection Boundary conditions\n  set Pinned points = 0.3, 0.3, 0.3: x\nend\n",
                              [], ["Pinned points", "no mesh vertex", "nearest"]),
    "missing_boundary_id": ({}, GOOD + "subsection Boundary conditions\n  set Fixed = 9: z\nend\n", [],
                            ["Boundary conditions/Fixed", "id 9"]),
    "bad_component": ({}, GOOD + "subsection Boundary conditions\n  set Fixed = 4: w\nend\n", [],
                      ["Boundary conditions/Fixed", "x, y, z"]),
    "zero_displacement": ({}, GOOD + "subsection Boundary conditions\n  set Prescribed displacement = 0\nend\n", [],
                          ["Prescribed displacement", "nonzero"]),
    "compressive_stress_strain": ({}, GOOD + "subsection Boundary conditions\n  set Prescribed displacement = -1e-4\nend\n"
                                  "subsection Problem\n  set Type = stress strain\nend\n", [],
                                  ["Prescribed displacement", "> 0"]),
    "surface_only_geo": ({"flat.geo": 'SetFactory("OpenCASCADE");\nRectangle(1) = {0, 0, 0, 1, 1};\n'},
                         GOOD.replace("Box subdivisions = 2, 2, 2", "Input file = flat.geo"), [],
                         ["flat.geo", "did not find any cells"]),
    "box_inverted": ({}, GOOD + "subsection Mesh\n  set Box upper corner = 1, -1, 1\nend\n", [],
                     ["Box upper corner", "exceed"]),
    "output_directory_not_creatable": ({"blocker": "a file, not a directory"},
                                       GOOD.replace("Directory = out", "Directory = blocker/out"), [],
                                       ["Output/Directory", "blocker/out"]),
}

# Inputs that must run (exit 0; the fragments are looked for on stdout), each
# with a check of its own that the case means what it says.
ACCEPTED = {"graded_mesh_accepted": check_graded}

# The same inputs on 2 MPI ranks: rank 0 alone reads the mesh and writes the
# output, and its errors must end every rank (no hang in a collective call).
MPI_CASES = ["degenerate_cell", "broken_geo_file", "pinned_point_off_mesh", "output_directory_not_creatable",
             "missing_boundary_id"]
for name in MPI_CASES:
    CASES[name + "_2_ranks"] = CASES[name]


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
    files, prm, extra, expected = CASES[a.case]
    if os.path.isdir(a.work):
        shutil.rmtree(a.work)
    os.makedirs(a.work)
    for name, text in files.items():
        if isinstance(text, Source):
            shutil.copy(os.path.join(a.source, text), os.path.join(a.work, name))
            continue
        with open(os.path.join(a.work, name), "w") as f:
            f.write(text)
    cmd = [a.clbc]
    if a.case.endswith("_2_ranks"):
        cmd = [a.mpiexec, "-n", "2", "--allow-run-as-root", "--oversubscribe"] + cmd
    if prm is not None:
        with open(os.path.join(a.work, "input.prm"), "w") as f:
            f.write(prm)
        cmd.append("input.prm")
    cmd += extra
    r = subprocess.run(cmd, capture_output=True, text=True, cwd=a.work, timeout=120)
    print("exit code:", r.returncode)
    print("stderr:", r.stderr)
    ok = True
    accepted = a.case in ACCEPTED
    if accepted:
        print("stdout:", r.stdout)
        if r.returncode != 0:
            print(f"FAIL expected this input to run, got exit code {r.returncode}")
            ok = False
        if not ACCEPTED[a.case](a.work):
            print("FAIL the input does not mean what the case says")
            ok = False
    elif r.returncode == 0 or r.returncode < 0:
        print(f"FAIL expected a clean non-zero exit, got {r.returncode}")
        ok = False
    for frag in expected:
        if frag not in (r.stdout if accepted else r.stderr):
            print(f"FAIL the {'output' if accepted else 'message'} does not contain '{frag}'")
            ok = False
    if "Stacktrace" in r.stderr or "An error occurred in line" in r.stderr:
        print("FAIL the message carries a deal.II stack banner instead of a plain message")
        ok = False
    left = [f for f in glob.glob(os.path.join(a.work, "**", "*"), recursive=True) if ".tmp." in f or ".part." in f]
    if left:
        print("FAIL half-written files left:", left)
        ok = False
    summary = os.path.join(a.work, "out", "summary.json")
    if accepted and not os.path.exists(summary):
        print("FAIL no summary.json")
        ok = False
    if os.path.exists(summary):
        with open(summary) as f:
            status = json.load(f).get("status")
        if status != ("completed" if accepted else "failed"):
            print(f"FAIL summary.json says '{status}'")
            ok = False
    print("PASS" if ok else "FAILED")
    sys.exit(0 if ok else 1)


if __name__ == "__main__":
    main()
