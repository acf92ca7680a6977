// Bonds and bond angles of an N-particle unit cell: every pair of particles is
// bonded, and every pair of bonds sharing a particle forms an angle. Derived
// from N alone, so tetrahedra (N = 4), pyramids (5), wedges (6) and hexahedra
// (8) share one code path.
#ifndef clbc_model_cell_topology_h
#define clbc_model_cell_topology_h

#include <array>
#include <vector>

namespace clbc::model
{
  struct CellTopology
  {
    /// A geometric bond between particles first < second.
    struct Edge
    {
      int first;
      int second;
    };

    /// The angle at particle `vertex` between bonds `edge[0]` (to particle
    /// `other[0]`) and `edge[1]` (to `other[1]`), other[0] < other[1].
    struct Angle
    {
      int                vertex;
      std::array<int, 2> other;
      std::array<int, 2> edge;
    };

    explicit CellTopology(int n_particles);

    int
    n_particles() const
    {
      return n;
    }

    /// N (N - 1) / 2 geometric edges; the paper's N (N - 1) directed bonds.
    const std::vector<Edge> &
    edges() const
    {
      return edges_;
    }

    /// N (N - 1)(N - 2) / 2 angles, each counted once (the paper's double sum
    /// over conjugate directed bonds with its factor 1/2).
    const std::vector<Angle> &
    angles() const
    {
      return angles_;
    }

    /// The edge joining particles i != j.
    int
    edge_index(int i, int j) const;

    /// The topology of a tetrahedron, built once.
    static const CellTopology &
    tetrahedron();

  private:
    int                n;
    std::vector<Edge>  edges_;
    std::vector<Angle> angles_;
    std::vector<int>   edge_of_pair;
  };
} // namespace clbc::model

#endif
