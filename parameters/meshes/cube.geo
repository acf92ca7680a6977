// Unit cube for the calibration check (paper Section 6). Boundary ids are
// taken from the bounding box (Mesh/Boundary ids = bounding box); the
// characteristic length comes from Mesh/Characteristic length.
SetFactory("OpenCASCADE");
Box(1) = {0, 0, 0, 1, 1, 1};
