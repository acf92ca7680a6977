"""Renders the crack surface of a clbc dynamic-fracture run, coloured by the
time each facet appeared, over the outline of the body, to a PNG. Runs under
ParaView's pvbatch, offscreen (Debian: paraview, python3-paraview, xvfb):

    xvfb-run -a pvbatch scripts/render_crack.py OUTPUT_DIR [--view x|y|z]
        [--out FILE.png] [--size W H]

OUTPUT_DIR holds crack_surface.pvd and solution.pvd (Output/Write VTU =
true). The last record of crack_surface.pvd is drawn (the facets of every
cell over-stretched then, in the reference configuration), seen along the
given axis (default z, the thickness of the slab and the beam), with the
body's outline from solution.pvd. The PNG (default
OUTPUT_DIR/crack_surface.png) is written to a temporary name and renamed.
pvbatch may print a GLX error and exit non-zero while tearing down after the
picture is saved: the script prints 'wrote FILE' when it is.
"""
import argparse
import os
import sys

from paraview.simple import (ColorBy, GetActiveViewOrCreate, GetColorTransferFunction,
                             GetOpacityTransferFunction,
                             GetScalarBar, Outline, PVDReader, ResetCamera, SaveScreenshot,
                             Show, UpdatePipeline)


def main():
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("directory")
    p.add_argument("--view", choices="xyz", default="z")
    p.add_argument("--out")
    p.add_argument("--size", nargs=2, type=int, default=[1200, 700])
    a = p.parse_args()
    crack_pvd = os.path.join(a.directory, "crack_surface.pvd")
    body_pvd = os.path.join(a.directory, "solution.pvd")
    for f in (crack_pvd, body_pvd):
        if not os.path.isfile(f):
            sys.exit(f"render_crack.py: error: {f} not found (a run with Output/Write VTU = true)")
    out = a.out or os.path.join(a.directory, "crack_surface.png")

    crack = PVDReader(FileName=crack_pvd)
    times = [float(t) for t in crack.TimestepValues] or [0.]
    body = PVDReader(FileName=body_pvd)
    outline = Outline(Input=body)

    view = GetActiveViewOrCreate("RenderView")
    view.ViewSize = a.size
    view.ViewTime = times[-1]
    view.OrientationAxesVisibility = 1
    view.Background = [1, 1, 1]
    try:
        view.UseColorPaletteForBackground = 0
    except AttributeError:
        pass
    UpdatePipeline(time=times[-1], proxy=crack)
    shown = Show(crack, view)
    ColorBy(shown, ("POINTS", "time_appeared"))  # per facet, written on its points
    lut = GetColorTransferFunction("time_appeared")
    lut.ApplyPreset("Turbo", True)
    # the range of the last record (the first ones may be empty)
    arr = crack.PointData["time_appeared"] if "time_appeared" in crack.PointData.keys() else None
    if arr is not None:
        lo, hi = arr.GetRange()
        if hi > lo:
            lut.RescaleTransferFunction(lo, hi)
            GetOpacityTransferFunction("time_appeared").RescaleTransferFunction(lo, hi)
            lut.AutomaticRescaleRangeMode = "Never"
    shown.SetScalarBarVisibility(view, True)
    bar = GetScalarBar(lut, view)
    bar.Title = "time appeared (s)"
    bar.ComponentTitle = ""
    bar.TitleColor = bar.LabelColor = [0, 0, 0]
    o = Show(outline, view)
    o.DiffuseColor = o.AmbientColor = [0, 0, 0]

    axis = "xyz".index(a.view)
    up = [0, 1, 0] if a.view != "y" else [0, 0, 1]
    direction = [0, 0, 0]
    direction[axis] = -1
    view.CameraPosition = [-d for d in direction]
    view.CameraFocalPoint = [0, 0, 0]
    view.CameraViewUp = up
    ResetCamera(view)
    view.CameraParallelProjection = 1

    tmp = out + ".part.png"
    SaveScreenshot(tmp, view, ImageResolution=a.size, TransparentBackground=0)
    os.replace(tmp, out)
    print(f"wrote {out}")


if __name__ == "__main__":
    main()
