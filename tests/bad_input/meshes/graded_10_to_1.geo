// A 2 x 1 x 1 block graded 10:1 for the degenerate-cell check: edge length
// 0.04 within 0.08 of the corner (0, 0, 1) (OpenCASCADE point 1), growing to
// 0.4 at 0.5 from it and beyond. The smallest cells have less than 1e-3 of the
// mean cell volume (a check by volume refuses them), yet every cell is well
// shaped (shape quality >= 0.26). Meshed once with Gmsh 4.8.4 into
// graded_10_to_1.msh (ASCII msh 4.1):
//   gmsh -3 graded_10_to_1.geo -format msh41 -o graded_10_to_1.msh
SetFactory("OpenCASCADE");
Box(1) = {0, 0, 0, 2, 1, 1};
Field[1] = Distance;
Field[1].PointsList = {1};
Field[2] = Threshold;
Field[2].InField = 1;
Field[2].SizeMin = 0.04;
Field[2].SizeMax = 0.4;
Field[2].DistMin = 0.08;
Field[2].DistMax = 0.5;
Background Field = 2;
Mesh.MeshSizeExtendFromBoundary = 0;
Mesh.MeshSizeFromPoints = 0;
Mesh.MeshSizeFromCurvature = 0;
