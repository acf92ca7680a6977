// Potentials and calibration: derivatives against central differences,
// the stress-free reference, and the validation messages.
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
  NonlinearSW pot({12., 6., 1.05, 0.8});
  for (double rt : {0.97, 0.995, 1.0, 1.01, 1.03, 1.045, 1.049})
    {
      const double h  = std::min(1e-5, 1e-3 * (1.05 - rt) * (1.05 - rt));
      auto         P  = [&](double r) { return pot.pair(r).v; };
      auto         P1 = [&](double r) { return pot.pair(r).d1; };
      auto         G  = [&](double r) { return pot.radial(r).v; };
      auto         G1 = [&](double r) { return pot.radial(r).d1; };
      const auto   p  = pot.pair(rt);
      const auto   g  = pot.radial(rt);
      EXPECT_NEAR(p.d1,
                  central(P, rt, h),
                  1e-8 * (std::abs(p.d1) + 1e-3 * std::abs(p.d2)));
      EXPECT_NEAR(p.d2, central(P1, rt, h), 1e-5 * std::abs(p.d2) + 1e-8);
      EXPECT_NEAR(g.d1, central(G, rt, h), 1e-6 * std::abs(g.d1) + 1e-10);
      EXPECT_NEAR(g.d2, central(G1, rt, h), 1e-5 * std::abs(g.d2) + 1e-8);
      double dP, GG, dG;
      pot.edge_terms(rt, dP, GG, dG);
      EXPECT_NEAR(dP, p.d1, 1e-12 * (std::abs(p.d1) + 1.));
      EXPECT_NEAR(GG, g.v, 1e-14);
      EXPECT_NEAR(dG, g.d1, 1e-12 * (std::abs(g.d1) + 1.));
    }
  // beyond the cut-off everything vanishes
  const auto p = pot.pair(1.06);
  EXPECT_EQ(p.v, 0.);
  EXPECT_EQ(pot.radial(1.05).v, 0.);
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

TEST(Calibration, NonlinearMatchesEq22WithoutHugeExponentials)
{
  // r0 = 1.0114: exp(1/h0) = e^-87.7 would underflow A's definition in single
  // steps; a and b must be O(E V).
  NonlinearSW pot({12., 6., 1.0114, 0.8});
  double      a, b;
  pot.calibrate(50e9, 0.2, 1e-9, 4, a, b);
  EXPECT_NEAR(a, 2. * 1e-9 / (12. * pot.c1()) * 3. * 50e9 / 0.6, 1e-12 * a);
  EXPECT_NEAR(b, 45. * 50e9 * 0.2 * 1e-9 / (16. * 1.2 * 0.6 * 24.), 1e-12 * b);
  // the angle term vanishes at nu = 1/4 and softens above
  pot.calibrate(1., 0.25, 1., 4, a, b);
  EXPECT_EQ(b, 0.);
  pot.calibrate(1., 0.3, 1., 4, a, b);
  EXPECT_LT(b, 0.);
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
  // the vectorised pass (4 lanes + a scalar tail: 25 bonds) against the
  // scalar one, from compression (rt = 0.9) through tension, the cut-off and
  // beyond
  for (double r0 : {1.05, 1.0114})
    {
      NonlinearSW         pot({12., 6., r0, 0.8});
      std::vector<double> rt;
      for (int i = 0; i < 24; ++i)
        rt.push_back(0.9 + i * (r0 + 0.01 - 0.9) / 23.);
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
      for (double rt : all)
        run(std::vector<double>(5, rt));
      run(all);
    }
}
