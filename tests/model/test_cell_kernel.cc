// The generic cell kernel: energy, gradient and exact Hessian of a tetrahedron
// (N = 4) and of an 8-particle hexahedral cell, against fourth-order central
// differences at random deformed states (stretched, compressed, near and beyond
// the cut-off), and the Hessian at rest against its closed form (spec §4).
#include <clbc/model/cell_kernel.h>

#include <gtest/gtest.h>

#include <random>

using namespace clbc::model;

namespace
{
  struct Cell
  {
    int                 N;
    std::vector<double> X, inv_l0, c0;
    double              a, b;
  };

  template <class Pot>
  Cell
  make_cell(const Pot &pot, const std::vector<double> &X, double nu)
  {
    Cell c;
    c.N = X.size() / 3;
    CellTopology topo(c.N);
    c.X = X;
    c.inv_l0.resize(topo.edges().size());
    c.c0.resize(topo.angles().size());
    compute_reference_geometry(topo, X.data(), c.inv_l0.data(), c.c0.data());
    pot.calibrate(1., nu, 1., c.N, c.a, c.b);
    return c;
  }

  std::vector<double>
  tet_reference()
  {
    return {
      0.05, -0.02, 0.01, 1.02, 0.03, -0.04, 0.1, 0.97, 0.02, -0.03, 0.05, 1.04};
  }

  std::vector<double>
  hex_reference()
  {
    std::vector<double>                    X;
    std::mt19937                           rng(7);
    std::uniform_real_distribution<double> noise(-0.05, 0.05);
    for (int k = 0; k < 2; ++k)
      for (int j = 0; j < 2; ++j)
        for (int i = 0; i < 2; ++i)
          for (double v : {double(i), double(j), double(k)})
            X.push_back(v + noise(rng));
    return X;
  }

  // x = (I + H) X + noise
  std::vector<double>
  deform(const std::vector<double> &X,
         const double               H[9],
         double                     noise,
         unsigned                   seed)
  {
    std::mt19937                           rng(seed);
    std::uniform_real_distribution<double> u(-noise, noise);
    std::vector<double>                    x(X.size());
    for (unsigned p = 0; p < X.size() / 3; ++p)
      for (int r = 0; r < 3; ++r)
        {
          x[3 * p + r] = X[3 * p + r] + u(rng);
          for (int c = 0; c < 3; ++c)
            x[3 * p + r] += H[3 * r + c] * X[3 * p + c];
        }
    return x;
  }

  template <class F>
  double
  d4(F f, std::vector<double> &x, int k, double h)
  {
    const double x0 = x[k];
    double       v[4];
    const double s[4] = {2., 1., -1., -2.};
    for (int m = 0; m < 4; ++m)
      {
        x[k] = x0 + s[m] * h;
        v[m] = f(x);
      }
    x[k] = x0;
    return (-v[0] + 8. * v[1] - 8. * v[2] + v[3]) / (12. * h);
  }

  // Checks gradient against d(energy) and Hessian against d(gradient);
  // returns the largest relative mismatch of either.
  template <class Pot>
  double
  fd_mismatch(const Pot &pot, const Cell &cell, std::vector<double> x)
  {
    const CellTopology  topo(cell.N);
    const int           n = 3 * cell.N;
    std::vector<double> g(n), H(n * n), gp(n);
    // the kernel at positions y, with the cell's constants
    auto eval = [&](const std::vector<double> &y, double *grad, double *hess) {
      return evaluate_cell(pot,
                           topo,
                           y.data(),
                           cell.inv_l0.data(),
                           cell.c0.data(),
                           cell.a,
                           cell.b,
                           grad,
                           hess);
    };
    // the energy returned with and without derivatives is the same
    const double W  = eval(x, nullptr, nullptr).energy;
    const double W2 = eval(x, g.data(), H.data()).energy;
    EXPECT_EQ(W, W2);
    auto energy = [&](std::vector<double> &y) {
      return eval(y, nullptr, nullptr).energy;
    };
    const double h     = 2e-6;
    double       g_max = 0., H_max = 0., g_err = 0., H_err = 0.;
    for (int k = 0; k < n; ++k)
      {
        g_max = std::max(g_max, std::abs(g[k]));
        g_err = std::max(g_err, std::abs(d4(energy, x, k, h) - g[k]));
        for (int m = 0; m < n; ++m)
          {
            auto grad_m = [&](std::vector<double> &y) {
              eval(y, gp.data(), nullptr);
              return gp[m];
            };
            H_max = std::max(H_max, std::abs(H[n * k + m]));
            H_err =
              std::max(H_err, std::abs(d4(grad_m, x, k, h) - H[n * m + k]));
            EXPECT_NEAR(H[n * k + m],
                        H[n * m + k],
                        1e-12 * (std::abs(H[n * k + m]) + 1e-300) +
                          1e-14 * H_max);
          }
      }
    return std::max(g_err / std::max(g_max, 1e-300),
                    H_err / std::max(H_max, 1e-300));
  }

  struct State
  {
    const char *name;
    double      H[9];
    double      noise;
  };

  const State states[] = {
    {"stretched",
     {0.006, 0.002, -0.001, 0.001, -0.003, 0.002, 0.0, 0.001, 0.008},
     0.004},
    {"compressed",
     {-0.02, 0.003, 0., 0.001, -0.015, 0.002, 0., -0.002, -0.01},
     0.004},
    {"near cut-off",
     {0.036, 0.001, 0., 0.001, 0.034, 0.002, 0., 0.001, 0.035},
     0.002},
    {"sheared", {0., 0.03, 0., 0.02, 0., 0.01, 0.01, 0., 0.}, 0.003},
  };
} // namespace

class CellKernel : public ::testing::TestWithParam<int>
{};

TEST_P(CellKernel, NonlinearDerivativesMatchFiniteDifferences)
{
  const auto        X = GetParam() == 4 ? tet_reference() : hex_reference();
  const NonlinearSW pot({12., 6., 1.05, 0.8});
  for (double nu : {0.1, 0.3})
    {
      const Cell cell = make_cell(pot, X, nu);
      unsigned   seed = 1;
      for (const auto &s : states)
        EXPECT_LT(fd_mismatch(pot, cell, deform(X, s.H, s.noise, seed++)), 1e-6)
          << s.name << " nu = " << nu;
    }
}

TEST_P(CellKernel, NonlinearBeyondCutOff)
{
  // particle 1 pulled away: its bonds pass the cut-off and carry nothing
  auto              X = GetParam() == 4 ? tet_reference() : hex_reference();
  const NonlinearSW pot({12., 6., 1.05, 0.8});
  const Cell        cell = make_cell(pot, X, 0.2);
  const double      H[9] = {0.01, 0, 0, 0, 0.005, 0, 0, 0, -0.004};
  auto              x    = deform(X, H, 0.003, 11);
  x[3] += 0.4;
  x[4] += 0.2;
  const CellTopology topo(cell.N);
  const auto         d = evaluate_cell(pot,
                               topo,
                               x.data(),
                               cell.inv_l0.data(),
                               cell.c0.data(),
                               cell.a,
                               cell.b,
                               nullptr,
                               nullptr);
  EXPECT_GE(d.n_broken, 2);
  EXPECT_GT(d.max_stretch, 1.05);
  EXPECT_LT(fd_mismatch(pot, cell, x), 1e-6);
}

TEST_P(CellKernel, LinearDerivativesMatchFiniteDifferences)
{
  const auto     X = GetParam() == 4 ? tet_reference() : hex_reference();
  const LinearSW pot;
  const Cell     cell = make_cell(pot, X, 0.15);
  unsigned       seed = 3;
  for (const auto &s : states)
    EXPECT_LT(fd_mismatch(pot, cell, deform(X, s.H, s.noise, seed++)), 1e-6)
      << s.name;
}

TEST_P(CellKernel, StressFreeReferenceAndClosedFormK0)
{
  // At rest: zero gradient, and K0 = sum_e Phi2''(1) g g^T + sum_angles
  // d2Phi3/dtheta2 G G^T with g = d rt/dx and G = d theta/dx (spec §4).
  const auto          X = GetParam() == 4 ? tet_reference() : hex_reference();
  const NonlinearSW   pot({12., 6., 1.05, 0.8});
  const Cell          cell = make_cell(pot, X, 0.1);
  const CellTopology  topo(cell.N);
  const int           n = 3 * cell.N;
  std::vector<double> g(n), H(n * n), K0(n * n, 0.);
  evaluate_cell(pot,
                topo,
                X.data(),
                cell.inv_l0.data(),
                cell.c0.data(),
                cell.a,
                cell.b,
                g.data(),
                H.data());
  double H_max = 0.;
  for (double v : H)
    H_max = std::max(H_max, std::abs(v));
  for (double v : g)
    EXPECT_LT(std::abs(v), 1e-10 * H_max);

  auto vec = [&](int i, int j, int k) { return X[3 * j + k] - X[3 * i + k]; };
  for (unsigned e = 0; e < topo.edges().size(); ++e)
    {
      const int           i = topo.edges()[e].first, j = topo.edges()[e].second;
      std::vector<double> gr(n, 0.);
      for (int k = 0; k < 3; ++k)
        {
          const double u = vec(i, j, k) * cell.inv_l0[e];
          gr[3 * j + k]  = u * cell.inv_l0[e];
          gr[3 * i + k]  = -u * cell.inv_l0[e];
        }
      for (int p = 0; p < n; ++p)
        for (int q = 0; q < n; ++q)
          K0[n * p + q] += cell.a * pot.c1() * gr[p] * gr[q];
    }
  for (unsigned t = 0; t < topo.angles().size(); ++t)
    {
      const auto  &A   = topo.angles()[t];
      const double il1 = cell.inv_l0[A.edge[0]], il2 = cell.inv_l0[A.edge[1]];
      const double c = cell.c0[t], s = std::sqrt(1. - c * c);
      std::vector<double> G(n, 0.);
      for (int k = 0; k < 3; ++k)
        {
          const double u1 = vec(A.vertex, A.other[0], k) * il1,
                       u2 = vec(A.vertex, A.other[1], k) * il2;
          // dtheta = -dc / sin(theta)
          G[3 * A.other[0] + k] = -(u2 - c * u1) * il1 / s;
          G[3 * A.other[1] + k] = -(u1 - c * u2) * il2 / s;
          G[3 * A.vertex + k] = -G[3 * A.other[0] + k] - G[3 * A.other[1] + k];
        }
      const double k3 = cell.b * pot.angular_theta_stiffness(c);
      for (int p = 0; p < n; ++p)
        for (int q = 0; q < n; ++q)
          K0[n * p + q] += k3 * G[p] * G[q];
    }
  for (int p = 0; p < n * n; ++p)
    EXPECT_NEAR(H[p], K0[p], 1e-10 * H_max);
}

INSTANTIATE_TEST_SUITE_P(TetAndHex,
                         CellKernel,
                         ::testing::Values(4, 8),
                         [](const auto &info) {
                           return info.param == 4 ? "tetrahedron" :
                                                    "hexahedron";
                         });

TEST(CellTopology, CountsFollowFromN)
{
  for (int N : {4, 5, 6, 8})
    {
      CellTopology t(N);
      EXPECT_EQ(int(t.edges().size()), N * (N - 1) / 2);
      EXPECT_EQ(int(t.angles().size()), N * (N - 1) * (N - 2) / 2);
    }
  EXPECT_THROW(CellTopology(2), std::invalid_argument);
}

TEST(CellKernel, TetrahedronVolume)
{
  const double X[12] = {0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1};
  EXPECT_NEAR(tetrahedron_volume(X), 1. / 6., 1e-15);
  const double Y[12] = {0, 0, 0, 0, 1, 0, 1, 0, 0, 0, 0, 1};
  EXPECT_NEAR(tetrahedron_volume(Y), -1. / 6., 1e-15);
}
