// The built-in box's strength from its lattice (model/box_lattice_strength.h):
// the Cauchy-Born premise, the stress against the energy's derivative, the
// peak, and the cut-off found for a strength.
#include <clbc/model/box_lattice_strength.h>
#include <clbc/model/cell_kernel.h>
#include <clbc/model/fracture_law.h>

#include <gtest/gtest.h>

#include <cmath>
#include <random>

using namespace clbc::model;

namespace
{
  const double E = 31.4e9, nu = 0.2;

  NonlinearShape
  case_III()
  {
    NonlinearShape s;
    s.r0 = 1.0144;
    return s;
  }

  struct CalibratedMesh
  {
    BoxLatticeMesh      mesh;
    std::vector<double> inv_l0, c0, a, b;

    CalibratedMesh(const NonlinearSW              &law,
                   const std::array<int, 3>    &n,
                   const std::array<double, 3> &hex)
      : mesh(n, hex)
    {
      const int n_cells = static_cast<int>(mesh.cells.size()) / 4;
      inv_l0.resize(6 * n_cells);
      c0.resize(12 * n_cells);
      a.resize(n_cells);
      b.resize(n_cells);
      for (int c = 0; c < n_cells; ++c)
        {
          const auto x = positions(mesh.X, c);
          EXPECT_GT(std::abs(tetrahedron_volume(x.data())), 0.);
          compute_reference_geometry(
            CellTopology::tetrahedron(), x.data(), &inv_l0[6 * c], &c0[12 * c]);
          law.calibrate(
            E, nu, std::abs(tetrahedron_volume(x.data())), 4, a[c], b[c]);
        }
    }

    std::array<double, 12>
    positions(const std::vector<double> &x, int c) const
    {
      std::array<double, 12> p;
      for (int v = 0; v < 4; ++v)
        for (int d = 0; d < 3; ++d)
          p[3 * v + d] = x[3 * mesh.cells[4 * c + v] + d];
      return p;
    }

    // dW/dx per node, and W, at the node positions x
    double
    gradient(const NonlinearSW &law, const std::vector<double> &x,
             std::vector<double> &g) const
    {
      g.assign(x.size(), 0.);
      double W = 0.;
      for (unsigned int c = 0; c < a.size(); ++c)
        {
          const auto p = positions(x, c);
          double     gc[12];
          W += evaluate_cell(law,
                             CellTopology::tetrahedron(),
                             p.data(),
                             &inv_l0[6 * c],
                             &c0[12 * c],
                             a[c],
                             b[c],
                             gc,
                             nullptr)
                 .energy;
          for (int v = 0; v < 4; ++v)
            for (int d = 0; d < 3; ++d)
              g[3 * mesh.cells[4 * c + v] + d] += gc[3 * v + d];
        }
      return W;
    }

    std::vector<double>
    deformed(const std::array<double, 9> &F) const
    {
      std::vector<double> x(mesh.X.size());
      for (unsigned int n = 0; n < x.size() / 3; ++n)
        for (int r = 0; r < 3; ++r)
          x[3 * n + r] = F[3 * r] * mesh.X[3 * n] +
                         F[3 * r + 1] * mesh.X[3 * n + 1] +
                         F[3 * r + 2] * mesh.X[3 * n + 2];
      return x;
    }
  };
} // namespace

// The premise of the derivation: every node of the box is a centre of
// inversion, so under any homogeneous deformation the net force on every
// interior node vanishes (the nodes on the surface carry the load). Checked
// on 4 x 3 x 3 hexahedra of three different edges and a deformation with
// shear, well into the nonlinear range.
TEST(BoxLatticeStrength, HomogeneousDeformationIsAnEquilibrium)
{
  const NonlinearSW            law(case_III());
  const std::array<int, 3>     n{4, 3, 3};
  const std::array<double, 3>  hex{1.3e-3, 1e-3, 0.8e-3};
  const CalibratedMesh         m(law, n, hex);
  std::mt19937                 rng(7);
  std::uniform_real_distribution<double> u(-1e-4, 1e-4);
  std::array<double, 9>        F{1., 0., 0., 0., 1., 0., 0., 0., 1.};
  for (double &f : F)
    f += u(rng);
  std::vector<double> g;
  m.gradient(law, m.deformed(F), g);
  double interior = 0., surface = 0.;
  for (int k = 0; k <= n[2]; ++k)
    for (int j = 0; j <= n[1]; ++j)
      for (int i = 0; i <= n[0]; ++i)
        {
          const int node = (k * (n[1] + 1) + j) * (n[0] + 1) + i;
          const double f = std::hypot(g[3 * node], g[3 * node + 1], g[3 * node + 2]);
          const bool inside = i > 0 && i < n[0] && j > 0 && j < n[1] && k > 0 &&
                              k < n[2];
          (inside ? interior : surface) = std::max(inside ? interior : surface, f);
        }
  EXPECT_GT(surface, 0.);
  EXPECT_LT(interior, 1e-10 * surface) << interior << " vs " << surface;

  // and a nonhomogeneous field does load the interior (the check can fail)
  auto x = m.deformed(F);
  x[3 * ((1 * (n[1] + 1) + 1) * (n[0] + 1) + 1)] += 1e-8;
  m.gradient(law, x, g);
  double worst = 0.;
  for (int k = 1; k < n[2]; ++k)
    for (int j = 1; j < n[1]; ++j)
      for (int i = 1; i < n[0]; ++i)
        {
          const int node = (k * (n[1] + 1) + j) * (n[0] + 1) + i;
          worst = std::max(worst, std::abs(g[3 * node]));
        }
  EXPECT_GT(worst, 1e-4 * surface);
}

// The axial stress is the derivative of the relaxed energy per volume along
// the path (the lateral stress is zero, so the lateral strains' change adds
// nothing): central differences of the energy of a 2 x 2 x 2 period,
// summed from the cell energies, not from the gradients the stress uses.
TEST(BoxLatticeStrength, StressIsTheEnergysDerivative)
{
  const NonlinearSW           law(case_III());
  const std::array<double, 3> hex{1e-3, 1.2e-3, 0.9e-3};
  const CalibratedMesh        m(law, {2, 2, 2}, hex);
  const double                V = 8. * hex[0] * hex[1] * hex[2];
  for (const auto &dir : {std::array<double, 3>{1., 0., 0.},
                          std::array<double, 3>{0., 0., 1.},
                          std::array<double, 3>{1., 1., 0.},
                          std::array<double, 3>{1., 2., 3.}})
    for (const double e : {2e-5, 1.5e-4, 3e-4})
      {
        const double d   = 1e-7;
        auto energy_at = [&](const double ee) {
          const auto s = box_lattice_uniaxial_state(law, E, nu, hex, dir, ee);
          std::array<double, 9> F = s.strain;
          F[0] += 1.;
          F[4] += 1.;
          F[8] += 1.;
          std::vector<double> g;
          return m.gradient(law, m.deformed(F), g);
        };
        const double sigma =
          box_lattice_uniaxial_state(law, E, nu, hex, dir, e).stress;
        const double dW = (energy_at(e + d) - energy_at(e - d)) / (2. * d) / V;
        EXPECT_NEAR(sigma, dW, 1e-5 * std::abs(sigma))
          << "direction " << dir[0] << "," << dir[1] << "," << dir[2]
          << ", strain " << e;
      }
}

// At small strain: the moduli of finite boxes under `Problem/Type =
// calibration check` (nu = 0.2) extrapolated to an infinite box. Measured
// on 6^3, 12^3 and 18^3 hexahedra: E* = 1.0917, 1.0952, 1.0963 E and nu* =
// 0.1496, 0.1600, 0.1634, a surface effect that falls as 1/n (the three
// nu* lie on 0.170 - 0.12 / n to 1e-4), so E* -> 1.0987 E, nu* -> 0.170.
// The box is cubic: the three axes alike, no shear.
TEST(BoxLatticeStrength, SmallStrainModuliAreThoseOfLargeFiniteBoxes)
{
  const NonlinearSW law(case_III());
  const double      e = 1e-7;
  for (int axis = 0; axis < 3; ++axis)
    {
      std::array<double, 3> n{};
      n[axis]      = 1.;
      const auto s = box_lattice_uniaxial_state(law, E, nu, {1., 1., 1.}, n, e);
      EXPECT_NEAR(s.stress / e / E, 1.0987, 0.001);
      const int lateral = (axis + 1) % 3;
      EXPECT_NEAR(-s.strain[4 * lateral] / e, 0.170, 0.001);
      for (int r = 0; r < 3; ++r)
        for (int c = 0; c < 3; ++c)
          if (r != c)
            EXPECT_NEAR(s.strain[3 * r + c], 0., 1e-6 * e);
    }
}

// The peak is a maximum of the relaxed curve, the curve rises before it and
// the box's strength along an axis is the peak along it; kappa is the box's
// own (about 1.61, not the unstructured lattice's 1.261) and hardly depends
// on r0.
TEST(BoxLatticeStrength, PeakAndStrengthFactor)
{
  const NonlinearSW           law(case_III());
  const std::array<double, 3> hex{1., 1., 1.}, x{1., 0., 0.};
  const UniaxialPeak          p = box_lattice_uniaxial_peak(law, E, nu, hex, x);
  for (const double f : {0.5, 0.9, 0.99, 1.01, 1.1})
    EXPECT_LT(box_lattice_uniaxial_state(law, E, nu, hex, x, f * p.strain).stress,
              p.stress);
  EXPECT_GT(p.strain, bond_peak_stretch(case_III()) - 1.);
  EXPECT_EQ(box_lattice_tensile_strength(law, E, nu, hex), p.stress);
  const double k3 = box_lattice_strength_factor(case_III(), E, nu, hex);
  NonlinearShape other = case_III();
  other.r0             = 1.0114;
  const double k1      = box_lattice_strength_factor(other, E, nu, hex);
  EXPECT_NEAR(k3, 1.61, 0.02);
  EXPECT_NEAR(k1, k3, 0.002 * k3);
  EXPECT_GT(k3, relaxed_strength_factor * 1.2);
  // non-cubic hexahedra: the weakest axis
  const std::array<double, 3> flat{1., 1., 0.5};
  double weakest = 1e300;
  for (int a = 0; a < 3; ++a)
    {
      std::array<double, 3> n{};
      n[a]    = 1.;
      weakest = std::min(weakest,
                         box_lattice_uniaxial_peak(law, E, nu, flat, n).stress);
    }
  EXPECT_EQ(box_lattice_tensile_strength(law, E, nu, flat), weakest);
}

// The cut-off found for f_t gives the box exactly f_t, and is not the
// unstructured lattice's cut-off for it (the box is stronger for one r0).
TEST(BoxLatticeStrength, CutoffForStrength)
{
  const std::array<double, 3> hex{2.5e-3, 2.5e-3, 2.5e-3};
  for (const double f_t : {2.9e6, 3.056e6, 5e6})
    {
      NonlinearShape s = case_III();
      s.r0 = box_lattice_cutoff_for_strength(s, E, nu, hex, f_t);
      EXPECT_NEAR(box_lattice_tensile_strength(NonlinearSW(s), E, nu, hex),
                  f_t,
                  1e-8 * f_t);
      EXPECT_LT(s.r0, cutoff_for_strength(case_III(), E, f_t));
    }
  EXPECT_THROW(box_lattice_cutoff_for_strength(case_III(), E, nu, hex, 1.),
               std::invalid_argument);
}
