"""The HDF5 + XDMF output ('Output/Format') read back and compared with the
VTU output of the same run, on 1 and 2 MPI ranks.

The run: the breaking bar of check.mpi_dynamics (16 x 4 x 4 hexahedra, 1280
cells, pulled at both ends, breaking at 21 us), 190 steps of 0.12345678 us with
output every 50 steps and at the end: steps 0, 50, 100, 150, 190, written
in both formats ('vtu and hdf5'), the VTU pieces on the background thread
('Output/Write in background'; the short runs at the end write without). Each format is read by its own reader:
  - VTU: VTK's XML readers (python3-vtk9), solution.pvd / crack_surface.pvd;
  - XDMF: the XML read here and the HDF5 datasets it names read with h5py,
    interpreted as the XDMF 2 model says (Geometry XYZ, Topology
    Tetrahedron / Mixed, Attribute Node / Cell); and, where ParaView's
    python modules are importable (python3-paraview: vtkIOXdmf2, not in
    python3-vtk9), ParaView's own XDMF reader on the same files.
Checks, per step: the output times (k dt, to 1e-12), the number of points
(each mesh vertex once in the HDF5 output, 17 x 5 x 5; the VTU's DataOut
patches hold 4 per cell) and cells, the cell connectivity (each VTU cell's
points are those of one XDMF cell: cells and points are paired by their
coordinates, since the orders differ), and every field against the VTU
values at the paired points and cells (the cell fields, which the VTU
holds at each of a cell's points, are cell-centred in the XDMF): deal.II
writes VTU in float32 and the HDF5 output is float64, so they must agree to
float32 rounding, |x32 - x64| <= 2^-24 |x64|. A VTU piece written
on the background thread from data other than the step's (a later state)
differs by far more. The static mesh is in one file (solution_mesh.h5),
named by every step. The crack surface: the same facets (triangles and
quadrilaterals, in the same order), their points, time_appeared, damage and
area; the facet areas recomputed from the points sum to summary.json's
final_crack_area (1e-12: double precision throughout).
'vtu' alone ('auto', the default, on this small mesh) writes no HDF5 and
'hdf5' alone no VTU.
No temporary file is left anywhere."""
import os
import xml.etree.ElementTree as ET

import h5py
import numpy as np
from vtkmodules.util.numpy_support import vtk_to_numpy
from vtkmodules.vtkIOXML import vtkXMLPUnstructuredGridReader

from common import arguments, run, check, finish

try:
    from vtkmodules.vtkIOXdmf2 import vtkXdmfReader
    from vtkmodules.vtkIOXdmf3 import vtkXdmf3Reader
    from vtkmodules.vtkCommonExecutionModel import vtkStreamingDemandDrivenPipeline
except ImportError:
    vtkXdmfReader = None

READERS = [vtkXdmfReader, vtkXdmf3Reader] if vtkXdmfReader else []
U32 = 2.0 ** -24
VTK_TRIANGLE, VTK_QUAD, VTK_TETRA = 5, 9, 10

args = arguments()
# a time step of many digits: the output times must survive the XDMF text
L, v1, t1, dt = 0.04, 0.5, 2e-6, 1.2345678e-7
n_steps, every = 190, 50
n_cells = 16 * 4 * 4 * 5
n_vertices = 17 * 5 * 5
CELL_FIELDS = ("energy_density", "max_bond_stretch", "broken_bonds", "overstretched_bonds", "damage",
               "material_id", "mpi_rank")
out_steps = list(range(0, n_steps, every)) + [n_steps]
base = [
    "Problem/Type=dynamic fracture",
    f"Mesh/Box upper corner={L}, 0.01, 0.01", "Mesh/Box subdivisions=16, 4, 4",
    "Material/Young modulus=50e9", "Material/Poisson ratio=0.2", "Material/Density=2400",
    "Material/Crack strain=1.3e-4", "Potential/Type=nonlinear", "Potential/Cut-off=1.0114",
    f"Loads/Prescribed velocity=0: x: -{v1} * min(t / {t1}, 1); 1: x: {v1} * min(t / {t1}, 1)",
    f"Time/Time step={dt}", f"Time/End time={n_steps * dt}",
    "Fracture/Thickness=0.01", "Fracture/Notch tip=0.02, 0.005, 0.005", "Fracture/Tip direction=0, 1, 0",
    "Fracture/Check interval=5", "Output/Series interval=10", f"Output/VTU interval={every}"]


# --- readers -----------------------------------------------------------------

def read_pvd(directory, name):
    """[(time, vtkUnstructuredGrid)] of a .pvd series."""
    root = ET.parse(os.path.join(directory, name + ".pvd")).getroot()
    steps = []
    for d in root.iter("DataSet"):
        r = vtkXMLPUnstructuredGridReader()
        r.SetFileName(os.path.join(directory, d.get("file")))
        r.Update()
        steps.append((float(d.get("timestep")), r.GetOutput()))
    return steps


def grid_arrays(grid):
    """points, cells (list of point-index arrays), cell types, point and cell
    arrays of a vtkUnstructuredGrid, as numpy."""
    x = vtk_to_numpy(grid.GetPoints().GetData()).astype(np.float64) if grid.GetNumberOfPoints() else np.zeros((0, 3))
    cells, types = [], []
    for i in range(grid.GetNumberOfCells()):
        ids = grid.GetCell(i).GetPointIds()
        cells.append(np.array([ids.GetId(k) for k in range(ids.GetNumberOfIds())]))
        types.append(grid.GetCellType(i))
    pd, cd = grid.GetPointData(), grid.GetCellData()
    point = {pd.GetArrayName(k): vtk_to_numpy(pd.GetArray(k)).astype(np.float64) for k in range(pd.GetNumberOfArrays())}
    cell = {cd.GetArrayName(k): vtk_to_numpy(cd.GetArray(k)).astype(np.float64) for k in range(cd.GetNumberOfArrays())}
    return dict(points=x, cells=cells, types=types, point=point, cell=cell)


XDMF_TYPES = {4: VTK_TRIANGLE, 5: VTK_QUAD, 6: VTK_TETRA}


def read_heavy(directory, item, files):
    dims = [int(n) for n in item.get("Dimensions").split()]
    if item.get("Format") == "XML":
        return np.array([float(v) for v in item.text.split()]).reshape(dims)
    path, dataset = item.text.strip().split(":")
    files.add(path)
    with h5py.File(os.path.join(directory, path), "r") as f:
        a = np.array(f[dataset.lstrip("/")])
    check(list(a.shape) == dims or (a.size == 0 and np.prod(dims) == 0),
          f"{path}:{dataset} has the shape {list(a.shape)} the XDMF gives ({dims})")
    return a.reshape(dims)


def read_xdmf(directory, name):
    """[(time, grid dict as grid_arrays gives)] of an XDMF 2 temporal
    collection, read from the XML and the HDF5 files it names; also the set
    of geometry files named."""
    root = ET.parse(os.path.join(directory, name + ".xdmf")).getroot()
    collection = root.find("Domain/Grid")
    check(collection.get("GridType") == "Collection" and collection.get("CollectionType") == "Temporal",
          f"{name}.xdmf holds a temporal collection")
    steps, mesh_files = [], set()
    for g in collection.findall("Grid"):
        t = float(g.find("Time").get("Value"))
        geometry, topology = g.find("Geometry"), g.find("Topology")
        check(geometry.get("GeometryType") == "XYZ", f"{name} t = {t:.4e}: XYZ geometry")
        x = read_heavy(directory, geometry.find("DataItem"), mesh_files)
        kind, n = topology.get("TopologyType"), int(topology.get("NumberOfElements"))
        files = set()
        item = topology.find("DataItem")
        conn = read_heavy(directory, item, files).astype(np.int64) if item is not None else np.zeros(0)
        cells, types = [], []
        if kind == "Tetrahedron":
            cells = list(conn.reshape(-1, 4))
            types = [VTK_TETRA] * len(cells)
        elif kind == "Mixed":
            conn, i = conn.ravel(), 0
            while i < len(conn):
                k = {4: 3, 5: 4, 6: 4}[int(conn[i])]
                types.append(XDMF_TYPES[int(conn[i])])
                cells.append(conn[i + 1:i + 1 + k])
                i += 1 + k
        else:
            check(False, f"{name}: unexpected topology {kind}")
        check(len(cells) == n, f"{name} t = {t:.4e}: {len(cells)} cells, NumberOfElements {n}")
        point, cell = {}, {}
        for a in g.findall("Attribute"):
            v = read_heavy(directory, a.find("DataItem"), files)
            (point if a.get("Center") == "Node" else cell)[a.get("Name")] = v.astype(np.float64)
        steps.append((t, dict(points=x.astype(np.float64), cells=cells, types=types, point=point, cell=cell)))
    return steps, mesh_files


def read_paraview(directory, name, reader):
    """[(time, grid dict)] through one of ParaView's XDMF readers, or None.
    (XDMF 3 resolves the HDF5 files' relative paths only from an absolute
    .xdmf path, which is what ParaView gives it.)"""
    if vtkXdmfReader is None:
        return None
    r = reader()
    r.SetFileName(os.path.abspath(os.path.join(directory, name + ".xdmf")))
    r.UpdateInformation()
    info, key = r.GetOutputInformation(0), vtkStreamingDemandDrivenPipeline.TIME_STEPS()
    times = [info.Get(key, i) for i in range(info.Length(key))] if info.Has(key) else [None]
    steps = []
    for t in times:
        if t is not None:
            r.UpdateTimeStep(t)
        else:
            r.Update()
        grid = r.GetOutputDataObject(0)
        if grid.IsA("vtkMultiBlockDataSet"):
            grid = grid.GetBlock(0)
        steps.append((t, grid_arrays(grid)))
    return steps


# --- comparisons -------------------------------------------------------------

def close32(a64, a32):
    """a32 is a64 rounded to float32 (and read back as float64)."""
    return a64.shape == a32.shape and bool(np.all(np.abs(a32 - a64) <= U32 * np.abs(a64)))


def compare(label, ref, got, per_cell_vtu_fields=()):
    """ref: the VTU grid (float32); got: the XDMF grid (float64)."""
    if not ref["cells"]:
        # XDMF 2 readers refuse an empty geometry: an empty step holds one
        # unused point
        check(not got["cells"] and len(got["points"]) <= 1, f"{label}: no cells, as in the VTU")
        return
    ok = len(ref["cells"]) == len(got["cells"]) and ref["types"] == got["types"]
    check(ok, f"{label}: {len(got['cells'])} cells of the VTU's types ({len(ref['cells'])} in the VTU)")
    if not ok:
        return
    check(len(got["points"]) == len(ref["points"]), f"{label}: {len(got['points'])} points (VTU {len(ref['points'])})")
    # the same points per cell, in the same order
    same = all(len(a) == len(b) and close32(got["points"][b], ref["points"][a]) for a, b in zip(ref["cells"], got["cells"]))
    check(same, f"{label}: every cell has the VTU cell's points (to float32)")
    for name, v in ref["point"].items():
        if name in per_cell_vtu_fields:
            # the VTU holds the facet's value at each of its points
            first = np.array([v[c[0]] for c in ref["cells"]])
            check(all(np.all(v[c] == v[c[0]]) for c in ref["cells"]), f"{label}: VTU {name} constant per cell")
            ok = name in got["cell"] and close32(got["cell"][name].ravel(), first)
            check(ok, f"{label}: cell field {name} equals the VTU's (to float32)")
            continue
        ok = name in got["point"]
        if ok:
            w = got["point"][name]
            w = w.reshape(len(w), -1)
            u = v.reshape(len(v), -1)
            ok = close32(w, u)
        check(ok, f"{label}: field {name} equals the VTU's (to float32)")
    extra = set(got["point"]) - set(ref["point"]) | set(got["cell"]) - set(per_cell_vtu_fields)
    check(not extra, f"{label}: no fields beyond the VTU's ({sorted(extra)})")


def compare_solution(label, ref, got):
    """ref: the VTU grid (float32, each vertex once per piece, the cell
    fields as cell data); got: the XDMF grid (float64, each vertex once). Points are paired by their float32
    coordinates, cells by their points."""
    ok = len(ref["cells"]) == len(got["cells"]) and ref["types"] == got["types"]
    check(ok, f"{label}: {len(got['cells'])} cells of the VTU's types ({len(ref['cells'])} in the VTU)")
    if not ok:
        return
    index = {tuple(p): k for k, p in enumerate(got["points"].astype(np.float32))}
    check(len(index) == len(got["points"]), f"{label}: {len(got['points'])} distinct points")
    to_got = np.array([index.get(tuple(p), -1) for p in ref["points"].astype(np.float32)])
    check(np.all(to_got >= 0), f"{label}: every VTU point is an XDMF point (to float32)")
    if np.any(to_got < 0):
        return
    check(set(to_got) == set(range(len(got["points"]))), f"{label}: every XDMF point is a VTU point")
    cell_of = {frozenset(int(i) for i in c): k for k, c in enumerate(got["cells"])}
    paired = [cell_of.get(frozenset(int(i) for i in to_got[c]), -1) for c in ref["cells"]]
    check(all(k >= 0 for k in paired) and len(set(paired)) == len(paired),
          f"{label}: every VTU cell's points are those of one XDMF cell")
    if any(k < 0 for k in paired):
        return
    for name, v in ref["cell"].items():
        ok = name in CELL_FIELDS and name in got["cell"] and close32(got["cell"][name].ravel()[paired], v.ravel())
        check(ok, f"{label}: cell field {name} equals the VTU's (to float32)")
    for name, v in ref["point"].items():
        ok = name in got["point"]
        if ok:
            w = got["point"][name]
            w = w.reshape(len(w), -1)[to_got]
            ok = close32(w, v.reshape(len(v), -1))
        check(ok, f"{label}: field {name} equals the VTU's at every point (to float32)")
    extra = set(got["point"]) - set(ref["point"]) | set(got["cell"]) - set(ref["cell"])
    check(not extra, f"{label}: no fields beyond the VTU's ({sorted(extra)})")


def polygon_area(p):
    return 0.5 * np.linalg.norm(sum(np.cross(p[k], p[(k + 1) % len(p)]) for k in range(len(p))))


def run_case(name, ranks):
    s = run(args, None, base + ["Output/Format=vtu and hdf5", "Output/Write in background=true"], name,
            ranks=ranks)
    d = os.path.join(args.work, name)
    check(s["n_ranks"] == ranks and s["end_time_reached"] and s["crack_initiated"],
          f"{name}: {ranks} rank(s), end time reached, crack initiated")
    expected_t = [k * dt for k in out_steps]

    vtu = read_pvd(d, "solution")
    xdmf, mesh_files = read_xdmf(d, "solution")
    t_x = [t for t, _ in xdmf]
    check(len(xdmf) == len(out_steps) and np.allclose(t_x, expected_t, rtol=1e-12, atol=0),
          f"{name}: solution.xdmf lists {len(xdmf)} steps at t = {', '.join(f'{t:.3e}' for t in t_x)} s "
          f"(steps {out_steps} x dt)")
    check(len(vtu) == len(xdmf) and np.allclose([t for t, _ in vtu], t_x, rtol=1e-5),
          f"{name}: solution.pvd lists the same {len(vtu)} steps")
    check(mesh_files == {"hdf5/solution_mesh.h5"}, f"{name}: every step names the one mesh file {sorted(mesh_files)}")
    for (t, ref), (_, got) in zip(vtu, xdmf):
        check(len(got["cells"]) == n_cells and len(got["points"]) == n_vertices,
              f"{name} t = {t:.3e}: {n_cells} cells and {n_vertices} points (each vertex once)")
        compare_solution(f"{name} solution t = {t:.3e} (h5py)", grid_arrays(ref), got)
    if "mpi_rank" in xdmf[-1][1]["cell"]:
        r = set(xdmf[-1][1]["cell"]["mpi_rank"].astype(int).ravel())
        check(r == set(range(ranks)), f"{name}: cells of ranks {sorted(r)}")
    for reader in READERS:
        pv = read_paraview(d, "solution", reader)
        label = f"ParaView {reader.__name__}"
        check(len(pv) == len(vtu) and np.allclose([t for t, _ in pv], t_x, rtol=1e-12, atol=0),
              f"{name}: {label} sees {len(pv)} time steps at the same times")
        for (t, ref), (_, got) in zip(vtu, pv):
            compare_solution(f"{name} solution t = {t:.3e} ({label})", grid_arrays(ref), got)

    crack_vtu = read_pvd(d, "crack_surface")
    crack_xdmf, _ = read_xdmf(d, "crack_surface")
    check(len(crack_xdmf) == len(out_steps) and np.allclose([t for t, _ in crack_xdmf], expected_t, rtol=1e-12),
          f"{name}: crack_surface.xdmf lists {len(crack_xdmf)} steps at the output times")
    fields = ("time_appeared", "damage", "area")
    for (t, ref), (_, got) in zip(crack_vtu, crack_xdmf):
        compare(f"{name} crack surface t = {t:.3e} (h5py)", grid_arrays(ref), got, fields)
    t, last = crack_xdmf[-1]
    n_tri, n_quad = last["types"].count(VTK_TRIANGLE), last["types"].count(VTK_QUAD)
    areas = np.array([polygon_area(last["points"][c]) for c in last["cells"]])
    A = s["final_crack_area"]
    check(len(last["cells"]) > 0 and abs(areas.sum() - A) <= 1e-12 * A,
          f"{name}: last crack surface {n_tri} triangles + {n_quad} quadrilaterals, area from the points "
          f"{areas.sum():.15e} m^2 = final_crack_area {A:.15e} m^2 (1e-12)")
    if len(last["cells"]):
        check(np.allclose(areas, last["cell"]["area"].ravel(), rtol=1e-12, atol=0),
              f"{name}: each facet's 'area' is the area of its points")
    for reader in READERS:
        pvc = read_paraview(d, "crack_surface", reader)
        label = f"ParaView {reader.__name__}"
        check(len(pvc) == len(crack_vtu), f"{name}: {label} sees {len(pvc)} crack surface steps")
        for (t, ref), (_, got) in zip(crack_vtu, pvc):
            compare(f"{name} crack surface t = {t:.3e} ({label})", grid_arrays(ref), got, fields)
    leftovers = [os.path.join(r, f) for r, _, fs in os.walk(d) for f in fs if ".tmp" in f]
    check(not leftovers, f"{name}: no temporary files left ({leftovers[:3]})")


if vtkXdmfReader is None:
    print("note: ParaView's python modules (vtkIOXdmf2) are not importable: the XDMF files are read "
          "with h5py only (python3-paraview adds ParaView's reader)")
run_case("both_1", 1)
run_case("both_2", 2)

# one format alone: the other's files are not written
short = base[:-1] + [f"Time/End time={10 * dt}", "Output/VTU interval=5"]
run(args, None, short, "vtu_only")
d = os.path.join(args.work, "vtu_only")
check(os.path.exists(os.path.join(d, "solution.pvd")) and not os.path.exists(os.path.join(d, "hdf5"))
      and not os.path.exists(os.path.join(d, "solution.xdmf")), "Format = auto (default) on 1280 cells: VTU only, no hdf5/")
run(args, None, short + ["Output/Format=hdf5"], "hdf5_only", ranks=2)
d = os.path.join(args.work, "hdf5_only")
steps, _ = read_xdmf(d, "solution")
check(len(steps) == 3 and not os.path.exists(os.path.join(d, "vtu"))
      and not os.path.exists(os.path.join(d, "solution.pvd")),
      f"Format = hdf5: {len(steps)} XDMF steps (0, 5, 10), no vtu/")
finish()
