// Potentials and calibration: derivatives against central differences,
// the stress-free reference, the calibration against closed forms (the
// ideal-cell tensor is test_ideal_cell.cc's), the scalar and vectorised edge
// terms on collapsed, broken and invalid bonds, and the validation messages.
#include <clbc/model/cell_kernel.h>
#include <clbc/model/potential.h>

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>
#include <vector>

using namespace clbc::model;

namespace
{
  template <class F>
  double
  central(F f, double x, double h)
  {
    // fourth order: the truncation error h^4 f^(5) / 30 stays far below the
    // tolerances even where the exponentials steepen near the cut-off
    return (-f(x + 2. * h) + 8. * f(x + h) - 8. * f(x - h) + f(x - 2. * h)) /
           (12. * h);
  }
} // namespace

TEST(NonlinearSW, ReferenceIsStressFree)
{
  for (double r0 : {1.05, 1.0114, 1.0144})
    {
      NonlinearSW   pot({12., 6., r0, 0.8});
      const Derivs2 P = pot.pair(1.);
      // P'(1) = 0 to round-off relative to the curvature P''(1) (a length scale
      // 1)
      EXPECT_LT(std::abs(P.d1), 1e-12 * std::abs(P.d2)) << "r0 = " << r0;
      EXPECT_NEAR(P.d2 / pot.c1(), 1., 1e-12);
      EXPECT_GT(pot.c1(), 0.);
    }
}

TEST(NonlinearSW, DerivativesMatchFiniteDifferences)
{
  // From compression to rt = 0.9, where exp(1/h - 1/h0) is e^79 (r0 =
  // 1.0114), through the reference to the last points before the cut-off
  // where the factors do not underflow (x = 1/h - 1/h0 down to -600). The
  // exponential varies on the length l = h^2; the step is a power of two
  // near 3e-3 l (at most 1e-5) and rt a multiple of it, so that rt +- k step
  // is exact (a rounded argument would shift the exponent by |x| eps). Then
  // truncation (~3e-3^4) and round-off (|x| eps / 3e-3) stay below 1e-10
  // relative. Each derivative is compared relative to its own size plus its
  // neighbour's over l, |f'| + l |f''| for first and |f''| + |f'| / l for
  // second derivatives (P' vanishes at rt = 1, P'' at the inflection), with
  // tolerance 1e-9 of that (errors seen: below 1e-10).
  for (double r0 : {1.05, 1.0114, 1.0144})
    {
      NonlinearSW         pot({12., 6., r0, 0.8});
      std::vector<double> points = {0.9, 0.95, 0.97, 0.99, 0.995, 0.999, 1.0};
      for (double x : {-2., -10., -50., -200., -600.})
        points.push_back(r0 + 1. / (x + 1. / (1. - r0)));
      for (double rt : points)
        {
          const double l = (rt - r0) * (rt - r0);
          const double h =
            std::exp2(std::round(std::log2(std::min(1e-5, 3e-3 * l))));
          rt = std::round(rt / h) * h;
          ASSERT_LT(rt + 2. * h, r0);
          auto       P  = [&](double r) { return pot.pair(r).v; };
          auto       P1 = [&](double r) { return pot.pair(r).d1; };
          auto       G  = [&](double r) { return pot.radial(r).v; };
          auto       G1 = [&](double r) { return pot.radial(r).d1; };
          const auto p  = pot.pair(rt);
          const auto g  = pot.radial(rt);
          ASSERT_TRUE(p.d1 != 0. && g.d1 != 0.) << "underflow at " << rt;
          const double tol_p1 = 1e-9 * (std::abs(p.d1) + l * std::abs(p.d2));
          const double tol_p2 = 1e-9 * (std::abs(p.d2) + std::abs(p.d1) / l);
          const double tol_g1 = 1e-9 * (std::abs(g.d1) + l * std::abs(g.d2));
          const double tol_g2 = 1e-9 * (std::abs(g.d2) + std::abs(g.d1) / l);
          const auto   at     = [&] {
            return "r0 = " + std::to_string(r0) +
                   ", rt = " + std::to_string(rt);
          };
          EXPECT_NEAR(p.d1, central(P, rt, h), tol_p1) << at();
          EXPECT_NEAR(p.d2, central(P1, rt, h), tol_p2) << at();
          EXPECT_NEAR(g.d1, central(G, rt, h), tol_g1) << at();
          EXPECT_NEAR(g.d2, central(G1, rt, h), tol_g2) << at();
          // the force loop's edge terms: dP against differences of P, G equal
          // to radial(), dG against differences of their own G
          auto ET_G = [&](double r) {
            double dP, GG, dG;
            pot.edge_terms(r, dP, GG, dG);
            return GG;
          };
          double dP, GG, dG;
          pot.edge_terms(rt, dP, GG, dG);
          EXPECT_NEAR(dP, central(P, rt, h), tol_p1) << at();
          EXPECT_NEAR(dP, p.d1, 1e-12 * (std::abs(p.d1) + l * std::abs(p.d2)))
            << at();
          EXPECT_NEAR(GG, g.v, 1e-14 * g.v) << at();
          EXPECT_NEAR(dG, central(ET_G, rt, h), tol_g1) << at();
        }
    }
  // beyond the cut-off everything vanishes
  NonlinearSW pot({12., 6., 1.05, 0.8});
  const auto  p = pot.pair(1.06);
  EXPECT_EQ(p.v, 0.);
  EXPECT_EQ(pot.radial(1.05).v, 0.);
}

TEST(NonlinearSW, C1IsTheCurvatureOfP)
{
  // c1 (the calibration's P''(1)) against a fourth-order second difference of
  // P's values, independent of pair()'s derivative formulas. Step: a power of
  // two near 1e-2 h0^2 (the exponential's length scale), so that 1 +- k step
  // is exact. P(1) itself is a cancellation (B - 1 = -7.8e-4 for r0 =
  // 1.0114): errors seen up to 4e-9 relative (also with a step of 3e-3 h0^2,
  // so round-off); tolerance 1e-7 relative.
  for (const NonlinearShape &shape : {NonlinearShape{12., 6., 1.05, 0.8},
                                      NonlinearShape{12., 6., 1.0114, 0.8},
                                      NonlinearShape{12., 6., 1.0144, 0.8},
                                      NonlinearShape{12.5, 6.5, 1.0144, 0.8}})
    {
      NonlinearSW  pot(shape);
      auto         P = [&](double r) { return pot.pair(r).v; };
      const double h = std::exp2(
        std::round(std::log2(1e-2 * (shape.r0 - 1.) * (shape.r0 - 1.))));
      const double d2 = (-P(1. + 2. * h) + 16. * P(1. + h) - 30. * P(1.) +
                         16. * P(1. - h) - P(1. - 2. * h)) /
                        (12. * h * h);
      EXPECT_NEAR(pot.c1() / d2, 1., 1e-7) << "r0 = " << shape.r0;
      EXPECT_EQ(pot.pair_stiffness_at_rest(), pot.c1());
    }
}

TEST(NonlinearSW, NonIntegerExponentsUsePow)
{
  NonlinearSW pot_i({12., 6., 1.05, 0.8});
  NonlinearSW pot_r({12.5, 6.5, 1.05, 0.8});
  double      dP, G, dG;
  pot_r.edge_terms(1.01, dP, G, dG);
  EXPECT_NEAR(dP, pot_r.pair(1.01).d1, 1e-12);
  EXPECT_LT(std::abs(pot_r.pair(1.).d1), 1e-12 * pot_r.c1());
}

TEST(LinearSW, AngularDerivatives)
{
  const double c0 = 0.3;
  for (double c : {-0.9, -0.2, 0.31, 0.7, 0.95})
    {
      auto       F  = [&](double x) { return LinearSW::angular(x, c0).v; };
      auto       F1 = [&](double x) { return LinearSW::angular(x, c0).d1; };
      const auto f  = LinearSW::angular(c, c0);
      EXPECT_NEAR(f.d1, central(F, c, 1e-5), 1e-6 * (1. + std::abs(f.d1)));
      EXPECT_NEAR(f.d2, central(F1, c, 1e-5), 1e-5 * (1. + std::abs(f.d2)));
    }
  // collinear bonds: finite, not NaN
  EXPECT_TRUE(std::isfinite(LinearSW::angular(1., c0).d2));
  EXPECT_TRUE(std::isfinite(LinearSW::angular(-1., c0).d1));
}

namespace
{
  // d2W/deps2 of one calibrated cell under the dilation x = (1 + eps) X, from
  // the cell kernel's exact Hessian at rest: X^T H X (X about the centroid).
  template <class Pot>
  double
  dilation_stiffness(const Pot                 &pot,
                     const CellTopology        &topology,
                     const std::vector<double> &X,
                     double                     E,
                     double                     nu,
                     double                     V)
  {
    const int           n3 = X.size();
    std::vector<double> il(topology.edges().size()),
      c0(topology.angles().size()), g(n3), H(n3 * n3), Xc(X);
    compute_reference_geometry(topology, X.data(), il.data(), c0.data());
    double a, b;
    pot.calibrate(E, nu, V, topology.n_particles(), a, b);
    EXPECT_TRUE(std::isnormal(a) && a > 0.);
    EXPECT_TRUE(nu == 0.25 || std::isnormal(b));
    evaluate_cell(
      pot, topology, X.data(), il.data(), c0.data(), a, b, g.data(), H.data());
    for (int k = 0; k < 3; ++k)
      {
        double m = 0.;
        for (int i = k; i < n3; i += 3)
          m += X[i] / (n3 / 3);
        for (int i = k; i < n3; i += 3)
          Xc[i] -= m;
      }
    double s = 0.;
    for (int i = 0; i < n3; ++i)
      for (int j = 0; j < n3; ++j)
        s += Xc[i] * H[n3 * i + j] * Xc[j];
    return s;
  }
} // namespace

TEST(Calibration, BulkModulusOfAnyCell)
{
  // A uniform dilation changes no angle and stretches every bond to
  // rt = 1 + eps: only the pair term answers, and the calibrated cell must
  // store exactly the continuum's bulk energy, d2W/deps2 = 9 K V with
  // K = E / (3 (1 - 2 nu)), whatever the cell's shape or N: an independent
  // closed form for a (the angle constant b is the ideal cell's test). Real
  // sizes (E = 50 GPa, mm cells, V ~ 1e-10 m^3) with r0 = 1.0114, where
  // A = a exp(-1/h0) alone would be e^88 times a: a and b must stay normal.
  const double              s = 1e-3; // m
  const std::vector<double> regular{
    0., 0., 0., s, s, 0., 0., s, s, s, 0., s}; // edge s sqrt(2)
  std::vector<double> skewed{0., 0., 0., 1., .1, 0., .3, .8, .1, .2, .3, .7};
  for (double &c : skewed)
    c *= s;
  std::vector<double> cube;
  for (int k = 0; k < 2; ++k)
    for (int j = 0; j < 2; ++j)
      for (int i = 0; i < 2; ++i)
        for (double c : {i * s, j * 1.3 * s, k * 0.7 * s})
          cube.push_back(c);
  const CellTopology hex(8);
  const double       E = 50e9;
  for (double nu : {0.05, 0.2, 0.25, 0.3})
    {
      const double K     = E / (3. * (1. - 2. * nu));
      auto         check = [&](const auto                &pot,
                       const CellTopology        &topology,
                       const std::vector<double> &X,
                       double                     V) {
        EXPECT_NEAR(dilation_stiffness(pot, topology, X, E, nu, V) /
                      (9. * K * V),
                    1.,
                    1e-12)
          << "nu = " << nu << ", N = " << topology.n_particles();
      };
      for (double r0 : {1.05, 1.0114})
        {
          const NonlinearSW pot({12., 6., r0, 0.8});
          check(pot,
                CellTopology::tetrahedron(),
                regular,
                tetrahedron_volume(regular.data()));
          check(pot,
                CellTopology::tetrahedron(),
                skewed,
                tetrahedron_volume(skewed.data()));
          check(pot, hex, cube, 1.3 * 0.7 * s * s * s);
        }
      check(LinearSW(),
            CellTopology::tetrahedron(),
            skewed,
            tetrahedron_volume(skewed.data()));
      check(LinearSW(), hex, cube, 1.3 * 0.7 * s * s * s);
    }
  EXPECT_GT(tetrahedron_volume(skewed.data()), 0.);
  EXPECT_NEAR(tetrahedron_volume(regular.data()),
              s * s * s / 3.,
              1e-15 * s * s * s);
}

TEST(Calibration, AngleTermVanishesAtQuarterPoissonRatio)
{
  // (1 - 4 nu) in lambda: exactly 0 at nu = 1/4 (a pure pair lattice), a
  // stiffening angle term below and a softening one above, for both
  // potentials
  const NonlinearSW nonlinear({12., 6., 1.0114, 0.8});
  const LinearSW    linear;
  double            a, b;
  for (int N : {4, 8})
    {
      nonlinear.calibrate(1., 0.25, 1., N, a, b);
      EXPECT_EQ(b, 0.);
      linear.calibrate(1., 0.25, 1., N, a, b);
      EXPECT_EQ(b, 0.);
      nonlinear.calibrate(1., 0.2, 1., N, a, b);
      EXPECT_GT(b, 0.);
      linear.calibrate(1., 0.2, 1., N, a, b);
      EXPECT_GT(b, 0.);
      nonlinear.calibrate(1., 0.3, 1., N, a, b);
      EXPECT_LT(b, 0.);
      linear.calibrate(1., 0.3, 1., N, a, b);
      EXPECT_LT(b, 0.);
    }
}

TEST(Validation, MessagesNameTheConstant)
{
  auto message = [](auto f) {
    try
      {
        f();
      }
    catch (const std::invalid_argument &e)
      {
        return std::string(e.what());
      }
    return std::string();
  };
  EXPECT_NE(message([] {
              validate_elastic_constants(-1., 0.2);
            }).find("Young modulus"),
            std::string::npos);
  EXPECT_NE(message([] {
              validate_elastic_constants(1., 0.5);
            }).find("Poisson ratio"),
            std::string::npos);
  EXPECT_NE(message([] {
              validate_elastic_constants(1., -1.);
            }).find("-1 < nu < 1/2"),
            std::string::npos);
  EXPECT_NE(message([] {
              NonlinearSW({6., 12., 1.05, 0.8});
            }).find("Potential/p"),
            std::string::npos);
  EXPECT_NE(message([] {
              NonlinearSW({12., 6., 0.99, 0.8});
            }).find("Cut-off"),
            std::string::npos);
  EXPECT_NE(message([] {
              NonlinearSW({12., 6., 1.05, 0.});
            }).find("gamma"),
            std::string::npos);
  EXPECT_NE(message([] {
              NonlinearSW({12., -1., 1.05, 0.8});
            }).find("Potential/q"),
            std::string::npos);
}

TEST(NonlinearSW, BatchedEdgeTermsMatchScalar)
{
  // the vectorised pass (8 lanes with AVX-512, then 4 lanes, then a scalar
  // tail: 29 bonds reach all three) against the scalar one, from
  // compression (rt = 0.9) through tension, the cut-off and beyond
  for (double r0 : {1.05, 1.0114})
    {
      NonlinearSW         pot({12., 6., r0, 0.8});
      std::vector<double> rt;
      for (int i = 0; i < 28; ++i)
        rt.push_back(0.9 + i * (r0 + 0.01 - 0.9) / 27.);
      rt.push_back(r0);
      const unsigned int n = rt.size();
      ASSERT_NE(n % 4, 0u);
      std::vector<double> dP(n), G(n), dG(n);
      pot.edge_terms_batch(rt.data(), n, dP.data(), G.data(), dG.data());
      for (unsigned int e = 0; e < n; ++e)
        {
          double dPs, Gs, dGs;
          pot.edge_terms(rt[e], dPs, Gs, dGs);
          EXPECT_NEAR(dP[e], dPs, 1e-14 * (std::abs(dPs) + 1.)) << rt[e];
          EXPECT_NEAR(G[e], Gs, 1e-14 * (std::abs(Gs) + 1e-300)) << rt[e];
          EXPECT_NEAR(dG[e], dGs, 1e-14 * (std::abs(dGs) + 1.)) << rt[e];
          if (rt[e] >= r0)
            EXPECT_TRUE(dP[e] == 0. && G[e] == 0. && dG[e] == 0.);
        }
    }
}

namespace
{
  // Same result of the scalar and the vectorised edge terms: both NaN, or
  // equal (infinities, zeros), or finite and equal to round-off: 1e-14
  // relative, or `floor` where the value is a cancellation residue (dP at
  // rt = 1).
  ::testing::AssertionResult
  same(double v, double s, double floor = 0.)
  {
    if ((std::isnan(v) && std::isnan(s)) || v == s ||
        (std::isfinite(v) && std::isfinite(s) &&
         std::abs(v - s) <= 1e-14 * std::abs(s) + floor))
      return ::testing::AssertionSuccess();
    return ::testing::AssertionFailure() << "vector " << v << ", scalar " << s;
  }
} // namespace

TEST(NonlinearSW, CollapsedBrokenAndInvalidEdges)
{
  // A collapsed bond (rt = 0, or rt^-q overflowing) is infinitely compressed:
  // dP = -inf, never 0 (a broken bond) or NaN, with G and dG finite. At and
  // beyond the cut-off (also rt = inf): all 0. rt < 0 and NaN are not lengths:
  // NaN. The vectorised pass gives the same, in its 4 lanes and in its scalar
  // tail: each value is evaluated alone in a batch of 5, and all in one batch
  // of 17 that mixes the cases within a vector.
  constexpr double inf = std::numeric_limits<double>::infinity();
  constexpr double nan = std::numeric_limits<double>::quiet_NaN();
  for (const NonlinearShape &shape : {NonlinearShape{12., 6., 1.05, 0.8},
                                      NonlinearShape{12., 6., 1.0114, 0.8},
                                      NonlinearShape{12.5, 6.5, 1.0144, 0.8},
                                      NonlinearShape{13., 6., 1.0114, 0.8}})
    {
      const NonlinearSW         pot(shape);
      const double              r0 = shape.r0;
      const std::vector<double> collapsed{
        0., -0., std::numeric_limits<double>::denorm_min(), 1e-300, 1e-60};
      const std::vector<double> broken{r0, std::nextafter(r0, inf), 2., inf};
      const std::vector<double> invalid{-1e-300, -0.5, -inf, nan};
      const std::vector<double> inside{
        1e-3, 0.5, 0.9, 1., std::nextafter(r0, 0.)};
      std::vector<double> all;
      for (const auto *set : {&collapsed, &broken, &invalid, &inside})
        all.insert(all.end(), set->begin(), set->end());
      ASSERT_NE(all.size() % 4, 0u);

      auto expect_class = [&](double rt, double dP, double G, double dG) {
        const std::string at = "r0 = " + std::to_string(r0) +
                               ", p = " + std::to_string(shape.p) +
                               ", rt = " + std::to_string(rt);
        if (std::find(collapsed.begin(), collapsed.end(), rt) !=
            collapsed.end())
          {
            EXPECT_EQ(dP, -inf) << at;
            EXPECT_TRUE(std::isfinite(G) && G > 0.) << at;
            EXPECT_TRUE(std::isfinite(dG) && dG < 0.) << at;
          }
        else if (rt >= r0)
          EXPECT_TRUE(dP == 0. && G == 0. && dG == 0.) << at;
        else if (!(rt >= 0.))
          EXPECT_TRUE(std::isnan(dP) && std::isnan(G) && std::isnan(dG)) << at;
        else
          {
            // finite: repulsive in compression, zero force at rest
            EXPECT_TRUE(std::isfinite(dP) && std::isfinite(G) &&
                        std::isfinite(dG))
              << at;
            if (rt < 1.)
              EXPECT_LT(dP, 0.) << at;
            EXPECT_GE(G, 0.) << at;
          }
      };

      auto run = [&](const std::vector<double> &rt) {
        const unsigned      n = rt.size();
        std::vector<double> dP(n), G(n), dG(n);
        pot.edge_terms_batch(rt.data(), n, dP.data(), G.data(), dG.data());
        for (unsigned e = 0; e < n; ++e)
          {
            double dPs, Gs, dGs;
            pot.edge_terms(rt[e], dPs, Gs, dGs);
            // dP = 0 at rest is a residue of terms of size c1: allow the
            // change of dP over one ulp of rt there
            const double floor =
              rt[e] == 1. ? pot.c1() * std::numeric_limits<double>::epsilon() :
                            0.;
            EXPECT_TRUE(same(dP[e], dPs, floor))
              << "dP, rt = " << rt[e] << ", lane " << e;
            EXPECT_TRUE(same(G[e], Gs))
              << "G, rt = " << rt[e] << ", lane " << e;
            EXPECT_TRUE(same(dG[e], dGs))
              << "dG, rt = " << rt[e] << ", lane " << e;
            expect_class(rt[e], dPs, Gs, dGs);
            expect_class(rt[e], dP[e], G[e], dG[e]);
          }
      };
      for (double rt : all) // 13: 8 lanes (AVX-512), 4 lanes and the tail
        run(std::vector<double>(13, rt));
      run(all);
    }
}
