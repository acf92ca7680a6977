// A jittered structured tetrahedral mesh for tests and benchmarks that must
// not depend on deal.II: n^3 cubes, 6 tetrahedra each (Freudenthal split),
// nodes in lexicographic order, every cell positively oriented. About 1.2
// unique edges per cell, like an unstructured Gmsh mesh.
#ifndef clbc_model_structured_lattice_h
#define clbc_model_structured_lattice_h

#include <vector>

namespace clbc::model
{
  struct StructuredTetMesh
  {
    std::vector<double> X;     ///< 3 per node
    std::vector<int>    cells; ///< 4 per cell

    /// Unit cubes, each node moved by up to `jitter` per coordinate.
    StructuredTetMesh(int n, double jitter, unsigned int seed);
  };
} // namespace clbc::model

#endif
