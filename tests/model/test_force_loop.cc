// The edge-based hot path against the generic cell kernel summed over cells.
#include <clbc/model/cell_kernel.h>
#include <clbc/model/force_loop.h>
#include <clbc/model/structured_lattice.h>

#include <gtest/gtest.h>

#include <random>

using namespace clbc::model;

namespace
{
  template <class Pot>
  void
  compare(const Pot &pot, double nu, double strain, double noise)
  {
    const StructuredTetMesh mesh(3, 0.12, 3);
    const auto             &X       = mesh.X;
    const auto             &cells   = mesh.cells;
    const unsigned          n_nodes = X.size() / 3, n_cells = cells.size() / 4;
    std::vector<double>     a(n_cells), b(n_cells);
    for (unsigned c = 0; c < n_cells; ++c)
      {
        double Xc[12];
        for (int v = 0; v < 4; ++v)
          for (int k = 0; k < 3; ++k)
            Xc[3 * v + k] = X[3 * cells[4 * c + v] + k];
        ASSERT_GT(tetrahedron_volume(Xc), 0.);
        pot.calibrate(1., nu, tetrahedron_volume(Xc), 4, a[c], b[c]);
      }
    const TetLattice lat = TetLattice::build(n_nodes, X, cells, a, b);
    EXPECT_LT(lat.n_edges(), 6 * n_cells);

    std::mt19937                           rng(5);
    std::uniform_real_distribution<double> u(-noise, noise);
    std::vector<double>                    x(X.size());
    for (unsigned i = 0; i < X.size(); ++i)
      x[i] = X[i] * (1. + (i % 3 == 2 ? strain : -0.3 * strain)) + u(rng);

    std::vector<double> f(X.size(), 0.), f_ref(X.size(), 0.);
    EdgeScratch         scratch;
    const double        W =
      add_internal_forces<Pot, true>(pot, lat, x.data(), f.data(), scratch);

    const CellTopology &tet   = CellTopology::tetrahedron();
    double              W_ref = 0.;
    for (unsigned c = 0; c < n_cells; ++c)
      {
        double xc[12], Xc[12], g[12], il[6], c0[12];
        for (int v = 0; v < 4; ++v)
          for (int k = 0; k < 3; ++k)
            {
              xc[3 * v + k] = x[3 * cells[4 * c + v] + k];
              Xc[3 * v + k] = X[3 * cells[4 * c + v] + k];
            }
        compute_reference_geometry(tet, Xc, il, c0);
        W_ref +=
          evaluate_cell(pot, tet, xc, il, c0, a[c], b[c], g, nullptr).energy;
        for (int v = 0; v < 4; ++v)
          for (int k = 0; k < 3; ++k)
            f_ref[3 * cells[4 * c + v] + k] -= g[3 * v + k];
      }
    double f_max = 0., err = 0.;
    for (unsigned i = 0; i < f.size(); ++i)
      {
        f_max = std::max(f_max, std::abs(f_ref[i]));
        err   = std::max(err, std::abs(f[i] - f_ref[i]));
      }
    EXPECT_GT(f_max, 0.);
    EXPECT_LT(err, 1e-11 * f_max);
    // the loop returns the strain energy: W minus the bonds' energy at rest
    double W_rest = 0.;
    for (unsigned c = 0; c < n_cells; ++c)
      W_rest += 6. * a[c] * pot.pair(1.).v;
    EXPECT_NEAR(W,
                W_ref - W_rest,
                1e-9 * std::abs(W_ref - W_rest) + 1e-13 * std::abs(W_rest));
    EXPECT_GT(W, 0.);

    // force-only evaluation agrees with the energy-and-force evaluation
    std::vector<double> f2(X.size(), 0.);
    EXPECT_EQ(add_internal_forces(pot, lat, x.data(), f2.data(), scratch), 0.);
    for (unsigned i = 0; i < f.size(); ++i)
      EXPECT_EQ(f[i], f2[i]);
  }
} // namespace

TEST(ForceLoop, NonlinearMatchesCellKernel)
{
  const NonlinearSW pot({12., 6., 1.05, 0.8});
  compare(pot, 0.1, 0.01, 0.003);
  compare(pot, 0.3, -0.01, 0.003);
  // strained into the cut-off: some bonds broken
  compare(pot, 0.2, 0.045, 0.01);
}

TEST(ForceLoop, LinearMatchesCellKernel)
{
  compare(LinearSW(), 0.2, 0.02, 0.005);
}
