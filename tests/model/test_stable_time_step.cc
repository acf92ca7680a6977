// The cell stiffness bound against the spectral norm of the exact Hessian of
// evaluate_cell (Jacobi eigenvalues), over cell shapes, states from rest to
// 1 % compression and past the cut-off, Poisson ratios on both sides of 1/4,
// both potentials; its growth in compression against P''; and the time step
// it gives against central differences on one free cell.
#include <clbc/model/cell_kernel.h>
#include <clbc/model/fracture_law.h>
#include <clbc/model/stable_time_step.h>
#include <clbc/model/stiffness_bounds.h>
#include <clbc/model/structured_lattice.h>

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <random>
#include <string>
#include <vector>

using namespace clbc::model;

namespace
{
  // Largest |eigenvalue| of the symmetric n x n A (row-major), by cyclic
  // Jacobi rotations.
  double
  spectral_norm(std::vector<double> A, const int n)
  {
    auto at = [&](int r, int c) -> double & { return A[n * r + c]; };
    for (int sweep = 0; sweep < 100; ++sweep)
      {
        double off = 0., diag = 0.;
        for (int r = 0; r < n; ++r)
          {
            diag += at(r, r) * at(r, r);
            for (int c = r + 1; c < n; ++c)
              off += at(r, c) * at(r, c);
          }
        if (off <= 1e-34 * diag || off == 0.)
          break;
        for (int p = 0; p < n; ++p)
          for (int q = p + 1; q < n; ++q)
            {
              if (at(p, q) == 0.)
                continue;
              const double theta = (at(q, q) - at(p, p)) / (2. * at(p, q));
              const double t =
                (theta >= 0. ? 1. : -1.) /
                (std::abs(theta) + std::sqrt(theta * theta + 1.));
              const double c = 1. / std::sqrt(t * t + 1.), s = t * c;
              for (int k = 0; k < n; ++k)
                {
                  const double akp = at(k, p), akq = at(k, q);
                  at(k, p) = c * akp - s * akq;
                  at(k, q) = s * akp + c * akq;
                }
              for (int k = 0; k < n; ++k)
                {
                  const double apk = at(p, k), aqk = at(q, k);
                  at(p, k) = c * apk - s * aqk;
                  at(q, k) = s * apk + c * aqk;
                }
            }
      }
    double m = 0.;
    for (int r = 0; r < n; ++r)
      m = std::max(m, std::abs(at(r, r)));
    return m;
  }

  struct Cell
  {
    std::string name;
    double      X[12], inv_l0[6], c0[12], a, b, volume;
  };

  template <class Pot>
  Cell
  make_cell(const Pot &pot, const std::string &name, const double *X, double nu)
  {
    Cell c;
    c.name = name;
    std::copy(X, X + 12, c.X);
    compute_reference_geometry(CellTopology::tetrahedron(), X, c.inv_l0, c.c0);
    c.volume = std::abs(tetrahedron_volume(X));
    // E = 50 GPa, the paper's fracture material: absolute magnitudes as in a
    // run (the ratios do not depend on E)
    pot.calibrate(50e9, nu, c.volume, 4, c.a, c.b);
    return c;
  }

  std::vector<std::pair<std::string, std::vector<double>>>
  reference_shapes()
  {
    std::vector<std::pair<std::string, std::vector<double>>> shapes;
    // millimetre cells, as in the paper's beams
    const double s      = 1e-3;
    auto         scaled = [&](std::vector<double> v) {
      for (double &x : v)
        x *= s;
      return v;
    };
    shapes.push_back({"irregular",
                      scaled({0.05,
                              -0.02,
                              0.01,
                              1.02,
                              0.03,
                              -0.04,
                              0.1,
                              0.97,
                              0.02,
                              -0.03,
                              0.05,
                              1.04})});
    const double r = 1. / (2. * std::sqrt(2.));
    shapes.push_back(
      {"regular", scaled({r, r, r, r, -r, -r, -r, r, -r, -r, -r, r})});
    shapes.push_back({"corner", scaled({0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1})});
    // flat: height 0.25 over a unit-ish base, angles near 0 and pi
    shapes.push_back(
      {"flat", scaled({0, 0, 0, 1, 0, 0, 0.4, 0.9, 0, 0.45, 0.3, 0.25})});
    std::mt19937                           rng(17);
    std::uniform_real_distribution<double> u(-0.25, 0.25);
    const double base[12] = {0, 0, 0, 1, 0, 0, 0.5, 0.87, 0, 0.5, 0.29, 0.82};
    for (int k = 0; k < 4; ++k)
      {
        std::vector<double> X(12);
        for (int m = 0; m < 12; ++m)
          X[m] = base[m] + u(rng);
        if (tetrahedron_volume(X.data()) < 0.03)
          {
            --k;
            continue;
          }
        shapes.push_back({"random" + std::to_string(k), scaled(X)});
      }
    return shapes;
  }

  // x = (I + H) X + noise * l (l = 1 mm, the cells' size)
  void
  deform(const double  *X,
         const double   H[9],
         const double   noise,
         const unsigned seed,
         double        *x)
  {
    std::mt19937                           rng(seed);
    std::uniform_real_distribution<double> u(-noise * 1e-3, noise * 1e-3);
    for (int p = 0; p < 4; ++p)
      for (int r = 0; r < 3; ++r)
        {
          x[3 * p + r] = X[3 * p + r] + u(rng);
          for (int c = 0; c < 3; ++c)
            x[3 * p + r] += H[3 * r + c] * X[3 * p + c];
        }
  }

  struct State
  {
    std::string name;
    double      H[9];
    double      noise;
    unsigned    seed;
  };

  // States scaled by delta = r0 - 1 (the strain at which bonds break) where
  // that is the natural scale; compressions in absolute strain.
  std::vector<State>
  states(const double delta)
  {
    std::vector<State> s;
    s.push_back({"rest", {}, 0., 0});
    for (double eps : {1e-4, 1e-3, 1e-2})
      s.push_back({"compression " + std::to_string(eps),
                   {0, 0, 0, 0, 0, 0, 0, 0, -eps},
                   0.,
                   0});
    s.push_back(
      {"hydrostatic 1e-3", {-1e-3, 0, 0, 0, -1e-3, 0, 0, 0, -1e-3}, 0., 0});
    for (double f : {0.5, 0.9, 0.99, 1.3})
      s.push_back({"tension " + std::to_string(f) + " delta",
                   {0, 0, 0, 0, 0, 0, 0, 0, f * delta},
                   0.,
                   0});
    s.push_back(
      {"shear", {0, 0.3 * delta, 0.5 * delta, 0, 0, 0, 0, 0, 0}, 0., 0});
    std::mt19937                           rng(29);
    std::uniform_real_distribution<double> u(-0.4 * delta, 0.4 * delta);
    for (unsigned k = 0; k < 8; ++k)
      {
        State r{"random " + std::to_string(k), {}, 0.3 * delta, 100 + k};
        for (double &h : r.H)
          h = u(rng);
        s.push_back(r);
      }
    return s;
  }

  template <class Pot>
  double
  exact_norm(const Pot &pot, const Cell &c, const double *x)
  {
    std::vector<double> H(144);
    evaluate_cell(pot,
                  CellTopology::tetrahedron(),
                  x,
                  c.inv_l0,
                  c.c0,
                  c.a,
                  c.b,
                  nullptr,
                  H.data());
    return spectral_norm(H, 12);
  }

  template <class Pot>
  double
  bound(const Pot &pot, const Cell &c, const double *x)
  {
    return cell_stiffness_bound(pot, x, c.inv_l0, c.c0, c.a, c.b);
  }

  // Ratio bound / exact per state, over all cells and Poisson ratios.
  struct Stats
  {
    double min = 1e300, max = 0.;
    void
    add(double r)
    {
      min = std::min(min, r);
      max = std::max(max, r);
    }
  };

  template <class Pot>
  void
  check_all(const Pot         &pot,
            const std::string &label,
            const double       delta,
            Stats             &rest,
            Stats             &all)
  {
    const auto shapes = reference_shapes();
    const auto st     = states(delta);
    for (const auto &s : st)
      {
        Stats ratio;
        for (double nu : {0.05, 0.2, 0.3})
          for (const auto &shape : shapes)
            {
              const Cell c =
                make_cell(pot, shape.first, shape.second.data(), nu);
              double x[12];
              deform(c.X, s.H, s.noise, s.seed, x);
              const double exact = exact_norm(pot, c, x);
              const double b     = bound(pot, c, x);
              ASSERT_TRUE(std::isfinite(b));
              EXPECT_GE(b, exact * (1. - 1e-12))
                << label << ", " << s.name << ", " << c.name << ", nu = " << nu;
              if (exact > 0.)
                {
                  ratio.add(b / exact);
                  all.add(b / exact);
                }
              if (s.name == "rest")
                rest.add(b / exact);
            }
        std::printf("  %-22s %-26s bound/exact %.3f .. %.3f\n",
                    label.c_str(),
                    s.name.c_str(),
                    ratio.min,
                    ratio.max);
      }
  }
} // namespace

TEST(StableTimeStep, JacobiSpectralNorm)
{
  // diag(3, -5, 1) rotated: norm 5
  const double        c = std::cos(0.3), s = std::sin(0.3);
  std::vector<double> A = {3 * c * c + -5 * s * s,
                           (3 + 5) * c * s,
                           0,
                           (3 + 5) * c * s,
                           3 * s * s - 5 * c * c,
                           0,
                           0,
                           0,
                           1};
  EXPECT_NEAR(spectral_norm(A, 3), 5., 1e-14);
}

// The bound holds in every state (the purpose), and is not far above the
// exact norm: at rest, where the explicit runs spend most of their time, at
// most 4 (measured 3.2: the regular tet at nu = 0.05, where the angle terms'
// block norms add up), and in all the states here at most 6 (measured 4.7).
TEST(StableTimeStep, BoundAboveExactNormNonlinear)
{
  Stats rest, all;
  for (double r0 : {1.0114, 1.05})
    {
      const NonlinearSW pot({12., 6., r0, 0.8});
      check_all(pot, "nonlinear r0=" + std::to_string(r0), r0 - 1., rest, all);
    }
  std::printf("  nonlinear: bound/exact at rest %.3f .. %.3f, in all states "
              "%.3f .. %.3f\n",
              rest.min,
              rest.max,
              all.min,
              all.max);
  EXPECT_LE(rest.max, 4.);
  EXPECT_LE(all.max, 6.);
}

TEST(StableTimeStep, BoundAboveExactNormLinear)
{
  Stats          rest, all;
  const LinearSW pot;
  check_all(pot, "linear", 0.0114, rest, all);
  check_all(pot, "linear, large", 0.1, rest, all);
  std::printf("  linear: bound/exact at rest %.3f .. %.3f, in all states "
              "%.3f .. %.3f\n",
              rest.min,
              rest.max,
              all.min,
              all.max);
  EXPECT_LE(rest.max, 4.);
  EXPECT_LE(all.max, 6.);
}

TEST(StableTimeStep, TetTablesMatchTopology)
{
  const CellTopology &topo = CellTopology::tetrahedron();
  for (int e = 0; e < 6; ++e)
    {
      EXPECT_EQ(internal::tet_edge_vertices[e][0], topo.edges()[e].first);
      EXPECT_EQ(internal::tet_edge_vertices[e][1], topo.edges()[e].second);
    }
  ASSERT_EQ(topo.angles().size(), 12u);
  for (int t = 0; t < 12; ++t)
    {
      const auto &A = topo.angles()[t];
      EXPECT_EQ(internal::tet_angle_vertices[t][0], A.vertex);
      EXPECT_EQ(internal::tet_angle_vertices[t][1], A.other[0]);
      EXPECT_EQ(internal::tet_angle_vertices[t][2], A.other[1]);
      EXPECT_EQ(internal::tet_angle_edges[t][0], A.edge[0]);
      EXPECT_EQ(internal::tet_angle_edges[t][1], A.edge[1]);
      const double s = (topo.edges()[A.edge[0]].first == A.vertex ? 1. : -1.) *
                       (topo.edges()[A.edge[1]].first == A.vertex ? 1. : -1.);
      EXPECT_EQ(internal::tet_angle_sign[t], s);
    }
}

TEST(StableTimeStep, FastBondCurvatureMatchesPotential)
{
  // integer exponents (powers by squaring) and non-integer ones (std::pow);
  // P' and P'' cancel near rt = 1 (P'(1) = 0), so they must agree to rounding
  // of the terms they sum, not of their value
  for (const NonlinearShape s : {NonlinearShape{12., 6., 1.0114, 0.8},
                                 NonlinearShape{12., 6., 1.05, 0.8},
                                 NonlinearShape{11.5, 5.5, 1.03, 1.1}})
    {
      const NonlinearSW                                   pot(s);
      const internal::BondCurvatureEvaluator<NonlinearSW> fast(pot);
      for (double rt : {0.5,
                        0.9,
                        0.99,
                        0.999,
                        1.,
                        1.0001,
                        1.01,
                        1.02,
                        s.r0 - 1e-4,
                        s.r0,
                        1.2})
        {
          const auto    bc = fast(rt, 1.);
          const Derivs2 P = pot.pair(rt), R = pot.radial(rt);
          double        scale1 = 0., scale2 = 0.;
          if (rt < s.r0)
            {
              const double ih = 1. / (rt - s.r0), ih2 = ih * ih;
              const double e  = std::exp(ih - 1. / (1. - s.r0));
              const double rp = pot.B() * std::pow(rt, -s.p),
                           rq = std::pow(rt, -s.q);
              const double f  = rp + rq, // before B rp - rq cancels
                f1            = (s.p * rp + s.q * rq) / rt,
                           f2 =
                             (s.p * (s.p + 1.) * rp + s.q * (s.q + 1.) * rq) /
                             (rt * rt);
              scale1 = e * (f1 + f * ih2);
              scale2 =
                e * (f2 + 2. * f1 * ih2 + f * ih2 * std::abs(ih2 + 2. * ih));
            }
          auto near = [](double x, double y, double scale) {
            return std::abs(x - y) <= 1e-14 * scale;
          };
          EXPECT_TRUE(near(bc.dP, P.d1, scale1)) << rt;
          EXPECT_TRUE(near(bc.d2P, P.d2, scale2)) << rt;
          EXPECT_TRUE(near(bc.G, R.v, std::abs(R.v))) << rt;
          EXPECT_TRUE(near(bc.dG, R.d1, std::abs(R.d1))) << rt;
          EXPECT_TRUE(near(bc.d2G, R.d2, std::abs(R.d2))) << rt;
          if (rt >= s.r0)
            {
              EXPECT_TRUE(bc.dP == 0. && bc.d2P == 0. && bc.G == 0. &&
                          bc.dG == 0. && bc.d2G == 0.);
            }
        }
    }
}

TEST(StableTimeStep, GrowthInCompressionFollowsPairCurvature)
{
  // Independent of the potential's code: P and G of paper Eq. 3 written out,
  // P'' by central differences.
  const double r0 = 1.0114, p = 12., q = 6., g = 0.8, h0 = 1. - r0;
  const double B = (1. / (h0 * h0) + q) / (1. / (h0 * h0) + p);
  auto         P = [&](double r) {
    return (B * std::pow(r, -p) - std::pow(r, -q)) *
           std::exp(1. / (r - r0) - 1. / h0);
  };
  auto d2P = [&](double r) {
    const double h = 1e-6;
    return (P(r + h) - 2. * P(r) + P(r - h)) / (h * h);
  };
  auto         G = [&](double r) { return std::exp(g / (r - r0) - g / h0); };
  const double pair_ratio  = d2P(0.999) / d2P(1.);
  const double angle_ratio = G(0.999) * G(0.999);
  std::printf("  0.1 %% compression, r0 = 1.0114: P'' x %.5g, G^2 x %.5g\n",
              pair_ratio,
              angle_ratio);
  EXPECT_GT(pair_ratio, 5e3); // the spec's "7e3x at 0.1 %"
  EXPECT_LT(pair_ratio, 1e4);

  const NonlinearSW pot({p, q, r0, g});
  for (const auto &shape : reference_shapes())
    for (double nu : {0.05, 0.2, 0.25})
      {
        const Cell c = make_cell(pot, shape.first, shape.second.data(), nu);
        double     x[12];
        for (int k = 0; k < 12; ++k)
          x[k] = 0.999 * c.X[k]; // hydrostatic: every rt = 0.999
        const double bound_ratio = bound(pot, c, x) / bound(pot, c, c.X);
        const double exact_ratio =
          exact_norm(pot, c, x) / exact_norm(pot, c, c.X);
        if (nu == 0.25)
          {
            // a pure pair lattice (b = 0): every block scales with P''
            // (|P'|/rt is 1e-4 of P'' here), so the bound and the exact norm
            // grow exactly by P''(0.999)/P''(1)
            EXPECT_NEAR(bound_ratio, pair_ratio, 1e-5 * pair_ratio)
              << shape.first;
            EXPECT_NEAR(exact_ratio, pair_ratio, 1e-3 * pair_ratio)
              << shape.first;
          }
        else
          {
            // b > 0: K = x P'' K_pair + x G^2 K_angle, both positive
            // semidefinite (the angles are unchanged: F = F' = 0), so the
            // norm grows by a factor between the two (the angle gradients
            // also scale by 1/0.999^2)
            for (double r : {bound_ratio, exact_ratio})
              {
                EXPECT_GT(r, pair_ratio * (1. - 1e-3)) << shape.first;
                EXPECT_LT(r, angle_ratio * 1.003) << shape.first;
              }
          }
        if (shape.first == "irregular")
          std::printf("  hydrostatic 0.1 %%, nu = %.2f: bound x %.4g, exact x "
                      "%.4g\n",
                      nu,
                      bound_ratio,
                      exact_ratio);
      }
  // uniaxial 0.1 %: bonds across the load are compressed less; the pure
  // pair lattice grows by P'' of its most compressed bond, within the
  // bound's looseness
  for (const auto &shape : reference_shapes())
    {
      const Cell   c = make_cell(pot, shape.first, shape.second.data(), 0.25);
      const double H[9] = {0, 0, 0, 0, 0, 0, 0, 0, -1e-3};
      double       x[12];
      deform(c.X, H, 0., 0, x);
      double rt_min = 1.;
      for (int e = 0; e < 6; ++e)
        {
          const int i = internal::tet_edge_vertices[e][0],
                    j = internal::tet_edge_vertices[e][1];
          double L2   = 0.;
          for (int k = 0; k < 3; ++k)
            L2 += (x[3 * j + k] - x[3 * i + k]) * (x[3 * j + k] - x[3 * i + k]);
          rt_min = std::min(rt_min, std::sqrt(L2) * c.inv_l0[e]);
        }
      const double expected = d2P(rt_min) / d2P(1.);
      const double ratio    = bound(pot, c, x) / bound(pot, c, c.X);
      std::printf("  uniaxial 0.1 %%, %-9s rt_min %.6f: P'' x %.4g, bound x "
                  "%.4g, exact x %.4g\n",
                  shape.first.c_str(),
                  rt_min,
                  expected,
                  ratio,
                  exact_norm(pot, c, x) / exact_norm(pot, c, c.X));
      EXPECT_GT(ratio, expected / 4.) << shape.first;
      EXPECT_LT(ratio, 4. * expected) << shape.first;
    }
}

TEST(StableTimeStep, DegenerateAndBrokenCells)
{
  constexpr double  inf = std::numeric_limits<double>::infinity();
  const NonlinearSW pot({12., 6., 1.0114, 0.8});
  const auto        shapes = reference_shapes();
  const Cell c = make_cell(pot, "irregular", shapes[0].second.data(), 0.2);
  double     x[12];
  // coincident particles, nearly coincident (rt^-12 overflows: inf, never
  // NaN), a NaN position
  std::copy(c.X, c.X + 12, x);
  std::copy(x, x + 3, x + 3);
  EXPECT_EQ(bound(pot, c, x), inf);
  x[3] += 1e-300;
  EXPECT_EQ(bound(pot, c, x), inf);
  std::copy(c.X, c.X + 12, x);
  x[5] = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(bound(pot, c, x), inf);
  const LinearSW lin;
  const Cell     cl = make_cell(lin, "irregular", shapes[0].second.data(), 0.2);
  std::copy(cl.X, cl.X + 12, x);
  std::copy(x, x + 3, x + 3);
  EXPECT_EQ(bound(lin, cl, x), inf);

  // every bond past the cut-off: no stiffness, no step limit
  for (int k = 0; k < 12; ++k)
    x[k] = 1.1 * c.X[k];
  EXPECT_EQ(bound(pot, c, x), 0.);
  EXPECT_EQ(critical_time_step(bound(pot, c, x), 1.), inf);

  // particle 3 torn off: its 3 bonds broken, the face 012 intact
  for (double nu : {0.05, 0.3})
    {
      const Cell cn = make_cell(pot, "irregular", shapes[0].second.data(), nu);
      const double H[9] = {2e-3, 0, 0, 0, -1e-3, 0, 0, 0, 1e-3};
      deform(cn.X, H, 0.5e-3, 3, x);
      x[11] += 0.1e-3;
      const double exact = exact_norm(pot, cn, x);
      EXPECT_GT(exact, 0.);
      EXPECT_GE(bound(pot, cn, x), exact * (1. - 1e-12));
      EXPECT_LT(bound(pot, cn, x), 4. * exact);
    }
}

TEST(StableTimeStep, PerronRootBoundsAboveSpectralRadius)
{
  std::mt19937                           rng(11);
  std::uniform_real_distribution<double> u(0., 1.);
  for (int trial = 0; trial < 500; ++trial)
    {
      double P[4][4], Q[4][4];
      for (int r = 0; r < 4; ++r)
        for (int c = r; c < 4; ++c)
          {
            P[r][c] = P[c][r] = std::pow(u(rng), 4.);
            Q[r][c] = Q[c][r] = u(rng) < 0.3 ? 0. : 1e20 * u(rng);
          }
      if (trial % 3 == 0) // a zero row: an isolated particle
        for (int k = 0; k < 4; ++k)
          P[1][k] = P[k][1] = 0.;
      std::vector<double> p(16), q(16);
      for (int k = 0; k < 16; ++k)
        {
          p[k] = P[k / 4][k % 4];
          q[k] = Q[k / 4][k % 4];
        }
      double rho_P, rho_Q;
      perron_root_bounds(P, Q, rho_P, rho_Q);
      EXPECT_GE(rho_P, spectral_norm(p, 4) * (1. - 1e-14));
      EXPECT_GE(rho_Q, spectral_norm(q, 4) * (1. - 1e-14));
    }
  double P[4][4] = {}, Q[4][4] = {};
  double rho_P, rho_Q;
  perron_root_bounds(P, Q, rho_P, rho_Q);
  EXPECT_EQ(rho_P, 0.);
  P[2][3] = P[3][2] = std::numeric_limits<double>::quiet_NaN();
  Q[0][0]           = std::numeric_limits<double>::infinity();
  perron_root_bounds(P, Q, rho_P, rho_Q);
  EXPECT_EQ(rho_P, std::numeric_limits<double>::infinity());
  EXPECT_EQ(rho_Q, std::numeric_limits<double>::infinity());

  // a particle held by nearly broken bonds: its row is ~1e-300 of the
  // others, so the power iterate underflows to 0 there; the bound falls back
  // to the max row sum (finite, and still above the spectral norm)
  double R[4][4] = {}, Z[4][4] = {};
  std::vector<double> r(16);
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j)
      R[i][j] = 1. + (i == j);
  R[0][3] = R[3][0] = 1e-300;
  R[3][3]           = 1e-300;
  for (int k = 0; k < 16; ++k)
    r[k] = R[k / 4][k % 4];
  perron_root_bounds(R, Z, rho_P, rho_Q);
  EXPECT_TRUE(std::isfinite(rho_P));
  EXPECT_GE(rho_P, spectral_norm(r, 4) * (1. - 1e-14));
  EXPECT_LE(rho_P, 4. + 1e-12); // the max row sum
  EXPECT_EQ(rho_Q, 0.);
}

TEST(StableTimeStep, CriticalTimeStep)
{
  constexpr double inf = std::numeric_limits<double>::infinity();
  EXPECT_DOUBLE_EQ(critical_time_step(4e6, 1e-6), 2. / std::sqrt(4e12));
  EXPECT_EQ(critical_time_step(0., 1.), inf);
  EXPECT_EQ(critical_time_step(-1., 1.), inf);
  EXPECT_EQ(critical_time_step(inf, 1.), 0.);
  EXPECT_EQ(critical_time_step(std::numeric_limits<double>::quiet_NaN(), 1.),
            0.);
}

TEST(StableTimeStep, CentralDifferencesOnOneFreeCell)
{
  // One free tet with its lumped mass m = rho V / 4 per particle: omega_max^2
  // = lambda_max(K) / m exactly, so central differences are stable just below
  // 2 / omega_max and blow up just above; the bound's step is below it.
  const NonlinearSW pot({12., 6., 1.0114, 0.8});
  const auto        shapes = reference_shapes();
  for (double nu : {0.05, 0.3})
    {
      const Cell   c = make_cell(pot, "irregular", shapes[0].second.data(), nu);
      const double m = 2400. * c.volume / 4.;
      const double dt_exact = 2. / std::sqrt(exact_norm(pot, c, c.X) / m);
      const double dt_bound = critical_time_step(bound(pot, c, c.X), m);
      std::printf(
        "  nu = %.2f: dt_exact %.4g s, dt from the bound %.4g s (%.3f)\n",
        nu,
        dt_exact,
        dt_bound,
        dt_bound / dt_exact);
      EXPECT_LE(dt_bound, dt_exact);
      EXPECT_GE(dt_bound, dt_exact / std::sqrt(4.));

      // largest displacement over n steps, from X + 1e-9 l noise at rest
      auto run = [&](double dt, int n) {
        std::mt19937                           rng(2);
        std::uniform_real_distribution<double> u(-1e-12, 1e-12);
        double x[12], x_old[12], g[12], u_max = 0.;
        for (int k = 0; k < 12; ++k)
          x[k] = x_old[k] = c.X[k] + u(rng);
        for (int step = 0; step < n; ++step)
          {
            evaluate_cell(pot,
                          CellTopology::tetrahedron(),
                          x,
                          c.inv_l0,
                          c.c0,
                          c.a,
                          c.b,
                          g,
                          nullptr);
            for (int k = 0; k < 12; ++k)
              {
                const double x_new = 2. * x[k] - x_old[k] - dt * dt * g[k] / m;
                x_old[k]           = x[k];
                x[k]               = x_new;
                u_max              = std::max(u_max, std::abs(x[k] - c.X[k]));
              }
          }
        return u_max;
      };
      EXPECT_LT(run(0.98 * dt_exact, 2000), 1e-10);
      EXPECT_LT(run(dt_bound, 2000), 1e-10);
      EXPECT_GT(run(1.02 * dt_exact, 500), 1e-9);
    }
}

// The stability watch's claim (solvers/stability_watch.h): from a state
// whose bound was checked, as long as no bond's reduced length has moved by
// more than delta, the cell's bound has grown at most by exp(S delta), S =
// compression_sensitivity(). Random cells, base states from 1 % compression
// to past the cut-off, random moves of the particles from 1e-6 to 2e-3 of the
// cell size.
namespace
{
  // the cell's 6 rt = L / l0 at x
  void
  stretches(const Cell &c, const double *x, double *rt)
  {
    for (int e = 0; e < 6; ++e)
      {
        const int i = internal::tet_edge_vertices[e][0],
                  j = internal::tet_edge_vertices[e][1];
        double    L2 = 0.;
        for (int k = 0; k < 3; ++k)
          L2 += (x[3 * j + k] - x[3 * i + k]) * (x[3 * j + k] - x[3 * i + k]);
        rt[e] = std::sqrt(L2) * c.inv_l0[e];
      }
  }
} // namespace

TEST(StableTimeStep, CompressionSensitivityBoundsTheGrowth)
{
  for (const double nu : {0.05, 0.2, 0.25, 0.3})
    {
      const NonlinearSW pot({12., 6., 1.0114, 0.8});
      const double      S = compression_sensitivity(pot);
      // G^2 = exp(2 gamma / (rt - r0) ...): 2 gamma / (r0 - 1)^2 = 1.2e4 at rest
      EXPECT_GT(S, 1.2e4);
      double worst = 0.; // largest ln(growth) / (S delta) seen
      std::mt19937 rng(41);
      for (const auto &shape : reference_shapes())
        {
          const Cell   c      = make_cell(pot, shape.first, shape.second.data(), nu);
          for (const auto &st : states(0.0114))
            {
              double x0[12];
              deform(c.X, st.H, st.noise, st.seed, x0);
              const double b0 = bound(pot, c, x0);
              if (!(b0 > 0.) || !std::isfinite(b0))
                continue;
              double rt0[6];
              stretches(c, x0, rt0);
              for (const double move : {1e-6, 1e-5, 1e-4, 5e-4, 2e-3})
                for (int trial = 0; trial < 20; ++trial)
                  {
                    std::uniform_real_distribution<double> u(-move * 1e-3,
                                                             move * 1e-3);
                    double x[12];
                    for (int k = 0; k < 12; ++k)
                      x[k] = x0[k] + u(rng);
                    // delta: the largest move of a bond's rt
                    double delta = 0., rt[6];
                    stretches(c, x, rt);
                    for (int e = 0; e < 6; ++e)
                      delta = std::max(delta, std::abs(rt0[e] - rt[e]));
                    const double growth = bound(pot, c, x) / b0;
                    if (growth <= 1.)
                      continue;
                    worst = std::max(worst, std::log(growth) / (S * delta));
                    EXPECT_LE(std::log(growth), S * delta)
                      << shape.first << ", " << st.name << ", nu " << nu
                      << ", move " << move << ", delta " << delta;
                  }
            }
        }
      std::printf("  nu = %.2f: S = %.4g, largest ln(growth) / (S delta) "
                  "%.3f\n",
                  nu,
                  S,
                  worst);
    }
}

// The batched bound over the cells of a lattice (stiffness_bounds.h) against
// the scalar one per cell: equal to round-off (libmvec's exp, contractions
// into FMA) in every state, the same +inf for cells with a degenerate or
// non-finite bond, and above the exact norm. Two material groups (the
// paper's law at nu = 0.2 and the 'fracture energy' law, whose bonds past
// the peak take the stretched pair terms, at nu = 0.3: b < 0).
namespace
{
  struct BatchLattice
  {
    std::vector<NonlinearSW> pots;
    TetLattice               lat;
  };

  BatchLattice
  batch_lattice(const int n, const bool two_groups)
  {
    const StructuredTetMesh  m(n, 0.15, 3);
    const NonlinearSW        paper({12., 6., 1.0114, 0.8});
    std::vector<NonlinearSW> pots = {paper};
    if (two_groups)
      pots.push_back(NonlinearSW(
        {12., 6., 1.0114, 0.8},
        stretch_for_fracture_energy(paper, 50e9, 0.3, 1000.)));
    const unsigned int  nc = m.cells.size() / 4;
    std::vector<double> a(nc), b(nc);
    std::vector<int>    group(nc, 0);
    for (unsigned int c = 0; c < nc; ++c)
      {
        double Xc[12];
        for (int v = 0; v < 4; ++v)
          for (int k = 0; k < 3; ++k)
            Xc[3 * v + k] = m.X[3 * m.cells[4 * c + v] + k];
        // groups in runs of varying length: blocks of one and of both
        group[c] = two_groups && (c / 37) % 3 == 1 ? 1 : 0;
        pots[group[c]].calibrate(50e9,
                                 group[c] == 0 ? 0.2 : 0.3,
                                 std::abs(tetrahedron_volume(Xc)),
                                 4,
                                 a[c],
                                 b[c]);
      }
    return {pots,
            TetLattice::build(m.X.size() / 3, m.X, m.cells, a, b, group)};
  }

  double
  scalar_bound(const BatchLattice &L, const unsigned int c, const double *x)
  {
    double xc[12], il[6];
    L.lat.gather_cell(c, x, xc, il);
    return cell_stiffness_bound(L.pots[L.lat.cell_group[c]],
                                xc,
                                il,
                                &L.lat.cell_c0[12 * c],
                                L.lat.cell_a[c],
                                L.lat.cell_b[c]);
  }

  // x = X (1 + eps along z, -eps/5 across) + noise (absolute, the cells are
  // of unit size)
  std::vector<double>
  batch_state(const std::vector<double> &X,
              const double               eps,
              const double               noise,
              const unsigned int         seed)
  {
    std::vector<double>                    x(X);
    std::mt19937                           rng(seed);
    std::uniform_real_distribution<double> u(-noise, noise);
    for (unsigned int i = 0; i < x.size(); ++i)
      x[i] = X[i] * (1. + (i % 3 == 2 ? eps : -0.2 * eps)) + u(rng);
    return x;
  }
} // namespace

TEST(StableTimeStep, BatchedBoundsEqualScalar)
{
  constexpr double inf = std::numeric_limits<double>::infinity();
  for (const bool two_groups : {false, true})
    {
      const BatchLattice L  = batch_lattice(6, two_groups);
      const unsigned int nc = L.lat.n_cells();
      StiffnessBoundScratch scratch;
      // rest, compression (to 1 %), tension to and past the peak and the
      // cut-off, and noise that mixes them within the lattice
      struct S
      {
        double eps, noise;
      };
      unsigned int seed = 5, n_broken = 0, n_post_peak = 0, n_compressed = 0;
      double       largest = 0.; // relative difference
      for (const S s : {S{0., 0.},
                        S{-1e-4, 0.},
                        S{-1e-3, 1e-5},
                        S{-1e-2, 1e-4},
                        S{5e-3, 1e-4},
                        S{1e-2, 1e-3},
                        S{0., 3e-3},
                        S{0., 1e-2},
                        S{2e-2, 1e-2}})
        {
          std::vector<double> x = batch_state(L.lat.X, s.eps, s.noise, ++seed);
          if (s.noise == 1e-2)
            {
              // not lengths: NaN and inf positions, coincident particles
              x[3 * 7 + 1]  = std::numeric_limits<double>::quiet_NaN();
              x[3 * 50]     = inf;
              x[3 * 90 + 2] = -inf;
              for (int k = 0; k < 3; ++k)
                x[3 * L.lat.cell_nodes[4 * 200 + 1] + k] =
                  x[3 * L.lat.cell_nodes[4 * 200] + k];
            }
          std::vector<double> batch(nc, -1.), rt(6 * nc, -1.);
          cell_stiffness_bounds(L.pots.data(),
                                L.lat,
                                x.data(),
                                nullptr,
                                nc,
                                batch.data(),
                                scratch,
                                rt.data());
          unsigned int n_inf = 0;
          for (unsigned int c = 0; c < nc; ++c)
            {
              const double b = scalar_bound(L, c, x.data());
              if (std::isnan(b) || b == inf)
                {
                  EXPECT_EQ(std::isnan(b), std::isnan(batch[c])) << c;
                  EXPECT_EQ(b == inf, batch[c] == inf) << c;
                  n_inf += b == inf;
                }
              else
                {
                  if (b > 0.)
                    largest = std::max(largest, std::abs(batch[c] - b) / b);
                  EXPECT_NEAR(batch[c], b, 1e-12 * std::abs(b))
                    << "cell " << c << ", eps " << s.eps << ", noise "
                    << s.noise;
                }
              double r[6];
              L.lat.cell_stretches(c, x.data(), r);
              for (int e = 0; e < 6; ++e)
                {
                  if (std::isfinite(r[e]))
                    {
                      EXPECT_NEAR(rt[6 * c + e], r[e], 1e-15 * r[e]);
                    }
                  else
                    {
                      EXPECT_EQ(std::isnan(rt[6 * c + e]), std::isnan(r[e]));
                    }
                  const double cut =
                    L.pots[L.lat.cell_group[c]].cutoff(
                      L.lat.edge_inv_l0[L.lat.cell_edges[6 * c + e]]);
                  n_broken += r[e] >= cut;
                  n_post_peak += r[e] < cut && r[e] > 1.005;
                  n_compressed += r[e] < 0.999;
                }
            }
          if (s.noise == 1e-2)
            {
              EXPECT_GT(n_inf, 0u);
            }
          else
            {
              EXPECT_EQ(n_inf, 0u);
            }
        }
      std::printf("  %s: batched / scalar - 1 at most %.2g; cell-edges broken "
                  "%u, past rt = 1.005 %u, compressed past 0.1 %% %u\n",
                  two_groups ? "two groups" : "one group",
                  largest,
                  n_broken,
                  n_post_peak,
                  n_compressed);
      // the states reached what they were meant to
      EXPECT_GT(n_broken, 100u);
      EXPECT_GT(n_post_peak, 100u);
      EXPECT_GT(n_compressed, 100u);

      // a list of cells (rechecks): any order, a partial last batch; the
      // others untouched
      const std::vector<double> x = batch_state(L.lat.X, -2e-3, 1e-3, 77);
      for (const unsigned int n_list : {1u, 5u, 13u, 70u, 200u})
        {
          std::vector<unsigned int> list;
          for (unsigned int k = 0; k < n_list; ++k)
            list.push_back((k * 389 + 11) % nc);
          std::vector<double> batch(nc, -1.);
          cell_stiffness_bounds(L.pots.data(),
                                L.lat,
                                x.data(),
                                list.data(),
                                n_list,
                                batch.data(),
                                scratch);
          std::vector<bool> listed(nc, false);
          for (const unsigned int c : list)
            {
              listed[c]      = true;
              const double b = scalar_bound(L, c, x.data());
              EXPECT_NEAR(batch[c], b, 1e-12 * b) << c;
            }
          for (unsigned int c = 0; c < nc; ++c)
            if (!listed[c])
              {
                EXPECT_EQ(batch[c], -1.);
              }
        }
    }
}

TEST(StableTimeStep, BatchedBoundsAboveExactNorm)
{
  const BatchLattice L  = batch_lattice(3, true);
  const unsigned int nc = L.lat.n_cells();
  StiffnessBoundScratch scratch;
  std::vector<double>   H(144), batch(nc);
  unsigned int          seed = 9;
  for (const double eps : {0., -1e-3, -5e-3, 5e-3, 1.2e-2})
    for (const double noise : {0., 1e-3, 4e-3})
      {
        const std::vector<double> x = batch_state(L.lat.X, eps, noise, ++seed);
        cell_stiffness_bounds(L.pots.data(),
                              L.lat,
                              x.data(),
                              nullptr,
                              nc,
                              batch.data(),
                              scratch);
        for (unsigned int c = 0; c < nc; ++c)
          {
            evaluate_tet(L.pots[L.lat.cell_group[c]],
                         L.lat,
                         c,
                         x.data(),
                         nullptr,
                         H.data());
            const double exact = spectral_norm(H, 12);
            EXPECT_GE(batch[c], exact * (1. - 1e-12))
              << "cell " << c << ", eps " << eps << ", noise " << noise;
          }
      }
}

// detached_bonds() (stiffness_bounds.h), the watch's bonds that need no
// window: (1) against its definition read off the angles instead of the
// faces: bond K is free when it is past both cut-offs and every angle whose
// opposite edge it is (vertex i, arms to j and k, K = (j, k)) has an arm past
// r0; over all 3^6 patterns of intact, past r0 only, and past both cut-offs.
// (2) The bound is unchanged, to round-off, as a cell torn in two moves its
// pieces apart (three bonds against one vertex, four between two pairs),
// for both potentials' laws past the peak; and a bond broken alone is not
// free.
TEST(StableTimeStep, DetachedBondsLeaveTheBoundUnchanged)
{
  const double r0 = 1.0114;
  {
    const double cut[6] = {1.05, 1.05, 1.0114, 1.05, 1.0114, 1.02};
    const double rts[3] = {1.0, 1.03, 1.06}; // intact, past r0, past both
    unsigned int n_free = 0;
    for (int pattern = 0; pattern < 729; ++pattern)
      {
        double rt[6];
        for (int j = 0, p = pattern; j < 6; ++j, p /= 3)
          rt[j] = rts[p % 3];
        const auto   no_G          = [&](int e) { return rt[e] >= r0; };
        unsigned int expected_free = 0, no_G_mask = 0;
        for (int e = 0; e < 6; ++e)
          no_G_mask |= (no_G(e) ? 1u : 0u) << e;
        for (int K = 0; K < 6; ++K)
          {
            if (!(rt[K] >= r0 && rt[K] >= cut[K]))
              continue;
            bool free = true;
            for (const auto &angle : internal::tet_angle_vertices)
              {
                const int  i = angle[0], j = angle[1], k = angle[2];
                const auto edge = [](int a, int b) {
                  for (int e = 0; e < 6; ++e)
                    if ((internal::tet_edge_vertices[e][0] == std::min(a, b)) &&
                        (internal::tet_edge_vertices[e][1] == std::max(a, b)))
                      return e;
                  return -1;
                };
                if (edge(j, k) == K && !no_G(edge(i, j)) && !no_G(edge(i, k)))
                  free = false;
              }
            if (free)
              expected_free |= 1u << K;
          }
        const DetachedBonds d = detached_bonds(rt, cut, r0);
        EXPECT_EQ(d.free, expected_free) << "pattern " << pattern;
        EXPECT_EQ(d.held, expected_free != 0 ? no_G_mask & ~expected_free : 0u)
          << "pattern " << pattern;
        n_free += expected_free != 0;
      }
    EXPECT_GT(n_free, 100u); // the patterns reach the rule
  }

  const NonlinearSW paper({12., 6., r0, 0.8});
  const auto        shapes = reference_shapes();
  for (const double nu : {0.05, 0.3})
    for (const bool stretched : {false, true})
      {
        const NonlinearSW pot =
          stretched ?
            NonlinearSW({12., 6., r0, 0.8},
                        stretch_for_fracture_energy(paper, 50e9, nu, 1000.)) :
            paper;
        const Cell c = make_cell(pot, "irregular", shapes[0].second.data(), nu);
        double     cut[6];
        for (int e = 0; e < 6; ++e)
          cut[e] = std::max(pot.cutoff(c.inv_l0[e]), r0);
        const double H[9] = {1e-4, 0, 0, 0, -2e-4, 0, 0, 0, 1e-4};
        double       x0[12];
        deform(c.X, H, 1e-4, 7, x0);
        const std::string what =
          std::string(stretched ? "stretched" : "paper") + " law, nu " +
          std::to_string(nu);

        // vertex 3 torn off along d, then moved on around the others
        const auto torn_vertex = [&](const double *d, double *x) {
          std::copy(x0, x0 + 12, x);
          for (int k = 0; k < 3; ++k)
            x[9 + k] += d[k];
        };
        // vertices 2 and 3 torn off together, turned by phi about z
        const auto torn_pair = [&](const double *d,
                                   const double  phi,
                                   double       *x) {
          std::copy(x0, x0 + 12, x);
          double m[3];
          for (int k = 0; k < 3; ++k)
            m[k] = 0.5 * (x0[6 + k] + x0[9 + k]);
          for (int v = 2; v < 4; ++v)
            {
              const double px = x0[3 * v] - m[0], py = x0[3 * v + 1] - m[1];
              x[3 * v] = m[0] + std::cos(phi) * px - std::sin(phi) * py + d[0];
              x[3 * v + 1] =
                m[1] + std::sin(phi) * px + std::cos(phi) * py + d[1];
              x[3 * v + 2] = x0[3 * v + 2] + d[2];
            }
        };
        // far enough for the law's longest cut-off (with a post-peak
        // stretch, several times the cell size on millimetre cells)
        const double cut_max = *std::max_element(cut, cut + 6);
        const double s       = 1e-3 * std::max(1., 2. * (cut_max - 1.));
        std::printf("  %s: cut-offs up to %.3g\n", what.c_str(), cut_max);
        const double moves[4][3] = {{0.3 * s, 0.2 * s, 0.9 * s},
                                    {-0.4 * s, 0.5 * s, 1.2 * s},
                                    {0.1 * s, -0.3 * s, 0.7 * s},
                                    {0.6 * s, 0.6 * s, 2.0 * s}};
        for (int split = 0; split < 2; ++split)
          {
            const unsigned int expected = split == 0 ? 0b110100u : 0b011110u;
            double             b_first  = 0.;
            for (int m = 0; m < 4; ++m)
              {
                double x[12], rt[6];
                if (split == 0)
                  torn_vertex(moves[m], x);
                else
                  {
                    // away from vertices 0 and 1 (up and along y)
                    const double d[3] = {0.05 * m * s,
                                         (0.5 + 0.2 * m) * s,
                                         (0.5 + 0.3 * m) * s};
                    torn_pair(d, 0.05 * m, x);
                  }
                stretches(c, x, rt);
                const DetachedBonds d = detached_bonds(rt, cut, r0);
                ASSERT_EQ(d.free, expected) << what << ", split " << split;
                EXPECT_EQ(d.held, 0u);
                const double b = bound(pot, c, x);
                EXPECT_GT(b, 0.) << what; // the intact face or bonds remain
                if (m == 0)
                  b_first = b;
                // the torn vertex moves alone: the same terms to the bit;
                // the pair turns, so the rt of (2, 3) comes out of other
                // coordinates: a few ulp (1e-15) times the pair term's
                // log-slope, at most S = 4.5e4
                EXPECT_NEAR(b, b_first, (split == 0 ? 1e-13 : 1e-10) * b_first)
                  << what << ", split " << split << ", move " << m;
              }
          }

        // bond (0, 1) alone past the paper's cut-off (vertex 1 moved along
        // it by 1.5 and 2 %): its faces' other bonds are intact, so it is
        // not free (the stretched law's cut-off is further)
        if (!stretched)
          for (const double reach : {0.015, 0.02})
            {
              double x[12], rt[6];
              std::copy(x0, x0 + 12, x);
              for (int k = 0; k < 3; ++k)
                x[3 + k] += reach * (x0[3 + k] - x0[k]);
              stretches(c, x, rt);
              ASSERT_GE(rt[0], cut[0]);
              for (int e = 1; e < 6; ++e)
                ASSERT_LT(rt[e], r0) << e;
              EXPECT_EQ(detached_bonds(rt, cut, r0).free, 0u) << what;
            }
      }
}

// The same claim on the bound itself, bond by bond: turning vertex q of bond
// K = (p, q) about the axis through the two other vertices changes the
// length of K alone. Over random states with bonds past the cut-offs (the
// paper's law and two fracture-energy laws, whose bonds between r0 and their
// pair cut-off make held bonds), the bound must not move when K is free (to
// round-off of the other lengths times the factors' log-slope: 1e-9), and,
// on the paper's law, it must move for bonds past both cut-offs that are not
// free (the faces' condition is needed: about half of them move it).
TEST(StableTimeStep, DetachedBondsUnderHingeTurns)
{
  const double      r0 = 1.0114;
  const NonlinearSW paper({12., 6., r0, 0.8});
  const auto        shapes = reference_shapes();
  const auto        turn   = [](double *x, int q, int o0, int o1, double phi) {
    double a[3], p[3], n = 0.;
    for (int k = 0; k < 3; ++k)
      a[k] = x[3 * o1 + k] - x[3 * o0 + k], n += a[k] * a[k];
    for (int k = 0; k < 3; ++k)
      a[k] /= std::sqrt(n), p[k] = x[3 * q + k] - x[3 * o0 + k];
    const double ap    = a[0] * p[0] + a[1] * p[1] + a[2] * p[2];
    const double ax[3] = {a[1] * p[2] - a[2] * p[1],
                          a[2] * p[0] - a[0] * p[2],
                          a[0] * p[1] - a[1] * p[0]};
    for (int k = 0; k < 3; ++k)
      x[3 * q + k] = x[3 * o0 + k] + p[k] * std::cos(phi) +
                     ax[k] * std::sin(phi) + a[k] * ap * (1. - std::cos(phi));
  };
  for (const double G_F : {0., 100., 1000.})
    {
      const NonlinearSW pot =
        G_F == 0. ?
          paper :
          NonlinearSW({12., 6., r0, 0.8},
                      stretch_for_fracture_energy(paper, 50e9, 0.2, G_F));
      for (const double nu : {0.05, 0.3})
        {
          const Cell c =
            make_cell(pot, "irregular", shapes[0].second.data(), nu);
          double cut[6];
          for (int e = 0; e < 6; ++e)
            cut[e] = std::max(pot.cutoff(c.inv_l0[e]), r0);
          std::mt19937                           rng(11);
          std::normal_distribution<double>       N(0., 1.);
          std::uniform_real_distribution<double> U(0., 1.);
          unsigned int n_free = 0, n_held = 0, n_not_free = 0, n_moved = 0;
          for (int it = 0; it < 4000; ++it)
            {
              double x[12], rt[6];
              for (int v = 0; v < 4; ++v)
                {
                  const double size =
                    U(rng) < 0.5 ? 1e-3 * (0.002 + 0.05 * U(rng)) :
                                   1e-3 * (cut[0] - 1.) * (0.3 + 1.5 * U(rng));
                  for (int k = 0; k < 3; ++k)
                    x[3 * v + k] = c.X[3 * v + k] + size * N(rng);
                }
              stretches(c, x, rt);
              const DetachedBonds d  = detached_bonds(rt, cut, r0);
              const double        b0 = bound(pot, c, x);
              n_held += d.held != 0;
              for (int K = 0; K < 6; ++K)
                {
                  if (!(rt[K] >= r0 && rt[K] >= cut[K]))
                    continue;
                  const int p = internal::tet_edge_vertices[K][0],
                            q = internal::tet_edge_vertices[K][1];
                  int o[2], n_o = 0;
                  for (int v = 0; v < 4; ++v)
                    if (v != p && v != q)
                      o[n_o++] = v;
                  const bool free  = (d.free >> K) & 1u;
                  bool       moved = false;
                  for (const double phi : {0.05, 0.2, -0.1, 0.5})
                    {
                      double y[12], rt_y[6];
                      std::copy(x, x + 12, y);
                      turn(y, q, o[0], o[1], phi);
                      stretches(c, y, rt_y);
                      if (!(rt_y[K] >= cut[K]))
                        continue;
                      for (int e = 0; e < 6; ++e)
                        if (e != K)
                          ASSERT_NEAR(rt_y[e], rt[e], 1e-12);
                      const double b = bound(pot, c, y);
                      if (free)
                        {
                          ++n_free;
                          EXPECT_NEAR(b, b0, 1e-9 * b0)
                            << "G_F " << G_F << ", nu " << nu << ", bond " << K
                            << ", free " << d.free << ", held " << d.held;
                        }
                      else
                        moved |= std::abs(b - b0) > 1e-6 * b0;
                    }
                  if (!free)
                    ++n_not_free, n_moved += moved;
                }
            }
          std::printf("  G_F %g, nu %.2f: %u turns of free bonds, %u states "
                      "with held bonds, %u of %u bonds past both cut-offs "
                      "and not free moved the bound\n",
                      G_F,
                      nu,
                      n_free,
                      n_held,
                      n_moved,
                      n_not_free);
          EXPECT_GT(n_free, 100u);
          EXPECT_GT(n_held, 100u);
          // (the stretched laws' cut-offs, 4-23 cell sizes, leave no bond
          // past them whose faces are intact in these states)
          if (G_F == 0.)
            EXPECT_GT(n_moved, 1000u);
        }
    }
}

// The watch's windows in tension (window_log_headroom_cap, theory §8): a
// cell stretched toward the cut-off and then shortened within its window
// must stay below the allowed bound. The step is the one the cell at rest
// allows at 'Safety factor' 0.9; the window +- min(ln(h), cap) / S. Uniform
// stretches from 1.0005 to 1.0113 of the reference (and with noise), each
// shortened uniformly to the lower ends of its windows and moved at random
// inside them, three shapes, nu = 0.05, 0.2, 0.3. With the cap no state
// passes the limit (nor with 8 times the cap: the margin); without it (the
// windows before 2026-12-21) the shortened cells reach far past it.
TEST(StableTimeStep, WindowInTensionHoldsTheBound)
{
  const NonlinearSW pot({12., 6., 1.0114, 0.8});
  const double      S      = compression_sensitivity(pot);
  const auto        shapes = reference_shapes();
  struct Result
  {
    unsigned int n_moves = 0, n_above = 0;
    double       worst = 0.; // largest bound / allowed seen
  };
  const auto run = [&](const double cap) {
    Result r;
    for (const double nu : {0.05, 0.2, 0.3})
      for (const auto &shape : shapes)
        {
          const Cell   c = make_cell(pot, shape.first, shape.second.data(), nu);
          const double allowed = bound(pot, c, c.X) / (0.9 * 0.9);
          std::mt19937 rng(3);
          std::uniform_real_distribution<double> n1(-1., 1.);
          for (const double s : {1.0005,
                                 1.002,
                                 1.005,
                                 1.008,
                                 1.009,
                                 1.0095,
                                 1.010,
                                 1.0105,
                                 1.011,
                                 1.0113})
            for (int variant = 0; variant < 4; ++variant)
              {
                double x0[12];
                for (int k = 0; k < 12; ++k)
                  x0[k] = c.X[k] * s + (variant == 0 ? 0. : 2e-7 * n1(rng));
                const double b0 = bound(pot, c, x0);
                if (!(b0 < allowed))
                  continue;
                // as the solver: ln(allowed / 0) = inf for an underflow
                const double delta = std::min(std::log(allowed / b0), cap) / S;
                double       rt0[6];
                stretches(c, x0, rt0);
                const auto check = [&](const double *x) {
                  double rt[6];
                  stretches(c, x, rt);
                  for (int e = 0; e < 6; ++e)
                    if (!(std::abs(rt[e] - rt0[e]) <= delta))
                      return;
                  const double b = bound(pot, c, x) / allowed;
                  ++r.n_moves;
                  r.n_above += !(b <= 1.);
                  r.worst = std::max(r.worst, b);
                };
                // shortened uniformly to the lower ends (into compression
                // where the window reaches past the reference)
                double x[12], lambda = 0.;
                for (int e = 0; e < 6; ++e)
                  lambda =
                    std::max(lambda, (rt0[e] - delta) / rt0[e] * (1. + 1e-12));
                for (int k = 0; k < 12; ++k)
                  x[k] = x0[k] * lambda;
                check(x);
                for (int trial = 0; trial < 40; ++trial)
                  {
                    const double f =
                      std::uniform_real_distribution<double>(0.2, 1.)(rng);
                    for (int k = 0; k < 12; ++k)
                      x[k] = x0[k] * (1. - f * (1. - lambda)) +
                             0.3 * f * std::min(delta, 0.02) * 1e-3 * n1(rng);
                    check(x);
                  }
              }
        }
    return r;
  };
  const Result capped = run(window_log_headroom_cap);
  const Result margin = run(8. * window_log_headroom_cap);
  const Result old    = run(std::numeric_limits<double>::infinity());
  std::printf("  moves inside the windows, above the limit, largest bound / "
              "limit: cap %g: %u, %u, %.3g; 8 x cap: %u, %u, %.3g; no cap: "
              "%u, %u, %.3g\n",
              window_log_headroom_cap,
              capped.n_moves,
              capped.n_above,
              capped.worst,
              margin.n_moves,
              margin.n_above,
              margin.worst,
              old.n_moves,
              old.n_above,
              old.worst);
  EXPECT_GT(capped.n_moves, 1000u);
  EXPECT_EQ(capped.n_above, 0u);
  EXPECT_EQ(margin.n_above, 0u);
  EXPECT_GT(old.worst, 1e3);
}
