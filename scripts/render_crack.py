"""Renders the crack surface of a clbc dynamic-fracture run, coloured by the
time each facet appeared, inside the body with its notch, supports and
loads, to a PNG. Runs under ParaView's pvbatch, offscreen (Debian: paraview,
python3-paraview, xvfb, xauth, libgl1-mesa-dri):

    xvfb-run -a pvbatch scripts/render_crack.py OUTPUT_DIR [--view x|y|z]
        [--out FILE.png] [--width W]

OUTPUT_DIR holds crack_surface.pvd and solution.pvd (Output/Write VTU =
true) and parameters_used.prm. The last record of crack_surface.pvd is drawn
(the facets of every cell over-stretched then, in the reference
configuration), seen along the given axis (default z, the thickness of the
slab and the beam), over the body: its section in light grey and its edges
(the notch's flanks and tip among them) in black. From parameters_used.prm:
the node sets that carry a prescribed displacement (blue wedges: supports)
or velocity or traction (red arrows: loads), labelled with their entries,
and the notch tip (Fracture/Notch tip). Loads on boundary ids are drawn from
the Gmsh file the run meshed into OUTPUT_DIR (<name>.msh, its physical
surfaces) when it is there. The camera is fitted to the body and its marks;
the picture is W pixels wide (default 1600) and as high as they need.
The PNG (default OUTPUT_DIR/crack_surface.png) is written to a temporary name
and renamed. pvbatch may print a GLX error and exit non-zero while tearing
down after the picture is saved: the script prints 'wrote FILE' when it is.
"""
import argparse
import glob
import math
import os
import re
import sys

from paraview.simple import (CleantoGrid, ColorBy, ExtractSurface, FeatureEdges, GetActiveViewOrCreate,
                             GetColorTransferFunction, GetOpacityTransferFunction, GetScalarBar,
                             PVDReader, PolyLineSource, SaveScreenshot, Show, Slice, Sphere, Text,
                             UpdatePipeline, a3DText, Transform)

BLUE = [0.1, 0.3, 0.85]
RED = [0.85, 0.1, 0.1]


def solid(display, color):
    """One colour, no array, unshaded (the colour as given)."""
    display.ColorArrayName = ["POINTS", ""]
    display.DiffuseColor = display.AmbientColor = color
    display.Ambient, display.Diffuse = 1., 0.


def prm_entries(path):
    """'Section/Entry' -> value of a parameters_used.prm (continuations joined)."""
    entries, sections = {}, []
    if not os.path.isfile(path):
        return entries
    text = open(path).read().replace("\\\n", " ")
    for line in text.splitlines():
        line = line.split("#")[0].strip()
        if line.startswith("subsection "):
            sections.append(line[len("subsection "):].strip())
        elif line == "end" and sections:
            sections.pop()
        elif line.startswith("set ") and "=" in line:
            name, value = line[4:].split("=", 1)
            entries["/".join(sections + [name.strip()])] = value.strip()
    return entries


def node_sets(value):
    """name -> (lower, upper) of 'Mesh/Node sets'."""
    sets = {}
    for item in filter(None, (s.strip() for s in value.split(";"))):
        name, box = item.split(":", 1)
        c = [float(x) for x in box.split(",")]
        sets[name.strip()] = (c[:3], c[3:])
    return sets


def load_items(entries):
    """(kind, target, components, expression) of the Loads entries."""
    items = []
    for kind, entry in (("displacement", "Prescribed displacement"),
                        ("velocity", "Prescribed velocity"), ("traction", "Traction")):
        for item in filter(None, (s.strip() for s in entries.get("Loads/" + entry, "").split(";"))):
            parts = [p.strip() for p in item.split(":", 2)]
            if len(parts) == 3:
                items.append((kind, parts[0], parts[1], parts[2]))
    return items


def sign_of(expression, t, where):
    """The sign of a load expression (muparser) at time t and point where;
    by its leading minus if Python cannot evaluate it."""
    names = {k: getattr(math, k) for k in ("sqrt", "sin", "cos", "tan", "exp", "log", "pi", "tanh")}
    names.update(min=min, max=max, abs=abs, t=t, x=where[0], y=where[1], z=where[2])
    try:
        v = float(eval(expression.replace("^", "**"), {"__builtins__": {}}, names))
        if v != 0:
            return 1 if v > 0 else -1
    except Exception:
        pass
    return -1 if expression.lstrip().startswith("-") else 1


def msh_boundary_boxes(path):
    """physical surface tag -> bounding box (lower, upper) of its triangles,
    from a Gmsh 4 ASCII file; {} if it is not one."""
    boxes = {}
    try:
        lines = open(path).read().split("\n")
    except OSError:
        return boxes
    try:
        i = lines.index("$MeshFormat")
        if not lines[i + 1].startswith("4") or lines[i + 1].split()[1] != "0":
            return boxes
        # surfaces' physical tags
        i = lines.index("$Entities")
        n_points, n_curves, n_surfaces, _ = (int(x) for x in lines[i + 1].split())
        surface_tags = {}
        for line in lines[i + 2 + n_points + n_curves:i + 2 + n_points + n_curves + n_surfaces]:
            f = line.split()
            n_phys = int(f[7])
            surface_tags[int(f[0])] = [int(x) for x in f[8:8 + n_phys]]
        # nodes
        i = lines.index("$Nodes")
        n_blocks = int(lines[i + 1].split()[0])
        nodes, k = {}, i + 2
        for _ in range(n_blocks):
            _, _, parametric, n = (int(x) for x in lines[k].split())
            tags = [int(lines[k + 1 + j]) for j in range(n)]
            for j, t in enumerate(tags):
                nodes[t] = [float(x) for x in lines[k + 1 + n + j].split()[:3]]
            k += 1 + 2 * n
        # surface triangles by entity
        i = lines.index("$Elements")
        n_blocks = int(lines[i + 1].split()[0])
        k = i + 2
        for _ in range(n_blocks):
            dim, entity, etype, n = (int(x) for x in lines[k].split())
            if dim == 2 and etype == 2:
                for line in lines[k + 1:k + 1 + n]:
                    for v in line.split()[1:4]:
                        p = nodes[int(v)]
                        for tag in surface_tags.get(entity, []):
                            lo, hi = boxes.setdefault(tag, ([math.inf] * 3, [-math.inf] * 3))
                            for c in range(3):
                                lo[c], hi[c] = min(lo[c], p[c]), max(hi[c], p[c])
            k += 1 + n
    except (ValueError, IndexError, KeyError):
        return {}
    return boxes


def main():
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("directory")
    p.add_argument("--view", choices="xyz", default="z")
    p.add_argument("--out")
    p.add_argument("--width", type=int, default=1600)
    p.add_argument("--size", nargs=2, type=int, metavar=("W", "H"),
                   help="as before: W is the width; the height is fitted to the body")
    a = p.parse_args()
    if a.size:
        a.width = a.size[0]
    crack_pvd = os.path.join(a.directory, "crack_surface.pvd")
    body_pvd = os.path.join(a.directory, "solution.pvd")
    for f in (crack_pvd, body_pvd):
        if not os.path.isfile(f):
            sys.exit(f"render_crack.py: error: {f} not found (a run with Output/Write VTU = true)")
    out = a.out or os.path.join(a.directory, "crack_surface.png")
    entries = prm_entries(os.path.join(a.directory, "parameters_used.prm"))

    crack = PVDReader(FileName=crack_pvd)
    times = [float(t) for t in crack.TimestepValues] or [0.]
    body = PVDReader(FileName=body_pvd)
    UpdatePipeline(time=times[-1], proxy=body)
    lo = list(body.GetDataInformation().GetBounds()[0::2])
    hi = list(body.GetDataInformation().GetBounds()[1::2])
    axis = "xyz".index(a.view)
    # the picture's horizontal and vertical axes
    right, up = {0: (2, 1), 1: (0, 2), 2: (0, 1)}[axis]
    size = max(hi[right] - lo[right], hi[up] - lo[up])
    mark = 0.05 * min(hi[right] - lo[right], hi[up] - lo[up])  # glyph size
    front = hi[axis] + 0.01 * size  # marks in front of the body

    def point(r, u, depth=front):
        q = [0., 0., 0.]
        q[right], q[up], q[axis] = r, u, depth
        return q

    view = GetActiveViewOrCreate("RenderView")
    view.OrientationAxesVisibility = 0
    view.Background = [1, 1, 1]
    try:
        view.UseColorPaletteForBackground = 0
    except AttributeError:
        pass
    view.ViewTime = times[-1]

    # the body: its section at the back (under everything else) and its edges
    section = Slice(Input=body)
    section.SliceType = "Plane"
    section.SliceType.Origin = point(0, 0, lo[axis] + 1e-3 * (hi[axis] - lo[axis]))
    section.SliceType.Normal = [1. if c == axis else 0. for c in range(3)]
    s = Show(section, view)
    solid(s, [0.9, 0.9, 0.9])
    # (each cell has its own copies of its vertices in the VTU: merge them,
    # else every cell face is a surface)
    edges = FeatureEdges(Input=ExtractSurface(Input=CleantoGrid(Input=body)))
    edges.FeatureAngle = 30
    edges.BoundaryEdges = 0
    edges.NonManifoldEdges = 0
    e = Show(edges, view)
    solid(e, [0, 0, 0])
    e.LineWidth = 1.5

    # the crack: its facets, and their edges widened, seen edge-on along z
    UpdatePipeline(time=times[-1], proxy=crack)
    lut = GetColorTransferFunction("time_appeared")
    lut.ApplyPreset("Turbo", True)
    arr = crack.PointData["time_appeared"] if "time_appeared" in crack.PointData.keys() else None
    n_facets = crack.GetDataInformation().GetNumberOfCells()
    if arr is not None and n_facets > 0:
        t_lo, t_hi = arr.GetRange()
        if t_hi > t_lo:
            lut.RescaleTransferFunction(t_lo, t_hi)
            GetOpacityTransferFunction("time_appeared").RescaleTransferFunction(t_lo, t_hi)
            lut.AutomaticRescaleRangeMode = "Never"
        for source, representation in ((crack, "Surface"), (ExtractSurface(Input=crack), "Wireframe")):
            c = Show(source, view)
            c.SetRepresentationType(representation)
            ColorBy(c, ("POINTS", "time_appeared"))
            c.LineWidth = 3
        c.SetScalarBarVisibility(view, True)
        bar = GetScalarBar(lut, view)
        bar.Title = "time the facet appeared (s)"
        bar.ComponentTitle = ""
        bar.TitleColor = bar.LabelColor = [0, 0, 0]
        bar.Orientation = "Horizontal"
        bar.WindowLocation = "Any Location"
        bar.Position = [0.62, 0.02]
        bar.ScalarBarLength = 0.33
        bar.TitleFontSize = bar.LabelFontSize = 14

    extent_lo, extent_hi = [lo[right], lo[up]], [hi[right], hi[up]]

    def label(text, r, u, color, align="left"):
        t = a3DText(Text=text)
        height = max(0.45 * mark, 0.008 * size)  # readable in a long thin view too
        tr = Transform(Input=t)
        tr.Transform.Scale = [height, height, height]
        width = 0.75 * height * len(text)  # vtkVectorText: about 0.7 of the height a character
        r0 = r - width if align == "right" else r - width / 2 if align == "center" else r
        q = point(r0, u)
        # the text lies in its x-y plane: turn it into the picture's
        tr.Transform.Rotate = {2: [0, 0, 0], 1: [90, 0, 0], 0: [0, -90, 0]}[axis]
        tr.Transform.Translate = q
        d = Show(tr, view)
        solid(d, color)
        extent_lo[0], extent_hi[0] = min(extent_lo[0], r0), max(extent_hi[0], r0 + width)
        extent_lo[1], extent_hi[1] = min(extent_lo[1], u), max(extent_hi[1], u + height)

    def polyline(points, color, width=3, closed=False):
        pl = PolyLineSource(Points=[x for q in points for x in q], Closed=int(closed))
        d = Show(pl, view)
        solid(d, color)
        d.LineWidth = width
        for q in points:
            extent_lo[0], extent_hi[0] = min(extent_lo[0], q[right]), max(extent_hi[0], q[right])
            extent_lo[1], extent_hi[1] = min(extent_lo[1], q[up]), max(extent_hi[1], q[up])

    # the notch tip
    tip = entries.get("Fracture/Notch tip")
    if tip:
        tp = [float(x) for x in tip.split(",")]
        sp = Sphere(Center=point(tp[right], tp[up]), Radius=0.12 * mark, ThetaResolution=24)
        d = Show(sp, view)
        solid(d, [0, 0, 0])
        # beside the tip, across the notch's direction (Fracture/Tip direction)
        d = [float(x) for x in entries.get("Fracture/Tip direction", "0, 1, 0").split(",")]
        if abs(d[up]) >= abs(d[right]):
            label("notch tip", tp[right] - 0.4 * mark, tp[up] - 0.2 * mark, [0, 0, 0], align="right")
        else:
            label("notch tip", tp[right], tp[up] - 0.9 * mark, [0, 0, 0], align="right" if d[right] > 0 else "left")

    # supports and loads
    sets = node_sets(entries.get("Mesh/Node sets", ""))
    boundary = None
    not_drawn = []
    for kind, target, components, expression in load_items(entries):
        if target.isdigit():
            if boundary is None:
                msh = sorted(glob.glob(os.path.join(a.directory, "*.msh")))
                boundary = msh_boundary_boxes(msh[0]) if msh else {}
            box = boundary.get(int(target))
            name = f"boundary {target}"
        else:
            box = sets.get(target)
            name = target
        if box is None:
            not_drawn.append(f"{kind} on {name}")
            continue
        if all("xyz".index(c) == axis for c in components if c in "xyz"):
            continue  # along the line of sight (a z anchor seen along z)
        b_lo, b_hi = box
        r0, r1, u0, u1 = b_lo[right], b_hi[right], b_lo[up], b_hi[up]
        # the face the set lies on: outward normal in the picture
        flat_up = (u1 - u0) <= (r1 - r0)
        if flat_up:
            out_dir = -1 if abs(u0 - lo[up]) < abs(u1 - hi[up]) else 1
            base, along = (u0 if out_dir < 0 else u1), (r0, r1)
        else:
            out_dir = -1 if abs(r0 - lo[right]) < abs(r1 - hi[right]) else 1
            base, along = (r0 if out_dir < 0 else r1), (u0, u1)

        def pt(n, t):  # n along the outward normal from the face, t along it
            return point(base + out_dir * n, t) if not flat_up else point(t, base + out_dir * n)

        mid = 0.5 * (along[0] + along[1])
        color = BLUE if kind == "displacement" else RED
        polyline([pt(0, along[0]), pt(0, along[1])], color, width=6)
        if kind == "displacement":
            # a wedge under the support, its hatched ground
            polyline([pt(0, mid), pt(mark, mid - 0.6 * mark), pt(mark, mid + 0.6 * mark)], color, closed=True)
            polyline([pt(1.15 * mark, mid - 0.9 * mark), pt(1.15 * mark, mid + 0.9 * mark)], color)
            text = f"{name}: u_{components} = {expression}"
        else:
            # an arrow per in-plane component, in the direction of the load
            # at the end (onto the face when it pushes, off it when it pulls)
            centre = [0.5 * (b_lo[c] + b_hi[c]) for c in range(3)]
            sign = sign_of(expression, times[-1], centre)
            normal = up if flat_up else right
            for c in components:
                k = "xyz".index(c) if c in "xyz" else axis
                if k == axis:
                    continue
                if k == normal:
                    onto = sign * out_dir < 0  # pushes: the tip at the face
                    tail, head = (2 * mark, 0.05 * mark) if onto else (0.05 * mark, 2 * mark)
                    polyline([pt(tail, mid), pt(head, mid)], color)
                    back = head + (0.45 * mark if onto else -0.45 * mark)
                    polyline([pt(back, mid - 0.3 * mark), pt(head, mid), pt(back, mid + 0.3 * mark)], color)
                else:  # along the face, beside it
                    tail, head = mid - sign * mark, mid + sign * mark
                    polyline([pt(0.6 * mark, tail), pt(0.6 * mark, head)], color)
                    back = head - sign * 0.45 * mark
                    polyline([pt(0.3 * mark, back), pt(0.6 * mark, head), pt(0.9 * mark, back)], color)
            symbol = "v" if kind == "velocity" else "t"
            text = f"{name}: {symbol}_{components} = {expression}"
        if flat_up:
            label(text, mid, base + out_dir * (2.6 * mark if kind != "displacement" else 1.5 * mark)
                  - (0.45 * mark if out_dir < 0 else 0), color, align="center")
        else:
            label(text, base + out_dir * 2.2 * mark, mid, color, align="left" if out_dir > 0 else "right")

    caption = (f"crack surface at t = {times[-1] * 1e6:.1f} us ({n_facets} facets), seen along {a.view}, "
               f"over the body; supports blue, loads red")
    if not_drawn:
        caption += "; not drawn: " + ", ".join(not_drawn)
    t = Text(Text=caption)
    d = Show(t, view)
    d.WindowLocation = "Upper Left Corner"
    d.Color = [0, 0, 0]
    d.FontSize = 16

    # the camera fitted to the body and its marks, parallel projection; the
    # picture as high as they need, with room for the caption and the bar
    margin = 0.04 * size
    w = extent_hi[0] - extent_lo[0] + 2 * margin
    h = extent_hi[1] - extent_lo[1] + 2 * margin
    top, bottom = 50, 70  # pixels for the caption and the colour bar
    per_pixel = w / a.width
    height = int(round(h / per_pixel)) + top + bottom
    height += height % 2
    view.ViewSize = [a.width, height]
    # the marks' centre sits (top - bottom) / 2 pixels below the picture's
    centre = point(0.5 * (extent_lo[0] + extent_hi[0]),
                   0.5 * (extent_lo[1] + extent_hi[1]) + 0.5 * (top - bottom) * per_pixel,
                   0.5 * (lo[axis] + hi[axis]))
    # from the side where (right, up) of the picture are right-handed: +z,
    # -y, -x
    direction = [0., 0., 0.]
    direction[axis] = 1. if axis == 2 else -1.
    view.CameraFocalPoint = centre
    view.CameraPosition = [c + 10 * size * d for c, d in zip(centre, direction)]
    view.CameraViewUp = [1. if c == up else 0. for c in range(3)]
    view.CameraParallelProjection = 1
    view.CameraParallelScale = 0.5 * height * per_pixel
    tmp = out + ".part.png"
    SaveScreenshot(tmp, view, ImageResolution=[a.width, height], TransparentBackground=0)
    os.replace(tmp, out)
    print(f"wrote {out}")


if __name__ == "__main__":
    main()
