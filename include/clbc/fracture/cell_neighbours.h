// The face neighbours of the lattice's cells, for the crack front: which
// cell lies across each face (a local cell, a ghost cell of another rank, or
// the domain boundary), and the exchange of one flag per cell with the ranks
// that see it as a ghost.
#ifndef clbc_fracture_cell_neighbours_h
#define clbc_fracture_cell_neighbours_h

#include <clbc/lattice/lattice.h>

#include <deal.II/lac/la_parallel_vector.h>

#include <cstdint>
#include <vector>

namespace clbc::fracture
{
  class CellNeighbours
  {
  public:
    static constexpr int boundary = -1;

    explicit CellNeighbours(const lattice::Lattice &lattice);

    /// Across the face of flat cell c opposite its vertex v (the slot in the
    /// lattice's cell_nodes, which are sorted): a local flat cell (>= 0),
    /// `boundary`, or a ghost cell, coded as -2 - g with g its slot in
    /// ghost_flags().
    int
    across(const unsigned int c, const unsigned int v) const
    {
      return neighbour[4 * c + v];
    }

    /// Sends flag[c] of every local cell to the ranks that hold it as a
    /// ghost, and receives theirs; collective.
    void
    exchange(const std::vector<std::uint8_t> &flag);

    /// The flags of the ghost cells from the last exchange, by slot.
    std::uint8_t
    ghost_flag(const unsigned int g) const
    {
      return values.local_element(n_owned + g) != 0.f;
    }

  private:
    std::vector<int>                                  neighbour;
    std::vector<unsigned int>                         owned_element; // per cell
    unsigned int                                      n_owned = 0;
    dealii::LinearAlgebra::distributed::Vector<float> values;
  };
} // namespace clbc::fracture

#endif
