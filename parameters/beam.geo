// John & Shah (1990) notched concrete beam under impact, the paper's
// Section 7.1 (spec examples.md §7.1). See doc/cookbooks/beam.md.
//
// Coordinates in metres, origin at the beam's bottom corner: x along the
// length (0 .. 0.2286), y up (0 .. 0.0762), z through the thickness
// (0 .. 0.0254). Three-point bending over a span of 0.2032 m: supports at
// x = 0.0127 and 0.2159 on the bottom face, load at mid-span x = 0.1143 on
// the top face. The notch is cut from the bottom face, 0.01905 m deep and
// notch_width wide, centred at x = 0.1143 - gamma * 0.1016 (gamma = 0.5:
// x = 0.0635, so the notch tip is the face y = 0.01905, x = 0.0635 +- w/2, or
// with notch_round_tip the half cylinder that ends at y = 0.01905).
//
// Variables a caller may define BEFORE including this file (defaults here):
//   characteristic_length  fine cell size on the crack path and around the
//                          notch, supports and load patch (m)          2e-3
//   coarse_factor          coarse size / fine size, far from them        4
//   gamma                  notch offset from mid-span / half span      0.5
//   notch_width            (m)                                       0.5e-3
//   load_patch_width       top-face strip centred at x = 0.1143 (m)    5e-3
//   support_width          bottom-face strips centred at the supports  2e-3
//   fine_band_halfwidth    cells are fine within this distance of the
//                          crack path / notch (m)                     10e-3
//   grading_distance       distance over which they grow to coarse (m) 20e-3
//   notch_tip_size         cell size at the notch tip face (m)        h
//                          (the mesh size; the start time depends on
//                          it, doc/validation/beam.md)
//   notch_round_tip        1: the notch ends in a half cylinder of
//                          radius notch_width/2 (tip still at notch
//                          depth), 0: a flat tip face                  0
//   refine_midspan         1: also fine within fine_band_halfwidth of the
//                          mid-span plane x = 0.1143 (a crack from the
//                          bottom at mid-span, gamma >= 0.77) 1 if gamma >= 0.7
//   crack_band_volume      1: the fine band round the crack path (the
//                          points within fine_band_halfwidth of the
//                          segment notch tip - load point, through the
//                          thickness) is a volume of its own, physical
//                          volume 2, so that a .prm can give it a
//                          material of its own (Material/Per material id;
//                          parameters/beam_case_III_objective.prm)       0
// e.g. a wrapper:
//   characteristic_length = 0.002; Include "/abs/path/parameters/beam.geo";
// This file sets Mesh.CharacteristicLengthMin/Max itself (from the fields'
// range) after the caller's settings: a caller that sets them AFTER opening
// the file (Min = Max = h) would get a uniform mesh instead.
//
// Gmsh 4.8.4, 1 thread, coarse_factor 4, notch_width 0.5e-3 (the .prm files'
// choice; doc/cookbooks/beam.md has the table):
//   characteristic_length 2.5e-3:   4,962 nodes,  22,246 tets,  0.5 s
//   characteristic_length 1.15e-3: 39,555 nodes, 207,961 tets,  6 s  (paper: 37,462 / 210,653)
// notch_tip_size = notch_width instead (the default before 2026-12-14) puts
// cells of the notch width at the tip: they start the crack sooner and bound
// the explicit stable time step below the paper's 0.05 us.
//
// The strips (support and load patch) span the whole thickness and split the
// bottom and top faces, so mesh nodes lie on their edges and a node-set box
// x in [a, b], y = 0 (or 0.0762), any z, selects exactly a strip's nodes.
//
// Physical groups (disjoint: deal.II accepts one tag per entity):
//   Volume  1  concrete         the whole beam (tetrahedra only), or with
//                               crack_band_volume = 1 the beam outside it
//   Volume  2  crack_band       only with crack_band_volume = 1
//   Surface 1  bottom           bottom face y = 0 without the support strips
//   Surface 2  top              top face y = 0.0762 without the load patch
//   Surface 3  left_support     strip x = 0.0127 +- support_width/2, y = 0
//   Surface 4  right_support    strip x = 0.2159 +- support_width/2, y = 0
//   Surface 5  load_patch       strip x = 0.1143 +- load_patch_width/2, y = 0.0762
//   Surface 6  notch            the notch's two flanks and its tip face
// The end faces (x = 0, x = L) and the front/back faces (z = 0, z = T) have
// no physical group: deal.II gives them boundary id 0.

SetFactory("OpenCASCADE");

If (!Exists(characteristic_length)) characteristic_length = 2e-3; EndIf
If (!Exists(coarse_factor))         coarse_factor         = 4;    EndIf
If (!Exists(gamma))                 gamma                 = 0.5;  EndIf
If (!Exists(notch_width))           notch_width           = 0.5e-3; EndIf
If (!Exists(load_patch_width))      load_patch_width      = 5e-3; EndIf
If (!Exists(support_width))         support_width         = 2e-3; EndIf
If (!Exists(fine_band_halfwidth))   fine_band_halfwidth   = 10e-3; EndIf
If (!Exists(grading_distance))      grading_distance      = 20e-3; EndIf
If (!Exists(notch_round_tip))       notch_round_tip       = 0;    EndIf
If (!Exists(notch_tip_size))         notch_tip_size        = characteristic_length; EndIf
If (!Exists(crack_band_volume))     crack_band_volume     = 0;    EndIf
If (!Exists(refine_midspan))
  refine_midspan = (gamma >= 0.7) ? 1 : 0;
EndIf

// The specimen (John & Shah 1990), not meant to be changed.
beam_length  = 0.2286;
beam_height  = 0.0762;
beam_thickness = 0.0254;
x_mid        = 0.1143;    // mid-span, the load point
half_span    = 0.1016;
notch_depth  = 0.01905;   // a quarter of the height
x_left_support  = x_mid - half_span;   // 0.0127
x_right_support = x_mid + half_span;   // 0.2159
x_notch = x_mid - gamma * half_span;   // notch centre line

h      = characteristic_length;
h_far  = coarse_factor * h;
tol    = 1e-5;   // bounding-box tolerance (m), far below every feature size

If (h <= 0 || coarse_factor < 1)
  Error("beam.geo: need characteristic_length > 0 and coarse_factor >= 1 (got %g, %g)",
        h, coarse_factor);
EndIf
If (notch_width <= 0 || support_width <= 0 || load_patch_width <= 0 || notch_tip_size <= 0)
  Error("beam.geo: notch_width, support_width, load_patch_width and notch_tip_size must be > 0");
EndIf
If (crack_band_volume != 0 && crack_band_volume != 1)
  Error("beam.geo: crack_band_volume must be 0 or 1, got %g", crack_band_volume);
EndIf
If (notch_round_tip != 0 && notch_round_tip != 1)
  Error("beam.geo: notch_round_tip must be 0 (flat tip) or 1 (round tip), got %g",
        notch_round_tip);
EndIf
If (x_notch - notch_width / 2 <= x_left_support + support_width / 2 ||
    x_notch + notch_width / 2 >= x_right_support - support_width / 2)
  Error("beam.geo: gamma = %g puts the notch (x = %g) on or outside a support",
        gamma, x_notch);
EndIf

// The beam minus the notch. The notch box overhangs the bottom and the
// front/back faces so that the cut leaves no sliver faces.
Box(1) = {0, 0, 0, beam_length, beam_height, beam_thickness};
If (notch_round_tip)
  Box(2) = {x_notch - notch_width / 2, -0.1 * beam_height, -0.1 * beam_thickness,
            notch_width, notch_depth - notch_width / 2 + 0.1 * beam_height, 1.2 * beam_thickness};
  Cylinder(4) = {x_notch, notch_depth - notch_width / 2, -0.1 * beam_thickness,
                 0, 0, 1.2 * beam_thickness, notch_width / 2};
  BooleanUnion(5) = { Volume{2}; Delete; }{ Volume{4}; Delete; };
  BooleanDifference(3) = { Volume{1}; Delete; }{ Volume{5}; Delete; };
Else
  Box(2) = {x_notch - notch_width / 2, -0.1 * beam_height, -0.1 * beam_thickness,
            notch_width, notch_depth + 0.1 * beam_height, 1.2 * beam_thickness};
  BooleanDifference(3) = { Volume{1}; Delete; }{ Volume{2}; Delete; };
EndIf

// The strips: segments along x swept through the thickness (exact
// coordinates, no rotation round-off). Fragmenting the beam with them splits
// its bottom and top faces along the strips' edges.
strip_x0() = {x_left_support - support_width / 2, x_right_support - support_width / 2,
              x_mid - load_patch_width / 2};
strip_x1() = {x_left_support + support_width / 2, x_right_support + support_width / 2,
              x_mid + load_patch_width / 2};
strip_y() = {0, 0, beam_height};
For k In {0 : 2}
  strip_p = newp;
  Point(strip_p) = {strip_x0(k), strip_y(k), 0};
  Point(strip_p + 1) = {strip_x1(k), strip_y(k), 0};
  strip_l = newl;
  Line(strip_l) = {strip_p, strip_p + 1};
  swept() = Extrude {0, 0, beam_thickness} { Curve{strip_l}; };
  strips(k) = swept(1);
EndFor
// The crack band: a stadium round the segment A = notch tip (x_notch,
// notch_depth), B = load point (x_mid, beam_height) of half-width
// fine_band_halfwidth (a box along AB and a cylinder at each end), through
// the thickness, cut to the beam. Its boundary is where the size field
// below starts to grade, so its cells are all of size h.
If (crack_band_volume)
  band_w = fine_band_halfwidth;
  band_dx = x_mid - x_notch;
  band_dy = beam_height - notch_depth;
  band_l = Sqrt(band_dx * band_dx + band_dy * band_dy);
  Box(20) = {x_notch, notch_depth - band_w, -0.1 * beam_thickness,
             band_l, 2 * band_w, 1.2 * beam_thickness};
  Rotate {{0, 0, 1}, {x_notch, notch_depth, 0}, Atan2(band_dy, band_dx)} { Volume{20}; }
  Cylinder(21) = {x_notch, notch_depth, -0.1 * beam_thickness, 0, 0, 1.2 * beam_thickness, band_w};
  Cylinder(22) = {x_mid, beam_height, -0.1 * beam_thickness, 0, 0, 1.2 * beam_thickness, band_w};
  BooleanUnion(23) = { Volume{20}; Delete; }{ Volume{21, 22}; Delete; };
  BooleanIntersection(24) = { Volume{3}; }{ Volume{23}; Delete; };
  BooleanFragments{ Volume{3}; Delete; }{ Volume{24}; Surface{strips()}; Delete; }
Else
  BooleanFragments{ Volume{3}; Delete; }{ Surface{strips()}; Delete; }
EndIf

// The band runs from the notch tip to the top face: with the notch it
// parts the rest of the beam into a left and a right volume.
concrete() = Volume{:};
If (#concrete() != 1 + 2 * crack_band_volume)
  Error("beam.geo: expected %g volume(s) after the fragments, got %g",
        1 + 2 * crack_band_volume, #concrete());
EndIf
If (crack_band_volume)
  // the band is the volume whose bounding box lies within AB's +- band_w
  crack_band() = Volume In BoundingBox{
    x_notch - band_w - tol, notch_depth - band_w - tol, -tol,
    x_mid + band_w + tol, beam_height + tol, beam_thickness + tol};
  If (#crack_band() != 1)
    Error("beam.geo: the crack band volume was not found (%g volumes)", #crack_band());
  EndIf
  concrete() -= {crack_band()};
EndIf

left_support() = Surface In BoundingBox{
  x_left_support - support_width / 2 - tol, -tol, -tol,
  x_left_support + support_width / 2 + tol, tol, beam_thickness + tol};
right_support() = Surface In BoundingBox{
  x_right_support - support_width / 2 - tol, -tol, -tol,
  x_right_support + support_width / 2 + tol, tol, beam_thickness + tol};
load_patch() = Surface In BoundingBox{
  x_mid - load_patch_width / 2 - tol, beam_height - tol, -tol,
  x_mid + load_patch_width / 2 + tol, beam_height + tol, beam_thickness + tol};
bottom() = Surface In BoundingBox{
  -tol, -tol, -tol, beam_length + tol, tol, beam_thickness + tol};
bottom() -= {left_support(), right_support()};
top() = Surface In BoundingBox{
  -tol, beam_height - tol, -tol, beam_length + tol, beam_height + tol, beam_thickness + tol};
top() -= {load_patch()};
notch() = Surface In BoundingBox{
  x_notch - notch_width / 2 - tol, -tol, -tol,
  x_notch + notch_width / 2 + tol, notch_depth + tol, beam_thickness + tol};
notch_tip() = Surface In BoundingBox{
  x_notch - notch_width / 2 - tol, notch_depth - notch_round_tip * notch_width / 2 - tol, -tol,
  x_notch + notch_width / 2 + tol, notch_depth + tol, beam_thickness + tol};

// The band's cylinder round the notch tip cuts each flank in two.
If (#left_support() != 1 || #right_support() != 1 || #load_patch() != 1 ||
    #notch() != 3 + 2 * crack_band_volume ||
    #notch_tip() != 1)
  Error("beam.geo: strips or notch not found (%g %g %g %g %g surfaces)",
        #left_support(), #right_support(), #load_patch(), #notch(), #notch_tip());
EndIf

Physical Volume("concrete", 1) = {concrete()};
If (crack_band_volume)
  Physical Volume("crack_band", 2) = {crack_band()};
EndIf
Physical Surface("bottom", 1) = {bottom()};
Physical Surface("top", 2) = {top()};
Physical Surface("left_support", 3) = {left_support()};
Physical Surface("right_support", 4) = {right_support()};
Physical Surface("load_patch", 5) = {load_patch()};
Physical Surface("notch", 6) = {notch()};

// ---------------------------------------------------------------------------
// Cell sizes: h within fine_band_halfwidth of the crack path (the segment
// from the notch tip to the load point) and of the notch, h at the support
// strips and the load patch, growing linearly to coarse_factor * h over
// grading_distance. Sizes come from these fields only.

// Distance in the x-y plane to the segment A = notch tip, B = load point: the
// band is a slab through the whole thickness (a Distance field to a curve
// would be a tube; this is exact and needs no helper entity in the model).
ax = x_notch;  ay = notch_depth;
dx = x_mid - ax;  dy = beam_height - ay;
l2 = dx * dx + dy * dy;
Field[1] = MathEval;
Field[1].F = Sprintf(
  "Sqrt((x - %.12g - %.12g * Max(0, Min(1, ((x - %.12g) * %.12g + (y - %.12g) * %.12g) / %.12g)))^2 + (y - %.12g - %.12g * Max(0, Min(1, ((x - %.12g) * %.12g + (y - %.12g) * %.12g) / %.12g)))^2)",
  ax, dx, ax, dx, ay, dy, l2, ay, dy, ax, dx, ay, dy, l2);

// Distance to the notch's faces.
Field[2] = Distance;
Field[2].SurfacesList = {notch()};
Field[2].NumPointsPerCurve = 40;

// Distance to the support strips and the load patch.
Field[3] = Distance;
Field[3].SurfacesList = {left_support(), right_support(), load_patch()};
Field[3].NumPointsPerCurve = 40;

Field[4] = Threshold;
Field[4].InField = 1;
Field[4].SizeMin = h;
Field[4].SizeMax = h_far;
Field[4].DistMin = fine_band_halfwidth;
Field[4].DistMax = fine_band_halfwidth + grading_distance;

Field[5] = Threshold;
Field[5].InField = 2;
Field[5].SizeMin = h;
Field[5].SizeMax = h_far;
Field[5].DistMin = fine_band_halfwidth;
Field[5].DistMax = fine_band_halfwidth + grading_distance;

Field[6] = Threshold;
Field[6].InField = 3;
Field[6].SizeMin = h;
Field[6].SizeMax = h_far;
Field[6].DistMin = 0;
Field[6].DistMax = grading_distance;

// notch_tip_size (default h) at the tip face, growing to h over 2 h. The
// face is only notch_width wide, so its cells have one edge of about that
// length whatever the size and the others up to about 2 h: often the
// worst cells of the mesh, still no slivers (min quality 0.19 at h = 2.5 mm,
// 0.21 at 1.15 mm with the 0.5 mm notch).
Field[7] = Distance;
Field[7].SurfacesList = {notch_tip()};
Field[7].NumPointsPerCurve = 40;

Field[8] = Threshold;
Field[8].InField = 7;
Field[8].SizeMin = notch_tip_size;
Field[8].SizeMax = h;
Field[8].DistMin = 0;
Field[8].DistMax = 2 * h;
Field[8].StopAtDistMax = 1;

// Optionally the mid-span plane: at gamma = 0.77 John & Shah's crack starts
// at mid-span rather than at the notch.
Field[10] = MathEval;
Field[10].F = Sprintf("Fabs(x - %.12g)", x_mid);
Field[11] = Threshold;
Field[11].InField = 10;
Field[11].SizeMin = h;
Field[11].SizeMax = h_far;
Field[11].DistMin = fine_band_halfwidth;
Field[11].DistMax = fine_band_halfwidth + grading_distance;

Field[9] = Min;
If (refine_midspan)
  Field[9].FieldsList = {4, 5, 6, 8, 11};
Else
  Field[9].FieldsList = {4, 5, 6, 8};
EndIf
Background Field = 9;

// These override whatever the caller set before including this file (clbc
// may set Min = Max = characteristic_length, which would defeat the grading).
Mesh.CharacteristicLengthFromPoints = 0;
Mesh.CharacteristicLengthFromCurvature = 0;
Mesh.CharacteristicLengthExtendFromBoundary = 0;
Mesh.CharacteristicLengthMin = (notch_tip_size < h) ? notch_tip_size : h;
Mesh.CharacteristicLengthMax = h_far;

// Linear tetrahedra, Delaunay, optimised.
Mesh.ElementOrder = 1;
Mesh.Algorithm = 6;        // Frontal-Delaunay for the surfaces
Mesh.Algorithm3D = 1;      // Delaunay
Mesh.Optimize = 1;
Mesh.OptimizeThreshold = 0.5;   // optimise every cell below 0.5 (default 0.3)
