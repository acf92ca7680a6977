// A 2 x 1 x 1 block with physical groups: boundary ids and a material id come
// from the file. Meshed once into block_physical.msh (ASCII msh 2):
//   gmsh -3 -format msh2 -clmax 0.35 -clmin 0.35 block_physical.geo -o block_physical.msh
// and split by Gmsh into 3 and 2 parts, one file each (Gmsh 4.8.4):
//   gmsh block_physical_v4.msh -0 -part 3 -part_split -format msh41 -o block_physical_part.msh
//   gmsh block_physical_v4.msh -0 -part 2 -part_split -format msh41 -o block_physical_half.msh
SetFactory("OpenCASCADE");
Box(1) = {0, 0, 0, 1, 1, 2};
Physical Surface(11) = {5};  // z = 0
Physical Surface(12) = {6};  // z = 2
Physical Surface(13) = {1, 2, 3, 4};  // lateral
Physical Volume(7) = {1};
