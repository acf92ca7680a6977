"""Pictures of a dynamic-fracture run's crack surface at its last output
(ParaView's pvbatch, offscreen):

    xvfb-run -a -s "-screen 0 1600x1200x24" pvbatch scripts/render_crack_surface.py OUTPUT_DIR PREFIX

writes PREFIX_front.png (view along z, the beam's outline) and PREFIX_3d.png,
the facets coloured by the time they appeared. Needs Debian's paraview,
python3-paraview, xvfb, xauth and libgl1-mesa-dri. pvbatch may print a GLX
error while tearing down after the pictures are saved: judge by the files.
"""
import glob
import sys

from paraview.simple import (ColorBy, CreateView, GetColorTransferFunction, GetScalarBar, Outline,
                             SaveScreenshot, Show, XMLPartitionedUnstructuredGridReader)

out, prefix = sys.argv[1], sys.argv[2]
last = lambda pattern: sorted(glob.glob(f"{out}/vtu/{pattern}_*.pvtu"))[-1]
cracks = XMLPartitionedUnstructuredGridReader(FileName=last("crack_surface"))
solid = XMLPartitionedUnstructuredGridReader(FileName=last("solution"))
solid.UpdatePipeline()
(x0, x1, y0, y1, z0, z1) = solid.GetDataInformation().GetBounds()
view = CreateView("RenderView")
view.ViewSize = [1400, 560]
view.OrientationAxesVisibility = 0
outline = Show(Outline(Input=solid), view)
outline.DiffuseColor = outline.AmbientColor = [0.9, 0.9, 0.9]
shown = Show(cracks, view)
ColorBy(shown, ("POINTS", "time_appeared"))
lut = GetColorTransferFunction("time_appeared")
lut.ApplyPreset("Viridis (matplotlib)", True)
shown.SetScalarBarVisibility(view, True)
GetScalarBar(lut, view).Title = "crack facet appeared at (s)"
cx, cy, cz = (x0 + x1) / 2, (y0 + y1) / 2, (z0 + z1) / 2
view.CameraFocalPoint = [cx, cy, cz]
view.CameraPosition = [cx, cy, cz + 4 * (x1 - x0)]
view.CameraViewUp = [0, 1, 0]
view.CameraParallelProjection = 1
view.CameraParallelScale = 0.63 * (y1 - y0)
SaveScreenshot(f"{prefix}_front.png", view, ImageResolution=[1400, 560])
view.CameraParallelProjection = 0
view.CameraPosition = [cx + 1.2 * (x1 - x0), cy + 1.1 * (y1 - y0), cz + 1.3 * (x1 - x0)]
view.CameraViewAngle = 30
SaveScreenshot(f"{prefix}_3d.png", view, ImageResolution=[1400, 700])
print("wrote", f"{prefix}_front.png", f"{prefix}_3d.png")
