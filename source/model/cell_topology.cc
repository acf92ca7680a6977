#include <clbc/model/cell_topology.h>

#include <stdexcept>
#include <string>

namespace clbc::model
{
  CellTopology::CellTopology(const int n_particles)
    : n(n_particles)
    , edge_of_pair(n_particles * n_particles, -1)
  {
    if (n < 3)
      throw std::invalid_argument(
        "a unit cell needs at least 3 particles, got " + std::to_string(n));
    for (int i = 0; i < n; ++i)
      for (int j = i + 1; j < n; ++j)
        {
          edge_of_pair[i * n + j] = edge_of_pair[j * n + i] = edges_.size();
          edges_.push_back({i, j});
        }
    for (int i = 0; i < n; ++i)
      for (int j = 0; j < n; ++j)
        for (int k = j + 1; k < n; ++k)
          if (j != i && k != i)
            angles_.push_back(
              {i, {j, k}, {edge_index(i, j), edge_index(i, k)}});
  }

  int
  CellTopology::edge_index(const int i, const int j) const
  {
    return edge_of_pair[i * n + j];
  }

  const CellTopology &
  CellTopology::tetrahedron()
  {
    static const CellTopology tet(4);
    return tet;
  }
} // namespace clbc::model
