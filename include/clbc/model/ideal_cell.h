// The "ideal unit cell" of the calibration (paper Eqs. 17-21): bonds uniformly
// distributed over all directions, uniform strain (Cauchy-Born). Its elasticity
// tensor, integrated by quadrature over the sphere, must equal the isotropic
// tensor of (E, nu) for the calibrated a, b: an independent check of Eq. 22/26.
#ifndef clbc_model_ideal_cell_h
#define clbc_model_ideal_cell_h

#include <array>
#include <vector>

namespace clbc::model
{
  /// Gauss-Legendre nodes and weights on [-1, 1].
  void
  gauss_legendre(int                  n,
                 std::vector<double> &nodes,
                 std::vector<double> &weights);

  /// C_ijkl (index 27 i + 9 j + 3 k + l) of the ideal cell of N particles with
  /// volume V and constants a, b, for a potential with pair stiffness at rest
  /// a * k2 and angle stiffness d2Phi3/dtheta2 = b * k3(cos theta0).
  /// n_polar x 2 n_polar points per sphere.
  template <class Potential>
  std::array<double, 81>
  ideal_cell_stiffness(const Potential &potential,
                       int              n_particles,
                       double           volume,
                       double           a,
                       double           b,
                       int              n_polar = 24);

  /// The isotropic tensor lambda d_ij d_kl + mu (d_ik d_jl + d_il d_jk).
  std::array<double, 81>
  isotropic_stiffness(double young_modulus, double poisson_ratio);
} // namespace clbc::model

#endif
