"""The VTU/PVTU/PVD output read back with VTK's own reader (python3-vtk9):
array names, sizes and values of a 2-rank calibration check on the box.

Each piece holds its cells' vertices once, the cell fields as cell data.
The energy check is exact up to storage: the cell field energy_density
integrated over the mesh (sum of energy_density x cell volume, the volumes
computed from the cells' points in the file) must give summary.json's
strain_energy to the rounding of float32 storage (tolerance derived below),
and strain_energy must equal the work of the load F delta / 2 (Clapeyron's
theorem for a linear response) to 1e-3: the response at 1e-6 strain is
linear to about 1e-4 (the stretch enters the potential's Taylor series with
terms of relative size (p + q) eps ~ 1e-5 to 1e-4)."""
import os
import xml.etree.ElementTree as ET

import numpy as np
import vtk
from vtk.util.numpy_support import vtk_to_numpy

from common import arguments, run, check, finish

# float32 round-to-nearest: |fl(a) - a| <= U32 |a|
U32 = 2.0 ** -24

args = arguments()
delta = 1e-6
s = run(args, None, ["Mesh/Box subdivisions=4,3,5"], "vtu", ranks=2)
out = os.path.join(args.work, "vtu")
pvd = ET.parse(os.path.join(out, "solution.pvd")).getroot()
files = [d.get("file") for d in pvd.iter("DataSet")]
check(len(files) == 1, f"solution.pvd lists {len(files)} step(s)")
reader = vtk.vtkXMLPUnstructuredGridReader()
reader.SetFileName(os.path.join(out, files[0]))
reader.Update()
grid = reader.GetOutput()
n_cells = 4 * 3 * 5 * 5
check(grid.GetNumberOfCells() == n_cells, f"{grid.GetNumberOfCells()} cells read (expected {n_cells})")
check(all(grid.GetCellType(i) == vtk.VTK_TETRA for i in range(grid.GetNumberOfCells())), "all cells are VTK_TETRA")

pd, cd = grid.GetPointData(), grid.GetCellData()
disp = pd.GetArray("displacement")
check(disp is not None and disp.GetNumberOfComponents() == 3, "displacement is one 3-component array")
# the pieces are Float32: compare in float64 to the float32 rounding of delta
u = vtk_to_numpy(disp).astype(np.float64)
x = vtk_to_numpy(grid.GetPoints().GetData()).astype(np.float64)
top, bottom = np.isclose(x[:, 2], 1.0), np.isclose(x[:, 2], 0.0)
check(top.any() and np.all(np.abs(u[top, 2] - delta) <= U32 * delta), "u_z = delta on the top face (to float32)")
check(bottom.any() and np.all(u[bottom, 2] == 0.0), "u_z = 0 on the bottom face")
# lateral contraction: u_x grows from x = 0 to x = 1 negatively (nu > 0)
check(u[np.isclose(x[:, 0], 1.0), 0].mean() < u[np.isclose(x[:, 0], 0.0), 0].mean(), "lateral contraction in x")

# Each piece holds each mesh vertex its cells use once (VtuPiece), the cell
# fields as cell data: 120 vertices of the 4 x 3 x 5 box, the ones on the
# ranks' interface once per piece.
conn = vtk_to_numpy(grid.GetCells().GetConnectivityArray()).reshape(-1, 4)
n_points, n_vertices = grid.GetNumberOfPoints(), 5 * 4 * 6
n_distinct = len(np.unique(x, axis=0))
check(n_distinct == n_vertices and n_points < 2 * n_vertices,
      f"{n_points} points, {n_distinct} distinct: each of the {n_vertices} vertices once per piece")
check(sorted(set(conn.ravel())) == list(range(n_points)), "every point belongs to a cell")
check([pd.GetArrayName(k) for k in range(pd.GetNumberOfArrays())] == ["displacement"],
      "the point data is the displacement alone (a static problem)")
cell_values = {}
for name in ("energy_density", "max_bond_stretch", "broken_bonds", "overstretched_bonds", "damage",
             "material_id", "mpi_rank"):
    a = cd.GetArray(name)
    ok = a is not None and a.GetNumberOfComponents() == 1 and a.GetNumberOfTuples() == n_cells
    check(ok, f"cell array {name}: 1 component, {n_cells} tuples")
    if ok:
        cell_values[name] = vtk_to_numpy(a).astype(np.float64)

# Energy: sum over cells of energy_density x volume against summary.json.
# Tolerance: both factors are read from float32 storage.
#  - energy_density: |e32 - e| <= U32 |e|, so the term errs by U32 |e| V;
#  - the volume V = det(x1 - x0, x2 - x0, x3 - x0) / 6 from float32 points,
#    each coordinate off by at most U32 |x_ak|: to first order V errs by at
#    most sum_a,k |dV/dx_ak| U32 |x_ak|, dV/dx_a the face-area vectors / 3.
# Summed over the cells: tol = U32 sum_i |e_i| (V_i + sum_a,k |dV_i/dx_ak| |x_ak|).
# The double-precision values themselves (clbc's field is (W - W_rest) / V
# per cell, its strain energy sums W - W_rest per bond: different orders of
# cancelling a cohesive energy ~1e7 times larger at this strain, 1e-16 x 1e7
# = 1e-9 relative per rounding) and numpy's float64 sum add ~1e-9: a margin
# of 1e-8 x strain_energy covers them.
p = x[conn]                                    # (cells, 4 vertices, 3)
e1, e2, e3 = p[:, 1] - p[:, 0], p[:, 2] - p[:, 0], p[:, 3] - p[:, 0]
det = np.einsum("ij,ij->i", e1, np.cross(e2, e3))
check((det > 0).all(), "every tetrahedron positively oriented (VTK's convention)")
V = np.abs(det) / 6.0
grad = np.empty_like(p)                        # dV/dx_a (signed volume)
grad[:, 1] = np.cross(e2, e3) / 6.0
grad[:, 2] = np.cross(e3, e1) / 6.0
grad[:, 3] = np.cross(e1, e2) / 6.0
grad[:, 0] = -(grad[:, 1] + grad[:, 2] + grad[:, 3])
check(np.isclose(V.sum(), s["mesh_volume"], rtol=1e-6, atol=0), f"cell volumes sum to {V.sum():.9g} m^3 (summary {s['mesh_volume']:.9g})")
if "energy_density" in cell_values:
    e = cell_values["energy_density"]
    U_vtu = float(np.sum(e * V))
    U = s["strain_energy"]
    dV = np.sum(np.abs(grad) * np.abs(p), axis=(1, 2))
    tol = U32 * float(np.sum(np.abs(e) * (V + dV))) + 1e-8 * abs(U)
    check(abs(U_vtu - U) <= tol,
          f"integrated energy density {U_vtu:.10g} J vs summary strain_energy {U:.10g} J: "
          f"diff {abs(U_vtu - U):.2e} <= float32 tolerance {tol:.2e} ({tol / U:.1e} relative)")
    # every bond term and every angle term is >= 0 about the rest state
    check((e >= -U32 * np.abs(e).max()).all(), "energy density >= 0 in every cell")
W = s["work_of_load"]
rel = abs(s["strain_energy"] - W) / W
check(rel <= 1e-3, f"Clapeyron: strain_energy {s['strain_energy']:.8g} J vs F delta / 2 = {W:.8g} J (rel {rel:.1e} <= 1e-3)")
strain = delta
if "max_bond_stretch" in cell_values:
    st = cell_values["max_bond_stretch"]
    check(((st > 1.0) & (st < 1.0 + 5 * strain)).all(), "largest bond stretch between 1 and 1 + 5 eps")
for name in ("broken_bonds", "overstretched_bonds", "damage"):
    if name in cell_values:
        check((cell_values[name] == 0).all(), f"{name} = 0 in every cell at 1e-6 strain (elastic)")
if "mpi_rank" in cell_values:
    ranks = set(cell_values["mpi_rank"].astype(int))
    check(ranks == {0, 1}, f"cells from ranks {sorted(ranks)}")
check(cd.GetNumberOfArrays() == 7, f"{cd.GetNumberOfArrays()} cell-data arrays (7 expected)")
check(not [f for f in os.listdir(os.path.join(out, "vtu")) if ".tmp." in f], "no temporary files left")
finish()
