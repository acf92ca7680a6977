"""One case per rejected input: clbc must exit non-zero with a message that
names the file, line or entry and what would be valid, and leave no
half-written output (no temporary files; summary.json, if any, says failed),
within the case's timeout (a hung rank is a failure, not a wait).
A few cases (ACCEPTED) are inputs close to a rejected one that must run.

  check_bad_input.py --list          the case names (one ctest test each)
  check_bad_input.py --case NAME ... run one case
"""
import argparse
import glob
import json
import os
import shutil
import signal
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


class Moved(str):
    """Part 2 of the block's 3-part split with the first node it shares with
    part 1 moved by 1e-3 (from the source tree, at run time)."""


def msh41_nodes(lines):
    """{tag: index of its coordinate line} of an ASCII msh 4.1 file's lines."""
    i = lines.index("$Nodes")
    n_blocks = int(lines[i + 1].split()[0])
    where, j = {}, i + 2
    for _ in range(n_blocks):
        n = int(lines[j].split()[3])
        for k in range(n):
            where[int(lines[j + 1 + k])] = j + 1 + n + k
        j += 1 + 2 * n
    return where


def moved_part(source):
    read = lambda k: open(os.path.join(source, f"tests/app/meshes/block_physical_part_{k}.msh")).read().split("\n")
    one, two = read(1), read(2)
    nodes_two = msh41_nodes(two)
    tag = min(set(msh41_nodes(one)) & set(nodes_two))
    x = [float(c) for c in two[nodes_two[tag]].split()]
    two[nodes_two[tag]] = " ".join(repr(c + 1e-3) for c in x)
    return "\n".join(two)


def msh41_volumes(path):
    """The volumes of the tetrahedra of an ASCII msh 4.1 file."""
    with open(path) as f:
        lines = f.read().split("\n")
    x = {tag: [float(c) for c in lines[at].split()] for tag, at in msh41_nodes(lines).items()}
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


def msh_tagged(nodes, elements):
    """A Gmsh ASCII 2.2 mesh whose elements (type, physical tag, vertices)
    carry their own physical tag (and the same elementary tag)."""
    s = MSH_HEADER + f"$Nodes\n{len(nodes)}\n"
    s += "".join(f"{i + 1} {x} {y} {z}\n" for i, (x, y, z) in enumerate(nodes))
    s += f"$EndNodes\n$Elements\n{len(elements)}\n"
    s += "".join(f"{i + 1} {t} 2 {tag} {tag} {' '.join(map(str, v))}\n" for i, (t, tag, v) in enumerate(elements))
    return s + "$EndElements\n"


# The dynamic fracture cases: a valid run on the built-in box (the bottom
# plane held by a node set, boundary 5 (z = 1) pulled at 0.01 m/s; 5e-4 s in
# 6 equal steps below 0.9 x the stable estimate, 1.1e-4 s) that each case
# spoils once.
DYNAMIC = """subsection Mesh
  set Box subdivisions = 2, 2, 2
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


def dynamic(section, **entries):
    """DYNAMIC with entries of one subsection overridden (set again after it)."""
    return DYNAMIC + f"subsection {section}\n" + "".join(
        f"  set {k.replace('_', ' ')} = {v}\n" for k, v in entries.items()) + "end\n"


def FE(**entries):
    """GOOD in 'fracture energy' mode with a concrete's constants (E = 31.4
    GPa, G_f = 30 J/m^2, f_t = 3 MPa), entries of Material overridden."""
    m = {"Young_modulus": "31.4e9", "Fracture_model": "fracture energy", "Fracture_energy": "30",
         "Tensile_strength": "3e6"}
    m.update({k: str(v) for k, v in entries.items()})
    return GOOD + "subsection Material\n" + "".join(
        f"  set {k.replace('_', ' ')} = {v}\n" for k, v in m.items()) + "end\n"


# Two tetrahedra sharing the triangle 2-3-4: material ids 1 and 2 (physical
# volumes), the bottom triangle 1-2-3 (z = 0) a physical surface 22.
TWO_TETS = [(0, 0, 0), (1, 0, 0), (0, 1, 0), (0, 0, 1), (1, 1, 1)]
TWO_MATERIALS = msh_tagged(TWO_TETS, [(2, 22, (1, 2, 3)), (4, 1, (1, 2, 3, 4)), (4, 2, (2, 3, 4, 5))])
# ... and the interior triangle 2-3-4 tagged as a physical surface 21
INTERIOR_SURFACE = msh_tagged(TWO_TETS, [(2, 22, (1, 2, 3)), (2, 21, (2, 3, 4)),
                                         (4, 1, (1, 2, 3, 4)), (4, 2, (2, 3, 4, 5))])
# the dynamic base on such a mesh: the bottom node set holds z, nothing pulls
DYNAMIC_MSH = DYNAMIC.replace("Box subdivisions = 2, 2, 2", "Input file = {}").replace(
    "Prescribed velocity = 5: z: 0.01", "Prescribed velocity =")

# A bar of 8 x 2 x 2 boxes along x: 2 ranks split it across x, so the
# vertices at x = 0 ('left') belong to one rank alone, as do those at x > 0.8.
# 'left' prescribed twice is found by that rank only, and the item after it
# ('bottom') makes every rank call the collective look-up of its DoFs again:
# a rank that stopped at the doubled item would leave the other in it.
ONE_RANK_ALONE = DYNAMIC.replace("Box subdivisions = 2, 2, 2", "Box subdivisions = 8, 2, 2").replace(
    "Node sets = bottom: 0, 0, 0, 1, 1, 0", "Node sets = bottom: 0, 0, 0, 1, 1, 0; left: 0, 0, 0, 0, 1, 1")


def one_rank_alone(section, **entries):
    return ONE_RANK_ALONE + f"subsection {section}\n" + "".join(
        f"  set {k.replace('_', ' ')} = {v}\n" for k, v in entries.items()) + "end\n"


# Output files that cannot be written: rank 0 writes them, every rank must
# end (the driver once left rank 0 alone in a collective from its catch
# block when summary.json failed). A short timeout: a hang fails the case.
TIMEOUTS = {"summary_not_writable": 60, "regression_file_not_writable": 60,
            "dynamic_dof_prescribed_twice_on_one_rank": 60, "dynamic_load_not_finite_on_one_rank": 60,
            "dynamic_load_not_finite_later": 60}

# name: (files to write {name: text; a name ending in '/' is made a directory},
#        prm text or None, extra args, expected fragments of stderr)
def beam_geo_case(variable, message):
    """beam_case_III.prm with one bad beam.geo variable added to its
    Geometry parameters: Gmsh's Error() must name beam.geo and the rule."""
    return ({"beam.prm": Source("parameters/beam_case_III.prm"), "beam.geo": Source("parameters/beam.geo")},
            None,
            ["beam.prm", "--set", "Mesh/Geometry parameters=gamma = 0.5; notch_width = 0.5e-3; "
             "coarse_factor = 4; load_patch_width = 5e-3; support_width = 2e-3; " + variable,
             "--set", "Time/End time=1e-6"],
            ["beam.geo", message])


def SPLIT(files):
    """Copies of the split block's parts under other names."""
    return {name: Source(f"tests/app/meshes/block_physical_{part}.msh") for name, part in files.items()}


SPLIT_PRM = GOOD.replace("Box subdivisions = 2, 2, 2", "Input file = m_*.msh")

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
    "beam_geo_bad_round_tip": beam_geo_case("notch_round_tip = 2",
                                            "notch_round_tip must be 0 (flat tip) or 1 (round tip), got 2"),
    "beam_geo_bad_notch_tip_size": beam_geo_case("notch_tip_size = 0", "notch_tip_size must be > 0"),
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
    "bad_output_format": ({}, GOOD + "subsection Output\n  set Format = netcdf\nend\n", [],
                          ["Format", "netcdf", "vtu|hdf5|vtu and hdf5"]),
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
    # output files that cannot be written
    "summary_not_writable": ({"out/summary.json/": None}, GOOD, [], ["out/summary.json", "cannot write"]),
    "regression_file_not_writable": ({"regression.txt/": None},
                                     GOOD + "subsection Output\n  set Regression file = regression.txt\nend\n", [],
                                     ["regression.txt", "cannot write"]),
    # the HDF5 field output: the directory, or its hdf5/, cannot be made
    "hdf5_output_directory_not_creatable": ({"blocker": "a file, not a directory"},
                                            GOOD.replace("Directory = out", "Directory = blocker/out")
                                            + "subsection Output\n  set Write VTU = true\n  set Format = hdf5\nend\n", [],
                                            ["Output/Directory", "blocker/out"]),
    "hdf5_subdirectory_not_creatable": ({"out/hdf5": "a file, not a directory"},
                                        GOOD + "subsection Output\n  set Write VTU = true\n  set Format = hdf5\nend\n", [],
                                        ["Output/Directory", "out/hdf5", "cannot create the directory"]),
    "hdf5_file_not_writable": ({"out/hdf5/solution_mesh.h5/": None},
                               GOOD + "subsection Output\n  set Write VTU = true\n  set Format = hdf5\nend\n", [],
                               ["hdf5/solution_mesh.h5", "cannot write"]),
    # dynamic fracture
    "dynamic_unstable_time_step": ({}, dynamic("Time", Time_step="4e-4"), [], ["Time/Time step", "stable"]),
    "dynamic_node_set_selects_nothing": ({}, dynamic("Mesh", Node_sets="bottom: 0, 0, 0, 1, 1, 0; nowhere: 2, 2, 2, 3, 3, 3")
                                         + "subsection Loads\n  set Prescribed velocity = nowhere: z: 0.01\nend\n", [],
                                         ["Mesh/Node sets", "nowhere", "selects no mesh vertex"]),
    "dynamic_load_on_missing_boundary_id": ({}, dynamic("Loads", Prescribed_velocity="9: z: 0.01"), [],
                                            ["Loads/Prescribed velocity", "id 9"]),
    "dynamic_load_on_unknown_node_set": ({}, dynamic("Loads", Prescribed_displacement="nothere: z: 0"), [],
                                         ["Loads/Prescribed displacement", "nothere", "Mesh/Node sets"]),
    "dynamic_material_id_without_constants": ({"two.msh": TWO_MATERIALS}, DYNAMIC_MSH.format("two.msh"), [],
                                              ["Per material id", "1, 2"]),
    "dynamic_per_material_id_not_in_mesh": ({}, dynamic("Material", Per_material_id="3: Young modulus = 20e9"), [],
                                            ["Material/Per material id", "material id 3", "no cell"]),
    # deal.II 9.4's reader refuses a boundary id on an interior face outright
    # ("specified a boundary id for an internal face"), and clbc passes that
    # on naming neither the id nor the entry: the message must say that the
    # load's id 21 is on no boundary face (fails until the C++ does)
    "dynamic_traction_on_interior_face": ({"interior.msh": INTERIOR_SURFACE},
                                          DYNAMIC_MSH.format("interior.msh")
                                          + "subsection Material\n  set Per material id = 2: Young modulus = 20e9\nend\n"
                                          + "subsection Loads\n  set Traction = 21: z: 1e6\nend\n", [],
                                          ["interior.msh", "interior face", "physical tag 21",
                                           "Loads/Traction", "no boundary face"]),
    "dynamic_end_time_not_positive": ({}, dynamic("Time", End_time="0"), [], ["Time/End time", "> 0"]),
    "dynamic_time_step_longer_than_end_time": ({}, dynamic("Time", Time_step="1e-3"), [],
                                               ["Time/Time step", "Time/End time"]),
    "dynamic_dof_prescribed_twice": ({}, dynamic("Loads", Prescribed_displacement="bottom: z: 0; 4: z: 0"), [],
                                     ["Loads/Prescribed displacement", "4: z: 0", "already prescribed", "bottom: z: 0"]),
    "dynamic_dof_prescribed_twice_on_one_rank": ({}, one_rank_alone(
        "Loads", Prescribed_displacement="left: x: 0; left: x: 0; bottom: z: 0"), [],
        ["Loads/Prescribed displacement", "'left: x: 0'", "already prescribed by 'left: x: 0'"]),
    # a load that is NaN from some time on, and one NaN at the points of one
    # rank only (x > 0.8, at every time)
    "dynamic_load_not_finite_later": ({}, dynamic("Loads", Prescribed_velocity="5: z: 0.01 * sqrt(2e-4 - t)"), [],
                                      ["Loads/Prescribed velocity", "5: z: 0.01 * sqrt(2e-4 - t)", "NaN",
                                       "t = 0.0002", "Time/End time"]),
    "dynamic_load_not_finite_on_one_rank": ({}, one_rank_alone("Loads", Prescribed_velocity="5: z: 0.01 * sqrt(0.8 - x)"),
                                            [], ["Loads/Prescribed velocity", "5: z: 0.01 * sqrt(0.8 - x)", "NaN",
                                                 "t = 0 s at (", "Time/End time"]),
    "dynamic_traction_not_finite": ({}, dynamic("Loads", Traction="5: x: 1e6 * log(t)"), [],
                                    ["Loads/Traction", "5: x: 1e6 * log(t)", "infinite at t = 0 s"]),
    "dynamic_initial_velocity_not_finite": ({}, dynamic("Loads", Initial_velocity="0; 0; log(z - 0.5)"), [],
                                            ["Loads/Initial velocity", "z component"]),
    "dynamic_malformed_expression": ({}, dynamic("Loads", Prescribed_velocity="5: z: 0.01 * (t +"), [],
                                     ["Loads/Prescribed velocity", "muParser"]),
    "dynamic_traction_on_node_set": ({}, dynamic("Loads", Traction="bottom: z: 1e6"), [],
                                     ["Loads/Traction", "bottom", "boundary id"]),
    "dynamic_zero_tip_direction": ({}, dynamic("Fracture", Tip_direction="0, 0, 0"), [],
                                   ["Fracture/Tip direction", "nonzero"]),
    # 'Fracture model' = fracture energy (issue 16): G_f and f_t given, > 0,
    # possible for the law, and a mesh whose bonds can carry them
    "fracture_energy_zero": ({}, FE(Fracture_energy=0), [],
                             ["Material/Fracture energy", "> 0", "J/m^2"]),
    "fracture_energy_negative": ({}, FE(Fracture_energy=-5), [],
                                 ["Material/Fracture energy", "> 0"]),
    "tensile_strength_missing": ({}, FE(Tensile_strength=0), [],
                                 ["Material/Tensile strength", "> 0", "Pa"]),
    "tensile_strength_negative": ({}, FE(Tensile_strength=-3e6), [],
                                  ["Material/Tensile strength", "> 0"]),
    "tensile_strength_impossible": ({}, FE(Tensile_strength=5e9), [],
                                    ["Material/Tensile strength", "tensile strengths from", "Pa"]),
    "fracture_energy_per_id_negative": ({}, FE(Per_material_id="0: Fracture energy = -1"), [],
                                        ["Per material id", "Fracture energy", "> 0"]),
    "fracture_energy_linear_potential": ({}, FE() + "subsection Potential\n  set Type = linear\nend\n", [],
                                         ["Material/Fracture model", "nonlinear"]),
    # the box's 0.5 m cells against a concrete's G_f and f_t: bonds may be at
    # most about 4 cm long
    "mesh_too_coarse_for_fracture_energy": ({}, FE(), [],
                                            ["too coarse", "Fracture energy", "at most", "m long"]),
    "dynamic_thickness_along_tip_direction": ({}, dynamic("Fracture", Thickness_direction="0, 2, 0"), [],
                                              ["Fracture/Thickness direction", "Tip direction"]),
    # a mesh split by Gmsh (Mesh/Input file with a *): the block of
    # tests/app/meshes in 3 parts (block_physical_part_K.msh) and in 2
    # (block_physical_half_K.msh)
    "split_mesh_part_missing": (SPLIT({"m_1.msh": "part_1", "m_2.msh": "part_2"}), SPLIT_PRM, [],
                                ["m_3.msh", "cannot open"]),
    "split_mesh_parts_of_two_splits": (SPLIT({"m_1.msh": "half_1", "m_2.msh": "part_2"}), SPLIT_PRM, [],
                                       ["m_2.msh", "part 2 of 3", "different splits"]),
    "split_mesh_first_part_missing": (SPLIT({"m_2.msh": "part_2"}), SPLIT_PRM, [],
                                      ["Mesh/Input file", "m_*.msh", "m_1.msh"]),
    "split_mesh_whole_file_as_part": ({"m_1.msh": Source("tests/app/meshes/block_physical_v4.msh")}, SPLIT_PRM, [],
                                      ["m_1.msh", "not a part of a mesh split by Gmsh", "-part_split"]),
    "split_mesh_node_moved": ({**SPLIT({"m_1.msh": "part_1", "m_3.msh": "part_3"}), "m_2.msh": Moved()},
                              SPLIT_PRM, [], ["m_*.msh", "the node tag", "in another", "different splits"]),
    # 1 part announced for 2 ranks (the count is all that is read of it)
    "split_mesh_fewer_parts_than_ranks": ({"m_1.msh": "$MeshFormat\n4.1 0 8\n$EndMeshFormat\n"
                                                      "$PartitionedEntities\n1\n"}, SPLIT_PRM, [],
                                          ["Mesh/Input file", "1 parts", "fewer than the 2 MPI ranks"]),
    # the reduced path in a static problem (the calibration check, GOOD)
    "single_cosines_in_static_problem": ({}, GOOD + "subsection Potential\n  set Reference cosine precision = single\nend\n",
                                         [], ["Potential/Reference cosine precision", "dynamic fracture", "double"]),
    "single_cosines_with_linear_potential": ({}, dynamic("Potential", Type="linear",
                                                         Reference_cosine_precision="single"), [],
                                             ["Potential/Reference cosine precision", "nonlinear", "double"]),
    "split_mesh_part_read_whole": (SPLIT({"p.msh": "part_1"}),
                                   GOOD.replace("Box subdivisions = 2, 2, 2", "Input file = p.msh"), [],
                                   ["p.msh", "partitioned mesh", "-part_split", "*"]),
}

# Inputs that must run (exit 0; the fragments are looked for on stdout), each
# with a check of its own that the case means what it says.
ACCEPTED = {"graded_mesh_accepted": check_graded}

# The same inputs on 2 MPI ranks: rank 0 alone reads the mesh and writes the
# output, and its errors must end every rank (no hang in a collective call).
MPI_CASES = ["degenerate_cell", "broken_geo_file", "pinned_point_off_mesh", "output_directory_not_creatable",
             "missing_boundary_id", "summary_not_writable", "regression_file_not_writable",
             "dynamic_dof_prescribed_twice", "dynamic_node_set_selects_nothing", "hdf5_file_not_writable",
             "dynamic_dof_prescribed_twice_on_one_rank", "dynamic_load_not_finite_on_one_rank",
             "dynamic_load_not_finite_later", "mesh_too_coarse_for_fracture_energy",
             "split_mesh_part_missing", "split_mesh_parts_of_two_splits", "split_mesh_node_moved"]
for name in MPI_CASES:
    CASES[name + "_2_ranks"] = CASES[name]
# a case for 2 ranks alone (on 1 rank the input is not wrong)
CASES["split_mesh_fewer_parts_than_ranks_2_ranks"] = CASES.pop("split_mesh_fewer_parts_than_ranks")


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
        if isinstance(text, Moved):
            text = moved_part(a.source)
        elif isinstance(text, Source):
            shutil.copy(os.path.join(a.source, text), os.path.join(a.work, name))
            continue
        path = os.path.join(a.work, name)
        if name.endswith("/"):
            os.makedirs(path)
            continue
        os.makedirs(os.path.dirname(path), exist_ok=True)
        with open(path, "w") as f:
            f.write(text)
    cmd = [a.clbc]
    if a.case.endswith("_2_ranks"):
        cmd = [a.mpiexec, "-n", "2", "--allow-run-as-root", "--oversubscribe"] + cmd
    if prm is not None:
        with open(os.path.join(a.work, "input.prm"), "w") as f:
            f.write(prm)
        cmd.append("input.prm")
    cmd += extra
    timeout = TIMEOUTS.get(a.case.removesuffix("_2_ranks"), 120)
    # its own process group: a hung run is killed whole (mpirun and its ranks)
    r = subprocess.Popen(cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, cwd=a.work,
                         start_new_session=True)
    ok = True
    accepted = a.case in ACCEPTED
    try:
        stdout, stderr = r.communicate(timeout=timeout)
    except subprocess.TimeoutExpired:
        # SIGTERM first: mpirun forwards it to the ranks (they run in process
        # groups of their own, which a SIGKILL of mpirun's would leave behind)
        os.killpg(r.pid, signal.SIGTERM)
        try:
            stdout, stderr = r.communicate(timeout=15)
        except subprocess.TimeoutExpired:
            os.killpg(r.pid, signal.SIGKILL)
            stdout, stderr = r.communicate()
        print(f"FAIL no exit within {timeout} s (a hang, e.g. a rank alone in a collective call); killed")
        ok = False
    print("exit code:", r.returncode)
    print("stdout:", stdout)
    print("stderr:", stderr)
    if accepted:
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
        if frag not in (stdout if accepted else stderr):
            print(f"FAIL the {'output' if accepted else 'message'} does not contain '{frag}'")
            ok = False
    if "Stacktrace" in stderr or "An error occurred in line" in stderr:
        print("FAIL the message carries a deal.II stack banner instead of a plain message")
        ok = False
    if "MPI_ABORT" in stderr:
        print("FAIL a rank called MPI_Abort instead of ending cleanly")
        ok = False
    left = [f for f in glob.glob(os.path.join(a.work, "**", "*"), recursive=True) if ".tmp." in f or f.endswith(".tmp") or ".part." in f]
    if left:
        print("FAIL half-written files left:", left)
        ok = False
    summary = os.path.join(a.work, "out", "summary.json")
    if accepted and not os.path.isfile(summary):
        print("FAIL no summary.json")
        ok = False
    if os.path.isfile(summary):  # not a directory (summary_not_writable)
        with open(summary) as f:
            status = json.load(f).get("status")
        if status != ("completed" if accepted else "failed"):
            print(f"FAIL summary.json says '{status}'")
            ok = False
    print("PASS" if ok else "FAILED")
    sys.exit(0 if ok else 1)


if __name__ == "__main__":
    main()
