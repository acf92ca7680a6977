// The notched thin slab of the paper's Section 7.3 (spec examples.md §7.3),
// the classic crack-branching geometry. See doc/cookbooks/slab.md.
//
// Coordinates in metres, origin at a corner: x along the length
// (0 .. slab_length), y across (0 .. slab_height), z through the thickness
// (0 .. thickness). The notch is cut from the side x = 0 at mid-height
// y = slab_height / 2, notch_depth long and notch_width wide, through the
// thickness, with a flat tip face at x = notch_depth. Tension acts on the
// two long sides y = 0 and y = slab_height.
//
// Variables a caller may define BEFORE including this file (defaults here):
//   characteristic_length  cell size (m), uniform                 0.85e-3
//   slab_length            (m)                                    0.1
//   slab_height            (m)                                    0.04
//   thickness              (m)                                    4e-3
//   notch_depth            H (m)                                  0.05
//   notch_width            (m)                                    0.5e-3
//
// Gmsh 4.8.4, 1 thread, the defaults: see doc/cookbooks/slab.md for the
// node and cell counts (the paper: 32,964 nodes).
//
// Physical groups (disjoint):
//   Volume  1  slab      the whole slab (tetrahedra only)
//   Surface 1  bottom    the long side y = 0
//   Surface 2  top       the long side y = slab_height
//   Surface 3  notch     the notch's flanks and tip face
// The other faces have no physical group: deal.II gives them boundary id 0.

SetFactory("OpenCASCADE");

If (!Exists(characteristic_length)) characteristic_length = 0.85e-3; EndIf
If (!Exists(slab_length))           slab_length           = 0.1;     EndIf
If (!Exists(slab_height))           slab_height           = 0.04;    EndIf
If (!Exists(thickness))             thickness             = 4e-3;    EndIf
If (!Exists(notch_depth))           notch_depth           = 0.05;    EndIf
If (!Exists(notch_width))           notch_width           = 0.5e-3;  EndIf

h   = characteristic_length;
tol = 1e-5;   // bounding-box tolerance (m), far below every feature size

If (h <= 0 || thickness <= 0 || slab_length <= 0 || slab_height <= 0)
  Error("slab.geo: characteristic_length, thickness, slab_length and slab_height must be > 0");
EndIf
If (notch_depth <= 0 || notch_depth >= slab_length)
  Error("slab.geo: notch_depth = %g must lie in (0, slab_length = %g)", notch_depth, slab_length);
EndIf
If (notch_width <= 0 || notch_width >= slab_height / 2)
  Error("slab.geo: notch_width = %g must lie in (0, slab_height / 2)", notch_width);
EndIf

Box(1) = {0, 0, 0, slab_length, slab_height, thickness};
Box(2) = {-0.1 * slab_length, slab_height / 2 - notch_width / 2, -0.1 * thickness,
          0.1 * slab_length + notch_depth, notch_width, 1.2 * thickness};
BooleanDifference(3) = { Volume{1}; Delete; }{ Volume{2}; Delete; };

slab() = Volume{:};
If (#slab() != 1)
  Error("slab.geo: expected one volume, got %g", #slab());
EndIf

bottom() = Surface In BoundingBox{-tol, -tol, -tol, slab_length + tol, tol, thickness + tol};
top() = Surface In BoundingBox{-tol, slab_height - tol, -tol,
                               slab_length + tol, slab_height + tol, thickness + tol};
notch() = Surface In BoundingBox{-tol, slab_height / 2 - notch_width / 2 - tol, -tol,
                                 notch_depth + tol, slab_height / 2 + notch_width / 2 + tol,
                                 thickness + tol};
If (#bottom() != 1 || #top() != 1 || #notch() != 3)
  Error("slab.geo: expected 1 bottom, 1 top and 3 notch faces, got %g, %g, %g",
        #bottom(), #top(), #notch());
EndIf

Physical Volume("slab", 1) = {slab()};
Physical Surface("bottom", 1) = {bottom()};
Physical Surface("top", 2) = {top()};
Physical Surface("notch", 3) = {notch()};

Mesh.CharacteristicLengthMin = h;
Mesh.CharacteristicLengthMax = h;
Mesh.ElementOrder = 1;
