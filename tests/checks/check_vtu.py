"""The VTU/PVTU/PVD output read back with VTK's own reader (python3-vtk9):
array names, sizes and values of a 2-rank calibration check on the box."""
import os
import xml.etree.ElementTree as ET

import numpy as np
import vtk
from vtk.util.numpy_support import vtk_to_numpy

from common import arguments, run, check, finish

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
u = vtk_to_numpy(disp)
x = vtk_to_numpy(grid.GetPoints().GetData())
top, bottom = np.isclose(x[:, 2], 1.0), np.isclose(x[:, 2], 0.0)
check(np.allclose(u[top, 2], delta, rtol=1e-9, atol=0), "u_z = delta on the top face")
check(np.allclose(u[bottom, 2], 0.0, atol=1e-20), "u_z = 0 on the bottom face")
# lateral contraction: u_x grows from x = 0 to x = 1 negatively (nu > 0)
check(u[np.isclose(x[:, 0], 1.0), 0].mean() < u[np.isclose(x[:, 0], 0.0), 0].mean(), "lateral contraction in x")

# deal.II 9.4 writes cell data as values at each cell's own (duplicated)
# points: constant over every cell, which is what ParaView shows.
conn = vtk_to_numpy(grid.GetCells().GetConnectivityArray()).reshape(-1, 4)
cell_values = {}
for name in ("energy_density", "max_bond_stretch", "broken_bonds", "material_id", "mpi_rank"):
    a = pd.GetArray(name)
    check(a is not None and a.GetNumberOfComponents() == 1, f"array {name}")
    v = vtk_to_numpy(a)[conn]
    check(np.all(v == v[:, :1]), f"{name} is constant on each cell")
    cell_values[name] = v[:, 0]
e = cell_values["energy_density"]
E, strain = s["apparent_young_modulus"], delta
# mean energy density = 1/2 sigma eps = 1/2 E* eps^2 for the whole specimen (volume 1)
check(abs(e.mean() - 0.5 * E * strain ** 2) < 0.25 * 0.5 * E * strain ** 2 and (e >= -1e-12).all(),
      f"energy density mean {e.mean():.4g} J/m^3 near E* eps^2/2 = {0.5 * E * strain ** 2:.4g}")
st = cell_values["max_bond_stretch"]
check(((st > 1.0) & (st < 1.0 + 5 * strain)).all(), "largest bond stretch between 1 and 1 + 5 eps")
check((cell_values["broken_bonds"] == 0).all(), "no broken bonds at 1e-6 strain")
ranks = set(cell_values["mpi_rank"].astype(int))
check(ranks == {0, 1}, f"cells from ranks {sorted(ranks)}")
check(not [f for f in os.listdir(os.path.join(out, "vtu")) if ".tmp." in f], "no temporary files left")
finish()
