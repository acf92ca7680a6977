#include <clbc/model/cell_kernel.h>
#include <clbc/model/force_loop.h>

#include <algorithm>
#include <stdexcept>
#include <unordered_map>

namespace clbc::model
{
  TetLattice
  TetLattice::build(const unsigned int         n_nodes,
                    const std::vector<double> &X,
                    const std::vector<int>    &cell_nodes,
                    const std::vector<double> &a,
                    const std::vector<double> &b)
  {
    const unsigned int n_cells = cell_nodes.size() / 4;
    if (X.size() != 3 * n_nodes || a.size() != n_cells || b.size() != n_cells)
      throw std::invalid_argument(
        "TetLattice::build: inconsistent array sizes");
    TetLattice L;
    L.n_nodes    = n_nodes;
    L.X          = X;
    L.cell_nodes = cell_nodes;
    L.cell_a     = a;
    L.cell_b     = b;
    L.cell_edges.resize(6 * n_cells);
    L.cell_flip.assign(n_cells, 0);
    L.cell_c0.resize(12 * n_cells);

    const CellTopology                    &tet = CellTopology::tetrahedron();
    std::unordered_map<std::uint64_t, int> edge_id;
    edge_id.reserve(2 * n_cells);
    for (unsigned int c = 0; c < n_cells; ++c)
      {
        double Xc[12], inv_l0[6];
        for (int v = 0; v < 4; ++v)
          for (int k = 0; k < 3; ++k)
            Xc[3 * v + k] = X[3 * cell_nodes[4 * c + v] + k];
        compute_reference_geometry(tet, Xc, inv_l0, &L.cell_c0[12 * c]);
        for (int e = 0; e < 6; ++e)
          {
            int n0 = cell_nodes[4 * c + tet.edges()[e].first];
            int n1 = cell_nodes[4 * c + tet.edges()[e].second];
            if (n0 > n1)
              {
                std::swap(n0, n1);
                L.cell_flip[c] |= 1u << e;
              }
            const std::uint64_t key =
              (std::uint64_t(n0) << 32) | std::uint32_t(n1);
            auto [it, inserted] = edge_id.emplace(key, L.edge_inv_l0.size());
            if (inserted)
              {
                L.edge_nodes.push_back(n0);
                L.edge_nodes.push_back(n1);
                L.edge_inv_l0.push_back(inv_l0[e]);
                L.edge_a.push_back(0.);
              }
            L.edge_a[it->second] += a[c];
            L.cell_edges[6 * c + e] = it->second;
          }
      }
    return L;
  }
} // namespace clbc::model
