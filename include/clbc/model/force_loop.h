// The hot path: internal forces of a tetrahedral lattice on flat arrays.
//
// Layout (decided here for the static solver and the explicit integrator that
// follows): a bond's reference length is the same in every cell that holds it
// and a cell's calibration only scales its two-body term, so the two-body force
// and the radial factors G, G' are computed once per unique edge (a tet mesh has
// about 1.2 edges per cell against 6 cell-edges), with the edge's two-body
// coefficient the sum of its cells' a. Only the 12 angle terms are per cell; they
// read the edge results. This requires one cut-off r0 for all cells sharing an
// edge (TetLattice::build checks nothing about r0: it has a single potential).
//
// Nothing here allocates per step or knows about deal.II: callers pass raw
// arrays of current positions and receive raw arrays of forces.
#ifndef clbc_model_force_loop_h
#define clbc_model_force_loop_h

#include <clbc/model/potential.h>

#include <cmath>
#include <cstdint>
#include <vector>

namespace clbc::model
{
  /// Per-cell and per-edge constants of a tetrahedral lattice in local node
  /// numbering 0..n_nodes-1.
  struct TetLattice
  {
    unsigned int n_nodes = 0;
    std::vector<double> X;  ///< reference positions, 3 per node

    std::vector<int>    edge_nodes;   ///< 2 per edge, first < second
    std::vector<double> edge_inv_l0;  ///< 1 / reference length
    std::vector<double> edge_a;       ///< sum of the holding cells' a

    std::vector<int>          cell_nodes;  ///< 4 per cell
    std::vector<int>          cell_edges;  ///< 6 per cell, local edges (0,1)(0,2)(0,3)(1,2)(1,3)(2,3)
    std::vector<std::uint8_t> cell_flip;   ///< bit e: edge e is stored from its higher local vertex
    std::vector<double>       cell_a;      ///< two-body constant (J)
    std::vector<double>       cell_b;      ///< three-body constant (J)
    std::vector<double>       cell_c0;     ///< 12 per cell: reference cosines, CellTopology order

    unsigned int
    n_cells() const
    {
      return cell_b.size();
    }
    unsigned int
    n_edges() const
    {
      return edge_inv_l0.size();
    }

    /// Builds the arrays from reference positions and cell connectivity
    /// (4 local node indices per cell) and per-cell constants a, b.
    static TetLattice
    build(unsigned int               n_nodes,
          const std::vector<double> &X,
          const std::vector<int>    &cell_nodes,
          const std::vector<double> &a,
          const std::vector<double> &b);
  };

  /// Per-edge scratch of one force evaluation: sized once, reused every step.
  struct EdgeScratch
  {
    struct Edge
    {
      double u[3];  ///< unit vector from first to second node
      double inv_L;
      double G;     ///< radial factor of the angle terms
      double dG;    ///< dG/dL
    };
    std::vector<Edge> edges;
  };

  namespace internal
  {
    // For each local vertex: its three edges (toward other vertices in
    // increasing order) and whether the edge points away from it.
    constexpr int  tet_vertex_edge[4][3] = {{0, 1, 2}, {0, 3, 4}, {1, 3, 5}, {2, 4, 5}};
    constexpr bool tet_vertex_out[4][3]  = {{true, true, true},
                                           {false, true, true},
                                           {false, false, true},
                                           {false, false, false}};
    constexpr int  tet_vertex_other[4][3] = {{1, 2, 3}, {0, 2, 3}, {0, 1, 3}, {0, 1, 2}};
  } // namespace internal

  /// Adds the internal forces f = -dW/dx of all cells to `force` (3 per node)
  /// for current positions x (3 per node). Returns the energy when
  /// compute_energy, else 0.
  template <class Potential, bool compute_energy = false>
  double
  add_internal_forces(const Potential  &potential,
                      const TetLattice &lat,
                      const double     *x,
                      double           *force,
                      EdgeScratch      &scratch)
  {
    using namespace internal;
    double energy = 0.;
    scratch.edges.resize(lat.n_edges());
    EdgeScratch::Edge *const es = scratch.edges.data();
    const int *const         en = lat.edge_nodes.data();

    for (unsigned int e = 0; e < lat.n_edges(); ++e)
      {
        const int    n0 = en[2 * e], n1 = en[2 * e + 1];
        const double d0 = x[3 * n1] - x[3 * n0];
        const double d1 = x[3 * n1 + 1] - x[3 * n0 + 1];
        const double d2 = x[3 * n1 + 2] - x[3 * n0 + 2];
        const double L  = std::sqrt(d0 * d0 + d1 * d1 + d2 * d2);
        const double iL = 1. / L;
        const double rt = L * lat.edge_inv_l0[e];
        double       dP, G, dG;
        potential.edge_terms(rt, dP, G, dG);
        if constexpr (compute_energy)
          energy += lat.edge_a[e] * potential.pair(rt).v;
        EdgeScratch::Edge &E = es[e];
        E.u[0]               = d0 * iL;
        E.u[1]               = d1 * iL;
        E.u[2]               = d2 * iL;
        E.inv_L              = iL;
        E.G                  = G;
        E.dG                 = dG * lat.edge_inv_l0[e];
        const double f       = lat.edge_a[e] * dP * lat.edge_inv_l0[e];
        for (int k = 0; k < 3; ++k)
          {
            force[3 * n0 + k] += f * E.u[k];
            force[3 * n1 + k] -= f * E.u[k];
          }
      }

    const int *const          cn   = lat.cell_nodes.data();
    const int *const          ce   = lat.cell_edges.data();
    const std::uint8_t *const cf   = lat.cell_flip.data();
    const double *const       c0s  = lat.cell_c0.data();
    for (unsigned int c = 0; c < lat.n_cells(); ++c)
      {
        // unit vectors from the lower to the higher local vertex of each edge
        double v[6][3], iL[6], G[6], dG[6];
        for (int k = 0; k < 6; ++k)
          {
            const EdgeScratch::Edge &E = es[ce[6 * c + k]];
            const double s = (cf[c] >> k) & 1 ? -1. : 1.;
            v[k][0]        = s * E.u[0];
            v[k][1]        = s * E.u[1];
            v[k][2]        = s * E.u[2];
            iL[k]          = E.inv_L;
            G[k]           = E.G;
            dG[k]          = E.dG;
          }
        const double b = lat.cell_b[c];
        double       g[4][3] = {};
        for (int i = 0; i < 4; ++i)
          {
            double w[3][3];
            int    ek[3];
            for (int m = 0; m < 3; ++m)
              {
                ek[m]            = tet_vertex_edge[i][m];
                const double s   = tet_vertex_out[i][m] ? 1. : -1.;
                w[m][0]          = s * v[ek[m]][0];
                w[m][1]          = s * v[ek[m]][1];
                w[m][2]          = s * v[ek[m]][2];
              }
            constexpr int pairs[3][2] = {{0, 1}, {0, 2}, {1, 2}};
            for (int t = 0; t < 3; ++t)
              {
                const int    p = pairs[t][0], q = pairs[t][1];
                const int    ep = ek[p], eq = ek[q];
                const double Gpq = G[ep] * G[eq];
                if (Gpq == 0.)
                  continue;
                const double cs =
                  w[p][0] * w[q][0] + w[p][1] * w[q][1] + w[p][2] * w[q][2];
                const Derivs2 F  = potential.angular(cs, c0s[12 * c + 3 * i + t]);
                if constexpr (compute_energy)
                  energy += b * F.v * Gpq;
                const double Wc = b * F.d1 * Gpq;
                const double Wp = b * F.v * dG[ep] * G[eq];
                const double Wq = b * F.v * G[ep] * dG[eq];
                const int    jp = tet_vertex_other[i][p], jq = tet_vertex_other[i][q];
                for (int k = 0; k < 3; ++k)
                  {
                    const double gp = Wc * (w[q][k] - cs * w[p][k]) * iL[ep] + Wp * w[p][k];
                    const double gq = Wc * (w[p][k] - cs * w[q][k]) * iL[eq] + Wq * w[q][k];
                    g[jp][k] += gp;
                    g[jq][k] += gq;
                    g[i][k] -= gp + gq;
                  }
              }
          }
        for (int a = 0; a < 4; ++a)
          {
            double *f = force + 3 * cn[4 * c + a];
            f[0] -= g[a][0];
            f[1] -= g[a][1];
            f[2] -= g[a][2];
          }
      }
    return energy;
  }
} // namespace clbc::model

#endif
