#include <clbc/model/ideal_cell.h>
#include <clbc/model/potential.h>

#include <cmath>

namespace clbc::model
{
  void
  gauss_legendre(const int n, std::vector<double> &x, std::vector<double> &w)
  {
    x.resize(n);
    w.resize(n);
    for (int i = 0; i < n; ++i)
      {
        double z  = std::cos(M_PI * (i + 0.75) / (n + 0.5));
        double dp = 0.;
        for (int it = 0; it < 100; ++it)
          {
            double p0 = 1., p1 = z;
            for (int k = 2; k <= n; ++k)
              {
                const double p2 = ((2. * k - 1.) * z * p1 - (k - 1.) * p0) / k;
                p0              = p1;
                p1              = p2;
              }
            dp              = n * (z * p1 - p0) / (z * z - 1.);
            const double dz = p1 / dp;
            z -= dz;
            if (std::abs(dz) < 1e-16)
              break;
          }
        x[i] = z;
        w[i] = 2. / ((1. - z * z) * dp * dp);
      }
  }

  namespace
  {
    struct SpherePoint
    {
      double n[3];
      double w;
    };

    // Gauss-Legendre in the polar cosine about `axis`, uniform in azimuth.
    std::vector<SpherePoint>
    sphere_rule(const int n_polar, const double *axis)
    {
      std::vector<double> x, w;
      gauss_legendre(n_polar, x, w);
      // an orthonormal frame (e1, e2, axis)
      double e1[3] = {1., 0., 0.};
      if (std::abs(axis[0]) > 0.9)
        e1[0] = 0., e1[1] = 1.;
      double d = e1[0] * axis[0] + e1[1] * axis[1] + e1[2] * axis[2];
      for (int k = 0; k < 3; ++k)
        e1[k] -= d * axis[k];
      d = std::sqrt(e1[0] * e1[0] + e1[1] * e1[1] + e1[2] * e1[2]);
      for (int k = 0; k < 3; ++k)
        e1[k] /= d;
      const double             e2[3] = {axis[1] * e1[2] - axis[2] * e1[1],
                                        axis[2] * e1[0] - axis[0] * e1[2],
                                        axis[0] * e1[1] - axis[1] * e1[0]};
      const int                n_az  = 2 * n_polar;
      std::vector<SpherePoint> pts;
      for (int i = 0; i < n_polar; ++i)
        for (int j = 0; j < n_az; ++j)
          {
            const double phi = 2. * M_PI * (j + 0.5) / n_az;
            const double s   = std::sqrt(1. - x[i] * x[i]);
            SpherePoint  p;
            for (int k = 0; k < 3; ++k)
              p.n[k] = x[i] * axis[k] +
                       s * (std::cos(phi) * e1[k] + std::sin(phi) * e2[k]);
            p.w = w[i] * 2. * M_PI / n_az;
            pts.push_back(p);
          }
      return pts;
    }
  } // namespace

  template <class Potential>
  std::array<double, 81>
  ideal_cell_stiffness(const Potential &potential,
                       const int        N,
                       const double     V,
                       const double     a,
                       const double     b,
                       const int        n_polar)
  {
    std::array<double, 81> C{};
    const double           DI    = N * (N - 1.) / (4. * M_PI);
    const double           DJ    = (N - 2.) / (4. * M_PI);
    const double           z[3]  = {0., 0., 1.};
    const auto             outer = sphere_rule(n_polar, z);
    const double           k2    = a * potential.pair_stiffness_at_rest();
    for (const auto &P : outer)
      {
        const double *xi = P.n;
        for (int i = 0; i < 3; ++i)
          for (int j = 0; j < 3; ++j)
            for (int k = 0; k < 3; ++k)
              for (int l = 0; l < 3; ++l)
                C[27 * i + 9 * j + 3 * k + l] +=
                  P.w * DI * k2 / (2. * V) * xi[i] * xi[j] * xi[k] * xi[l];
        // conjugate bonds in a frame about xi: cos(theta0) is a Gauss node,
        // never +-1, so the 1/sin(theta0) of Theta is harmless
        for (const auto &Q : sphere_rule(n_polar, xi))
          {
            const double *eta = Q.n;
            const double  c = xi[0] * eta[0] + xi[1] * eta[1] + xi[2] * eta[2];
            const double  s = std::sqrt(1. - c * c);
            double        T[9];
            for (int i = 0; i < 3; ++i)
              for (int j = 0; j < 3; ++j)
                T[3 * i + j] = -((xi[i] * eta[j] + xi[j] * eta[i]) -
                                 c * (xi[i] * xi[j] + eta[i] * eta[j])) /
                               s;
            const double f = P.w * Q.w * DI * DJ / (2. * V) * b *
                             potential.angular_theta_stiffness(c);
            for (int ij = 0; ij < 9; ++ij)
              for (int kl = 0; kl < 9; ++kl)
                C[9 * ij + kl] += f * T[ij] * T[kl];
          }
      }
    return C;
  }

  std::array<double, 81>
  isotropic_stiffness(const double E, const double nu)
  {
    const double           lambda = E * nu / ((1. + nu) * (1. - 2. * nu));
    const double           mu     = E / (2. * (1. + nu));
    std::array<double, 81> C{};
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j)
        for (int k = 0; k < 3; ++k)
          for (int l = 0; l < 3; ++l)
            C[27 * i + 9 * j + 3 * k + l] =
              lambda * (i == j) * (k == l) +
              mu * ((i == k) * (j == l) + (i == l) * (j == k));
    return C;
  }

  template std::array<double, 81>
  ideal_cell_stiffness(const NonlinearSW &, int, double, double, double, int);
  template std::array<double, 81>
  ideal_cell_stiffness(const LinearSW &, int, double, double, double, int);
} // namespace clbc::model
