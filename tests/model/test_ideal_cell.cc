// The calibration (Eqs. 22, 26) reproduces the isotropic tensor on the ideal
// unit cell (Eqs. 17-21), integrated by quadrature over the sphere.
#include <clbc/model/ideal_cell.h>
#include <clbc/model/potential.h>

#include <gtest/gtest.h>

#include <cmath>

using namespace clbc::model;

namespace
{
  template <class Pot>
  double
  relative_error(const Pot &pot, double E, double nu, int N)
  {
    const double V = 2.5;
    double       a, b;
    pot.calibrate(E, nu, V, N, a, b);
    const auto C   = ideal_cell_stiffness(pot, N, V, a, b, 24);
    const auto Ci  = isotropic_stiffness(E, nu);
    double     err = 0., ref = 0.;
    for (int i = 0; i < 81; ++i)
      {
        err = std::max(err, std::abs(C[i] - Ci[i]));
        ref = std::max(ref, std::abs(Ci[i]));
      }
    return err / ref;
  }
} // namespace

TEST(IdealCell, QuadratureIsExact)
{
  std::vector<double> x, w;
  gauss_legendre(24, x, w);
  double s0 = 0., s4 = 0.;
  for (unsigned i = 0; i < x.size(); ++i)
    s0 += w[i], s4 += w[i] * std::pow(x[i], 4);
  EXPECT_NEAR(s0, 2., 1e-14);
  EXPECT_NEAR(s4, 0.4, 1e-14);
}

TEST(IdealCell, NonlinearReproducesIsotropicTensor)
{
  for (double r0 : {1.05, 1.0114})
    {
      NonlinearSW pot({12., 6., r0, 0.8});
      for (double nu : {0.05, 0.10, 0.15, 0.20, 0.25, 0.30})
        for (int N : {4, 8})
          EXPECT_LT(relative_error(pot, 10e9, nu, N), 1e-6)
            << "nu = " << nu << " N = " << N;
    }
}

TEST(IdealCell, LinearReproducesIsotropicTensor)
{
  LinearSW pot;
  for (double nu : {0.05, 0.10, 0.15, 0.20, 0.25, 0.30})
    for (int N : {4, 6})
      EXPECT_LT(relative_error(pot, 10e9, nu, N), 1e-6)
        << "nu = " << nu << " N = " << N;
}

TEST(IdealCell, DetectsAWrongCalibration)
{
  // a test that cannot fail is no test: a 1 % error in b must be seen
  NonlinearSW pot({12., 6., 1.05, 0.8});
  double      a, b;
  pot.calibrate(10e9, 0.1, 1., 4, a, b);
  const auto C   = ideal_cell_stiffness(pot, 4, 1., a, 1.01 * b, 24);
  const auto Ci  = isotropic_stiffness(10e9, 0.1);
  double     err = 0.;
  for (int i = 0; i < 81; ++i)
    err = std::max(err, std::abs(C[i] - Ci[i]) / std::abs(Ci[0]));
  EXPECT_GT(err, 1e-4);
}
