"""Opens a run's solution.xdmf and solution.pvd in ParaView and prints, per
output step, their number of points and cells and the range of each field,
and whether the ranges agree (to float32: the VTU is written in float32).

    xvfb-run -a pvbatch scripts/compare_xdmf_vtu.py OUTPUT_DIRECTORY

(a run with 'Output/Format = vtu and hdf5'). pvbatch may print a GLX error
while tearing down: judge by the lines printed, the last 'PASS' or 'FAIL'."""
import os
import sys
import xml.etree.ElementTree as ET

from paraview.simple import OpenDataFile, XDMFReader, UpdatePipeline
from paraview import servermanager

directory = sys.argv[1]
xdmf = XDMFReader(FileNames=[os.path.join(directory, "solution.xdmf")])
# the .pvd's records one by one: its times have 7 digits, and a reader
# asked for the XDMF's exact time may snap to a neighbouring record
records = [d.get("file") for d in ET.parse(os.path.join(directory, "solution.pvd")).getroot().iter("DataSet")]
times = [float(t) for t in xdmf.TimestepValues]
print(f"solution.xdmf: {len(times)} time steps, solution.pvd {len(records)} records")
ok = len(times) == len(records)


def ranges(source, t):
    UpdatePipeline(time=t, proxy=source)
    data = servermanager.Fetch(source)
    if data.IsA("vtkMultiBlockDataSet"):
        data = data.GetBlock(0)
    out = {}
    for kind, arrays in (("point", data.GetPointData()), ("cell", data.GetCellData())):
        for k in range(arrays.GetNumberOfArrays()):
            a = arrays.GetArray(k)
            out[a.GetName()] = (kind, a.GetRange(-1) if a.GetNumberOfComponents() > 1 else a.GetRange(0))
    return data.GetNumberOfPoints(), data.GetNumberOfCells(), out


for t, record in zip(times, records):
    nx, cx, fx = ranges(xdmf, t)
    nv, cv, fv = ranges(OpenDataFile(os.path.join(directory, record)), 0.)
    print(f"t = {t:.6e}: XDMF {nx} points, {cx} cells; VTU {nv} points, {cv} cells")
    ok &= cx == cv
    for name, (kind, r) in sorted(fx.items()):
        if name not in fv:
            continue
        rv = fv[name][1]
        same = all(abs(a - b) <= 2.0 ** -23 * max(abs(a), abs(b)) + 1e-300 for a, b in zip(r, rv))
        ok &= same
        print(f"  {name:20s} ({kind:5s}) XDMF [{r[0]:.9g}, {r[1]:.9g}]  VTU [{rv[0]:.9g}, {rv[1]:.9g}]"
              f"  {'same' if same else 'DIFFERENT'}")
print("PASS" if ok else "FAIL")
