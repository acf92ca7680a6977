// Half of a centre-cracked plate in tension (issue 16, the size-effect check:
// doc/validation/size_effect.md, parameters/size_effect_plate.prm).
//
// The full plate is 2b wide (x), 2H high (y) and T thick (z), with a
// central crack of length 2a along the line y = H. Only the half x >= 0 is
// meshed: the plane x = 0 through the crack's centre is a symmetry plane
// (hold u_x = 0 there). The crack is a slot of width w from x = 0 to the tip
// x = a, filled with a volume of its own (physical volume 2) that the .prm
// gives a material some 1e5 times softer than the plate: the specimen stays
// a full box (as the static problems' bounding-box checks need) while the
// slot carries nothing. The slot ends in a flat face x = a.
//
// Coordinates in metres: x in [0, b], y in [0, 2H], z in [0, T]; the crack
// tip line is x = a, y = H.
//
// Variables a caller may define (Mesh/Geometry parameters), SI units:
//   crack_half_length  a (m); 0: no slot (the uncracked plate)    10e-3
//   plate_half_width   b (m), > a + fine_ahead                    20e-3
//   plate_half_height  H (m)                                      40e-3
//   thickness          T (m)                                      0.5e-3
//   slot_width         w (m), the slot's width along y            0.1e-3
//   fine_behind        the process-zone volume starts this far behind the
//                      tip (m)                                    0.5e-3
//   fine_ahead         ... and ends this far ahead of it (m)      6e-3
//   fine_halfheight    ... and spans y = H +- this (m)            0.5e-3
//   coarse_size        cell size far from it (m); keep it within
//                      about 1.2 T: flat cells make the lattice too
//                      stiff (0.6 mm cells in a 0.3 mm plate: E* =
//                      1.15 E; in a 0.5 mm plate: 0.985 E)           0.6e-3
//   grading_distance   the size grows from h to coarse_size over this
//                      distance outside the process-zone box (m)   1.5e-3
// The cell size in the process-zone volume (and 2 h round it) is
// Mesh/Characteristic length h, uniform. This file sets
// Mesh.CharacteristicLengthMin/Max itself after the caller's values (as
// parameters/beam.geo does), so the size field below decides.
//
// Boundary ids: use Mesh/Boundary ids = bounding box (0 x = 0, the symmetry
// plane; 1 x = b, free edge; 2 y = 0 and 3 y = 2H, the loaded ends; 4 z = 0
// and 5 z = T, the faces; the slot is filled, so it has no boundary).
//
// Physical volumes (material ids):
//   1  process_zone  the box x in [a - fine_behind, a + fine_ahead],
//                    y in H +- fine_halfheight, minus the slot: the only
//                    cells that may crack (fracture energy mode)
//   2  slot          the crack
//   3  far_field     the rest (elastic in practice: a strong law)
//
// Gmsh 4.8.4, 1 thread, defaults, h = 0.09 mm: 73,925 tetrahedra, 2 s;
// h = 0.07 mm: 108,340.
SetFactory("OpenCASCADE");

If (!Exists(characteristic_length)) characteristic_length = 0.09e-3; EndIf
If (!Exists(crack_half_length)) crack_half_length = 10e-3; EndIf
If (!Exists(plate_half_width))  plate_half_width  = 20e-3; EndIf
If (!Exists(plate_half_height)) plate_half_height = 40e-3; EndIf
If (!Exists(thickness))         thickness         = 0.5e-3; EndIf
If (!Exists(slot_width))        slot_width        = 0.1e-3; EndIf
If (!Exists(fine_behind))       fine_behind       = 0.5e-3; EndIf
If (!Exists(fine_ahead))        fine_ahead        = 6e-3; EndIf
If (!Exists(fine_halfheight))   fine_halfheight   = 0.5e-3; EndIf
If (!Exists(coarse_size))       coarse_size       = 0.6e-3; EndIf
If (!Exists(grading_distance))  grading_distance  = 1.5e-3; EndIf

h = characteristic_length;
a = crack_half_length;
b = plate_half_width;
H = plate_half_height;
T = thickness;
w = slot_width;
x0 = a - fine_behind;
If (x0 < 0) x0 = 0; EndIf
x1 = a + fine_ahead;

If (h <= 0 || T <= 0 || w <= 0 || coarse_size < h || grading_distance <= 0)
  Error("cracked_plate.geo: need characteristic_length, thickness, slot_width, grading_distance > 0 and coarse_size >= characteristic_length");
EndIf
If (a < 0 || x1 >= b)
  Error("cracked_plate.geo: need 0 <= crack_half_length and crack_half_length + fine_ahead < plate_half_width (got a = %g, b = %g)", a, b);
EndIf
If (fine_halfheight <= w / 2 || fine_halfheight >= H)
  Error("cracked_plate.geo: need slot_width / 2 < fine_halfheight < plate_half_height");
EndIf

Box(1) = {0, 0, 0, b, 2 * H, T};
Box(3) = {x0, H - fine_halfheight, 0, x1 - x0, 2 * fine_halfheight, T};
If (a > 0)
  Box(2) = {0, H - w / 2, 0, a, w, T};
  BooleanFragments{ Volume{1}; Delete; }{ Volume{2, 3}; Delete; }
Else
  BooleanFragments{ Volume{1}; Delete; }{ Volume{3}; Delete; }
EndIf

tol = 0.1 * w;   // OpenCASCADE's bounding boxes are a little larger than the shapes
slot() = {};
If (a > 0)
  slot() = Volume In BoundingBox{-tol, H - w / 2 - tol, -tol, a + tol, H + w / 2 + tol, T + tol};
EndIf
fine() = Volume In BoundingBox{x0 - tol, H - fine_halfheight - tol, -tol,
                               x1 + tol, H + fine_halfheight + tol, T + tol};
fine() -= {slot()};
far() = Volume{:};
far() -= {slot()};
far() -= {fine()};
If (#fine() != 1 || #far() != 1 || (a > 0 && #slot() != 1 + (x0 > 0)))
  Error("cracked_plate.geo: expected 1 process-zone, 1 far-field and %g slot volume(s), got %g, %g, %g",
        (a > 0) * (1 + (x0 > 0)), #fine(), #far(), #slot());
EndIf
Physical Volume("process_zone", 1) = {fine()};
If (a > 0)
  Physical Volume("slot", 2) = {slot()};
EndIf
Physical Volume("far_field", 3) = {far()};

// h in the process-zone box and 2 h round it, growing linearly to
// coarse_size over grading_distance.
Field[1] = Box;
Field[1].VIn = h;
Field[1].VOut = coarse_size;
Field[1].XMin = x0 - 2 * h;
Field[1].XMax = x1 + 2 * h;
Field[1].YMin = H - fine_halfheight - 2 * h;
Field[1].YMax = H + fine_halfheight + 2 * h;
Field[1].ZMin = -1;
Field[1].ZMax = 1;
Field[1].Thickness = grading_distance;
Background Field = 1;
Mesh.CharacteristicLengthMin = h;
Mesh.CharacteristicLengthMax = coarse_size;
Mesh.CharacteristicLengthExtendFromBoundary = 0;
Mesh.CharacteristicLengthFromPoints = 0;
Mesh.CharacteristicLengthFromCurvature = 0;
