#include <clbc/model/box_lattice_strength.h>
#include <clbc/model/cell_kernel.h>
#include <clbc/model/fracture_law.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <vector>

namespace clbc::model
{
  BoxLatticeMesh::BoxLatticeMesh(const std::array<int, 3>    &n,
                                 const std::array<double, 3> &hex)
  {
    auto node = [&](int i, int j, int k) {
      return (k * (n[1] + 1) + j) * (n[0] + 1) + i;
    };
    for (int k = 0; k <= n[2]; ++k)
      for (int j = 0; j <= n[1]; ++j)
        for (int i = 0; i <= n[0]; ++i)
          X.insert(X.end(), {i * hex[0], j * hex[1], k * hex[2]});
    // the hexahedron's corners in deal.II's order (x fastest), split as
    // GridGenerator::subdivided_hyper_rectangle_with_simplices does: five
    // tetrahedra, the central one's orientation alternating
    static constexpr int even[5][4] = {
      {0, 1, 2, 4}, {2, 1, 3, 7}, {1, 4, 5, 7}, {2, 4, 7, 6}, {1, 2, 4, 7}};
    static constexpr int odd[5][4] = {
      {0, 1, 3, 5}, {0, 3, 2, 6}, {0, 4, 5, 6}, {3, 5, 7, 6}, {0, 3, 6, 5}};
    for (int k = 0; k < n[2]; ++k)
      for (int j = 0; j < n[1]; ++j)
        for (int i = 0; i < n[0]; ++i)
          {
            const int corner[8] = {node(i, j, k),
                                   node(i + 1, j, k),
                                   node(i, j + 1, k),
                                   node(i + 1, j + 1, k),
                                   node(i, j, k + 1),
                                   node(i + 1, j, k + 1),
                                   node(i, j + 1, k + 1),
                                   node(i + 1, j + 1, k + 1)};
            const auto &split = (i + j + k) % 2 == 0 ? even : odd;
            for (const auto &t : split)
              for (const int v : t)
                cells.push_back(corner[v]);
          }
  }

  namespace
  {
    using Mat3 = std::array<double, 9>; // row-major

    // One period of the box lattice, 2 x 2 x 2 hexahedra, with each cell's
    // reference geometry and calibrated constants.
    struct BoxBlock
    {
      std::vector<double> X;      // 27 nodes
      std::vector<int>    cells;  // 4 per cell
      std::vector<double> inv_l0; // 6 per cell
      std::vector<double> c0;     // 12 per cell
      std::vector<double> a, b;   // per cell
      double              volume = 0.;

      BoxBlock(const NonlinearSW           &law,
               const double                 E,
               const double                 nu,
               const std::array<double, 3> &h)
      {
        const BoxLatticeMesh mesh({2, 2, 2}, h);
        X     = mesh.X;
        cells = mesh.cells;
        const CellTopology &topo    = CellTopology::tetrahedron();
        const int           n_cells = static_cast<int>(cells.size()) / 4;
        inv_l0.resize(6 * n_cells);
        c0.resize(12 * n_cells);
        a.resize(n_cells);
        b.resize(n_cells);
        for (int c = 0; c < n_cells; ++c)
          {
            double x[12];
            gather(X, c, x);
            compute_reference_geometry(topo, x, &inv_l0[6 * c], &c0[12 * c]);
            const double V = std::abs(tetrahedron_volume(x));
            law.calibrate(E, nu, V, 4, a[c], b[c]);
            volume += V;
          }
      }

      void
      gather(const std::vector<double> &positions, int c, double *x) const
      {
        for (int v = 0; v < 4; ++v)
          for (int d = 0; d < 3; ++d)
            x[3 * v + d] = positions[3 * cells[4 * c + v] + d];
      }

      // The nominal stress dW/dF / V at the homogeneous deformation F.
      Mat3
      stress(const NonlinearSW &law, const Mat3 &F) const
      {
        const CellTopology &topo    = CellTopology::tetrahedron();
        const int           n_cells = static_cast<int>(a.size());
        Mat3                P{};
        for (int c = 0; c < n_cells; ++c)
          {
            double Xc[12], x[12], g[12];
            gather(X, c, Xc);
            for (int v = 0; v < 4; ++v)
              for (int r = 0; r < 3; ++r)
                x[3 * v + r] = F[3 * r + 0] * Xc[3 * v + 0] +
                               F[3 * r + 1] * Xc[3 * v + 1] +
                               F[3 * r + 2] * Xc[3 * v + 2];
            evaluate_cell(law,
                          topo,
                          x,
                          &inv_l0[6 * c],
                          &c0[12 * c],
                          a[c],
                          b[c],
                          g,
                          nullptr);
            for (int v = 0; v < 4; ++v)
              for (int r = 0; r < 3; ++r)
                for (int s = 0; s < 3; ++s)
                  P[3 * r + s] += g[3 * v + r] * Xc[3 * v + s];
          }
        for (double &p : P)
          p /= volume;
        return P;
      }
    };

    double
    contract(const Mat3 &A, const Mat3 &B)
    {
      double s = 0.;
      for (int i = 0; i < 9; ++i)
        s += A[i] * B[i];
      return s;
    }

    // n (x) n, n the unit load direction, and five symmetric tensors
    // completing it to an orthonormal basis of the symmetric tensors
    // (Frobenius product); throws for a degenerate hexahedron or direction.
    std::array<Mat3, 6>
    uniaxial_basis(const std::array<double, 3> &hex,
                   const std::array<double, 3> &direction)
    {
      const double norm = std::sqrt(direction[0] * direction[0] +
                                    direction[1] * direction[1] +
                                    direction[2] * direction[2]);
      if (!(norm > 0.) || !(hex[0] > 0. && hex[1] > 0. && hex[2] > 0.))
        throw std::invalid_argument("box lattice: needs hexahedron edges > 0 "
                                    "and a nonzero load direction");
      const std::array<double, 3> n{direction[0] / norm,
                                    direction[1] / norm,
                                    direction[2] / norm};
      std::array<Mat3, 6>         B{};
      for (int r = 0; r < 3; ++r)
        for (int s = 0; s < 3; ++s)
          B[0][3 * r + s] = n[r] * n[s];
      const double        w = 1. / std::sqrt(2.);
      std::array<Mat3, 6> candidates{};
      candidates[0][0] = candidates[1][4] = candidates[2][8] = 1.;
      candidates[3][1] = candidates[3][3] = w;
      candidates[4][2] = candidates[4][6] = w;
      candidates[5][5] = candidates[5][7] = w;
      int k = 1;
      for (const Mat3 &c : candidates)
        {
          if (k == 6)
            break;
          Mat3 t = c;
          for (int j = 0; j < k; ++j)
            {
              const double p = contract(t, B[j]);
              for (int i = 0; i < 9; ++i)
                t[i] -= p * B[j][i];
            }
          const double norm = std::sqrt(contract(t, t));
          if (norm < 1e-6)
            continue;
          for (int i = 0; i < 9; ++i)
            t[i] /= norm;
          B[k++] = t;
        }
      return B;
    }

    // Solves the 5 x 5 system J d = r in place (Gaussian elimination with
    // partial pivoting); J is well conditioned (an elastic compliance).
    void
    solve5(double J[5][5], double r[5])
    {
      for (int c = 0; c < 5; ++c)
        {
          int p = c;
          for (int i = c + 1; i < 5; ++i)
            if (std::abs(J[i][c]) > std::abs(J[p][c]))
              p = i;
          std::swap(J[c], J[p]);
          std::swap(r[c], r[p]);
          for (int i = c + 1; i < 5; ++i)
            {
              const double f = J[i][c] / J[c][c];
              for (int j = c; j < 5; ++j)
                J[i][j] -= f * J[c][j];
              r[i] -= f * r[c];
            }
        }
      for (int c = 4; c >= 0; --c)
        {
          for (int j = c + 1; j < 5; ++j)
            r[c] -= J[c][j] * r[j];
          r[c] /= J[c][c];
        }
    }

    // The axial stress at axial strain e with the other five stress
    // components relaxed to zero; y (the other five strain components) is
    // the starting guess and the solution.
    double
    relaxed_axial_stress(const BoxBlock            &block,
                         const NonlinearSW         &law,
                         const std::array<Mat3, 6> &B,
                         const double               e,
                         const double               E,
                         std::array<double, 5>     &y)
    {
      auto deformation = [&](const std::array<double, 5> &yy) {
        Mat3 F{};
        F[0] = F[4] = F[8] = 1.;
        for (int i = 0; i < 9; ++i)
          {
            F[i] += e * B[0][i];
            for (int k = 0; k < 5; ++k)
              F[i] += yy[k] * B[k + 1][i];
          }
        return F;
      };
      auto residual = [&](const std::array<double, 5> &yy, double *r) {
        const Mat3 P = block.stress(law, deformation(yy));
        for (int k = 0; k < 5; ++k)
          r[k] = contract(P, B[k + 1]);
        return contract(P, B[0]);
      };
      const double delta = 1e-9;
      for (int it = 0; it < 50; ++it)
        {
          double       r[5];
          const double sigma = residual(y, r);
          double       rmax  = 0.;
          for (const double v : r)
            rmax = std::max(rmax, std::abs(v));
          // the lateral stress to 1e-9 of the axial one (round-off: 1e-11 of
          // it, and 1e-16 E at rest)
          if (rmax <= 1e-9 * E * std::abs(e) + 1e-14 * E)
            return sigma;
          double J[5][5];
          for (int l = 0; l < 5; ++l)
            {
              std::array<double, 5> yp = y, ym = y;
              yp[l] += delta;
              ym[l] -= delta;
              double rp[5], rm[5];
              residual(yp, rp);
              residual(ym, rm);
              for (int k = 0; k < 5; ++k)
                J[k][l] = (rp[k] - rm[k]) / (2. * delta);
            }
          solve5(J, r);
          for (int k = 0; k < 5; ++k)
            y[k] -= r[k];
        }
      throw std::runtime_error(
        "box lattice: the stress across the load axis did not relax");
    }
  } // namespace

  UniaxialState
  box_lattice_uniaxial_state(const NonlinearSW           &law,
                             const double                 E,
                             const double                 nu,
                             const std::array<double, 3> &hex,
                             const std::array<double, 3> &direction,
                             const double                 axial_strain)
  {
    const std::array<Mat3, 6> B = uniaxial_basis(hex, direction);
    const BoxBlock            block(law, E, nu, hex);
    std::array<double, 5> y{};
    UniaxialState         state;
    state.stress = relaxed_axial_stress(block, law, B, axial_strain, E, y);
    for (int i = 0; i < 9; ++i)
      {
        state.strain[i] = axial_strain * B[0][i];
        for (int k = 0; k < 5; ++k)
          state.strain[i] += y[k] * B[k + 1][i];
      }
    return state;
  }

  UniaxialPeak
  box_lattice_uniaxial_peak(const NonlinearSW           &law,
                            const double                 E,
                            const double                 nu,
                            const std::array<double, 3> &hex,
                            const std::array<double, 3> &direction)
  {
    const std::array<Mat3, 6> B = uniaxial_basis(hex, direction);
    const BoxBlock            block(law, E, nu, hex);

    // Scan the curve in steps of a sixteenth of the bond's peak strain up to
    // the first fall, then narrow the peak by golden sections.
    const double          step = (bond_peak_stretch(law.shape()) - 1.) / 16.;
    std::array<double, 5> y{};
    std::array<double, 5> y_prev{};
    double                e_prev = 0., s_prev = 0., e_before = 0.;
    for (int k = 1;; ++k)
      {
        const double e = k * step;
        if (e > law.cutoff() - 1.)
          throw std::runtime_error("box_lattice_uniaxial_peak: the stress-"
                                   "strain curve has no peak below r0");
        if (k > 1)
          for (int i = 0; i < 5; ++i)
            y[i] = y_prev[i] * e / e_prev;
        const double s = relaxed_axial_stress(block, law, B, e, E, y);
        if (s < s_prev)
          {
            double lo = e_before, hi = e;
            const double g = 0.5 * (std::sqrt(5.) - 1.);
            double       x1 = hi - g * (hi - lo), x2 = lo + g * (hi - lo);
            std::array<double, 5> y1 = y_prev, y2 = y_prev;
            double f1 = relaxed_axial_stress(block, law, B, x1, E, y1);
            double f2 = relaxed_axial_stress(block, law, B, x2, E, y2);
            while (hi - lo > 1e-9 * hi)
              if (f1 > f2)
                {
                  hi = x2;
                  x2 = x1;
                  f2 = f1;
                  y2 = y1;
                  x1 = hi - g * (hi - lo);
                  f1 = relaxed_axial_stress(block, law, B, x1, E, y1);
                }
              else
                {
                  lo = x1;
                  x1 = x2;
                  f1 = f2;
                  y1 = y2;
                  x2 = lo + g * (hi - lo);
                  f2 = relaxed_axial_stress(block, law, B, x2, E, y2);
                }
            return f1 > f2 ? UniaxialPeak{f1, x1} : UniaxialPeak{f2, x2};
          }
        e_before = e_prev;
        e_prev   = e;
        s_prev   = s;
        y_prev   = y;
      }
  }

  double
  box_lattice_tensile_strength(const NonlinearSW           &law,
                               const double                 E,
                               const double                 nu,
                               const std::array<double, 3> &hex)
  {
    double s = std::numeric_limits<double>::infinity();
    for (int axis = 0; axis < 3; ++axis)
      {
        std::array<double, 3> n{};
        n[axis] = 1.;
        s = std::min(s, box_lattice_uniaxial_peak(law, E, nu, hex, n).stress);
        if (hex[0] == hex[1] && hex[1] == hex[2])
          break; // the three axes are alike
      }
    return s;
  }

  double
  box_lattice_strength_factor(const NonlinearShape        &shape,
                              const double                 E,
                              const double                 nu,
                              const std::array<double, 3> &hex)
  {
    return box_lattice_tensile_strength(NonlinearSW(shape), E, nu, hex) /
           (E * bond_peak_strain(shape));
  }

  double
  box_lattice_cutoff_for_strength(NonlinearShape               shape,
                                  const double                 E,
                                  const double                 nu,
                                  const std::array<double, 3> &hex,
                                  const double                 f_t)
  {
    double kappa = relaxed_strength_factor;
    for (int it = 0; it < 20; ++it)
      {
        shape.r0           = cutoff_for_strength(shape, E, f_t, kappa);
        const double kappa_new = box_lattice_strength_factor(shape, E, nu, hex);
        if (std::abs(kappa_new - kappa) <= 1e-10 * kappa)
          return shape.r0;
        kappa = kappa_new;
      }
    throw std::runtime_error(
      "box_lattice_cutoff_for_strength: the strength factor did not settle");
  }
} // namespace clbc::model
