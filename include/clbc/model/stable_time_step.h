// Stable time step of explicit central differences from a tet's current state.
//
// With lumped mass (each cell gives m = rho V / 4 to each of its particles),
// the element eigenvalue inequality (Irons 1970; Hughes, The Finite Element
// Method, 1987) bounds the largest eigenfrequency of the assembled system,
// omega_max^2 <= max over cells of lambda_max(K_cell) / m_cell, and central
// differences are stable for dt < 2 / omega_max. The modified SW potential
// stiffens by orders of magnitude in compression: with r0 = 1.0114 the pair's
// P'' is 3.7x its rest value at 0.01 % compression, 7.4e3x at 0.1 %, 4e18x at
// 1 %, and the angle terms' G(rI) G(rJ) by 3.4x, 8e4x and 3e28x, so that
// the angles come to dominate a compressed cell unless nu = 1/4 (b = 0). The
// bound must come from the current state, every few steps, for every cell:
// hence a bound on ||d2W_cell/dx2||_2 that never forms the 12x12 Hessian
// (cell_kernel.h has it, for the tests).
//
// Derivation of cell_stiffness_bound (notation of cell_kernel.h; L, u a bond's
// current length and direction, s = sin theta, a_k = 1/L_k):
// 1. Block norms: for K split into 3x3 particle blocks K_pq and any N_pq >=
//    ||K_pq||_2, |x.K y| <= sum_pq |x_p| N_pq |y_q|, so ||K||_2 <= rho(N), the
//    Perron root of the 4x4 nonnegative N; rho(N) <= max_p (N z)_p / z_p for
//    any z > 0 (Collatz-Wielandt), taken along a few power iterates z = N^k 1.
// 2. N is summed term by term (triangle inequality on each block). A term
//    s_ab grad q_a grad q_b^T, q in {c, L1, L2}, adds |s_ab| n_a n_b^T with
//    the block norms n of the gradients: |grad L| = 1 at both ends; grad c is
//    (u2 - c u1) a1 at j, (u1 - c u2) a2 at k, minus their sum at the vertex
//    i: norms s a1, s a2, s sqrt(a1^2 + a2^2 - 2 c a1 a2).
// 3. Everything acting through one bond length alone, the pair term and the
//    angles' d2W/dL2 and dW/dL, is summed per bond first: D2 grad L grad L^T +
//    D1 grad2 L has blocks +-[D2 u u^T + D1/L (I - u u^T)], of norm
//    max(|D2|, |D1|/L) (exact: u u^T and I - u u^T are orthogonal
//    projections).
// 4. W_c grad2 c: in (v1, v2) = (x_j - x_i, x_k - x_i), c11 = [-(u1 u2^T +
//    u2 u1^T) + 3c u1 u1^T - c I] a1^2, which in the basis (u1, in-plane
//    normal, plane normal) is [[0, -s], [-s, -c]] + [-c]: norm
//    (|c| + sqrt(4 - 3c^2))/2 a1^2 (at most 2/sqrt 3); c12 = (I - u1 u1^T)
//    (I - u2 u2^T) a1 a2, norm <= a1 a2. The blocks at i are sums of these
//    (grad2 c annihilates translations): (i,j) <= |c11| + |c12| etc.
// 5. Signs: if -Q <= K <= P (Loewner order) with P, Q positive semidefinite,
//    ||K|| <= max(lambda_max(P), lambda_max(Q)). Each term is split so: a
//    definite one (b F'' grad c grad c^T, the per-bond parts of step 3) goes
//    to P or Q by its sign, an indefinite one (mixed (c, L) terms, W_c grad2
//    c) to both; two N, two Perron bounds. This keeps the pair (P) and the
//    angle terms (Q) of nu > 1/4, where b < 0, from adding up.
// At rest only the rank-one terms a P''(1) grad rt grad rt^T and
// b F''(c0) grad c grad c^T remain, and the loss is step 1's (directions
// within a block ignored). Measured against the exact norm (unit test): 1.4
// to 3.2 at rest, at most 4.7 in all states tested, from 1 % compression to
// broken bonds; dt from the bound is then at least 1/sqrt(4.7) = 0.46 of the
// cell's exact critical step.
#ifndef clbc_model_stable_time_step_h
#define clbc_model_stable_time_step_h

#include <clbc/model/cell_topology.h>
#include <clbc/model/potential.h>

#include <algorithm>
#include <cmath>
#include <limits>

namespace clbc::model
{
  /// Upper bounds on the Perron roots of two nonnegative symmetric 4x4
  /// matrices P, Q: Collatz-Wielandt, max_r (N z)_r / z_r, at z = N^k 1 (the
  /// bound shrinks with k). The two power iterations are interleaved and
  /// divide only once, for speed. +inf for a matrix holding inf or NaN.
  inline void
  perron_root_bounds(const double P[4][4],
                     const double Q[4][4],
                     double      &rho_P,
                     double      &rho_Q,
                     const int    n_iterations = 3)
  {
    constexpr double inf   = std::numeric_limits<double>::infinity();
    double           max_P = 0., max_Q = 0., sum_P = 0., sum_Q = 0.;
    // the largest row sums: rho <= max row sum (Collatz-Wielandt at z = 1),
    // the fallback where a power iterate underflows
    double row_P = 0., row_Q = 0.;
    for (int r = 0; r < 4; ++r)
      {
        double rp = 0., rq = 0.;
        for (int c = 0; c < 4; ++c)
          {
            max_P = std::max(max_P, P[r][c]);
            max_Q = std::max(max_Q, Q[r][c]);
            sum_P += P[r][c];
            sum_Q += Q[r][c];
            rp += P[r][c];
            rq += Q[r][c];
          }
        row_P = std::max(row_P, rp);
        row_Q = std::max(row_Q, rq);
      }
    // std::max drops NaN; a sum keeps it (and inf: no entry is negative)
    if (!(sum_P < inf))
      max_P = inf;
    if (!(sum_Q < inf))
      max_Q = inf;
    // iterates rescaled by 1 / max entry: they stay below 4^k
    const double s_P = max_P > 0. ? 1. / max_P : 0.;
    const double s_Q = max_Q > 0. ? 1. / max_Q : 0.;
    double zp[4] = {1., 1., 1., 1.}, zq[4] = {1., 1., 1., 1.}, yp[4], yq[4];
    for (int it = 0;; ++it)
      {
        for (int r = 0; r < 4; ++r)
          {
            yp[r] = P[r][0] * zp[0] + P[r][1] * zp[1] + P[r][2] * zp[2] +
                    P[r][3] * zp[3];
            yq[r] = Q[r][0] * zq[0] + Q[r][1] * zq[1] + Q[r][2] * zq[2] +
                    Q[r][3] * zq[3];
          }
        if (it + 1 >= n_iterations)
          break;
        for (int r = 0; r < 4; ++r)
          {
            zp[r] = yp[r] * s_P;
            zq[r] = yq[r] * s_Q;
          }
      }
    // z_r = 0 only for a zero row (a particle all of whose bonds are
    // broken): a zero eigenvalue, skipped; y_r > 0 there is an underflow of
    // the iterate (a particle held by nearly broken bonds, entries ~1e-300 of
    // the others): then the max row sum, a looser but valid bound
    auto cw = [](const double *y,
                 const double *z,
                 const double  max_entry,
                 const double  max_row) {
      if (!(max_entry < inf))
        return inf;
      double ratio = 0.;
      for (int r = 0; r < 4; ++r)
        if (z[r] > 0.)
          ratio = std::max(ratio, y[r] / z[r]);
        else if (y[r] > 0.)
          return max_row;
      return std::min(ratio, max_row);
    };
    rho_P = cw(yp, zp, max_P, row_P);
    rho_Q = cw(yq, zq, max_Q, row_Q);
  }

  namespace internal
  {
    /// A bond's pair and radial derivatives per unit rt.
    struct BondCurvature
    {
      double dP, d2P; ///< P', P''
      double G, dG, d2G;
    };

    /// From the potential's own pair() and radial().
    template <class Potential>
    class BondCurvatureEvaluator
    {
    public:
      explicit BondCurvatureEvaluator(const Potential &pot)
        : potential(pot)
      {}

      BondCurvature
      operator()(const double rt, const double il) const
      {
        const Derivs2 P = potential.pair(rt, il), R = potential.radial(rt, il);
        return {P.d1, P.d2, R.v, R.d1, R.d2};
      }

    private:
      const Potential &potential;
    };

    /// NonlinearSW::pair() and radial() take two std::pow and two exp per
    /// bond, most of the bound's cost: here integer powers (the paper's p, q)
    /// and one 1/h for both factors, as in edge_terms(). Same formulas.
    template <>
    class BondCurvatureEvaluator<NonlinearSW>
    {
    public:
      explicit BondCurvatureEvaluator(const NonlinearSW &potential)
        : pot(potential)
        , s(potential.shape())
        , B(potential.B())
        , ih0(1. / (1. - potential.shape().r0))
      {
        if (s.p == std::floor(s.p) && s.q == std::floor(s.q) && s.p <= 64. &&
            s.q >= 1.)
          {
            p_int = static_cast<int>(s.p);
            q_int = static_cast<int>(s.q);
          }
      }

      /// With a post-peak stretch past the peak: the pair terms at rt',
      /// dP/drt = P'(rt'), d2P/drt2 = P''(rt') / s; G at rt (not stretched).
      BondCurvature
      operator()(const double rt, const double il) const
      {
        BondCurvature b = at(rt);
        double        slope;
        const double  r = pot.reduced(rt, il, slope);
        if (slope != 1.)
          {
            const BondCurvature p = at(r);
            b.dP                  = p.dP;
            b.d2P                 = p.d2P * slope;
          }
        return b;
      }

    private:
      BondCurvature
      at(const double rt) const
      {
        if (rt >= s.r0)
          return {0., 0., 0., 0., 0.};
        const double ih  = 1. / (rt - s.r0);
        const double x   = ih - ih0;
        const double e   = std::exp(x);
        const double G   = std::exp(s.gamma * x);
        const double irt = 1. / rt;
        double       rp, rq;
        if (p_int > 0)
          {
            rp = int_pow(irt, p_int);
            rq = int_pow(irt, q_int);
          }
        else
          {
            rp = std::pow(rt, -s.p);
            rq = std::pow(rt, -s.q);
          }
        const double f  = B * rp - rq;
        const double f1 = (-s.p * B * rp + s.q * rq) * irt;
        const double f2 =
          (s.p * (s.p + 1.) * B * rp - s.q * (s.q + 1.) * rq) * irt * irt;
        const double ih2 = ih * ih;
        return {e * (f1 - f * ih2),
                e * (f2 - 2. * f1 * ih2 + f * ih2 * (ih2 + 2. * ih)),
                G,
                -s.gamma * ih2 * G,
                G * (s.gamma * s.gamma * ih2 * ih2 + 2. * s.gamma * ih2 * ih)};
      }

      static double
      int_pow(double x, int n)
      {
        double r = 1.;
        for (; n > 0; n >>= 1, x *= x)
          if (n & 1)
            r *= x;
        return r;
      }

      const NonlinearSW &pot;
      NonlinearShape     s;
      double         B, ih0;
      int            p_int = -1, q_int = -1;
    };

    /// The 10 distinct blocks of a symmetric 4x4 block matrix, by (p, q).
    constexpr int sym4[4][4] = {{0, 1, 2, 3},
                                {1, 4, 5, 6},
                                {2, 5, 7, 8},
                                {3, 6, 8, 9}};

    /// The tet's edges in CellTopology order, first < second.
    constexpr int tet_edge_vertices[6][2] =
      {{0, 1}, {0, 2}, {0, 3}, {1, 2}, {1, 3}, {2, 3}};

    /// The tet's 12 angles in CellTopology order: vertex i and others j < k,
    /// the edges to j and to k, and the product of the edges' orientations
    /// seen from i (an edge points from its lower vertex). The unit test
    /// checks them against CellTopology::tetrahedron().
    constexpr int    tet_angle_vertices[12][3] = {{0, 1, 2},
                                                  {0, 1, 3},
                                                  {0, 2, 3},
                                                  {1, 0, 2},
                                                  {1, 0, 3},
                                                  {1, 2, 3},
                                                  {2, 0, 1},
                                                  {2, 0, 3},
                                                  {2, 1, 3},
                                                  {3, 0, 1},
                                                  {3, 0, 2},
                                                  {3, 1, 2}};
    constexpr int    tet_angle_edges[12][2]    = {{0, 1},
                                                  {0, 2},
                                                  {1, 2},
                                                  {0, 3},
                                                  {0, 4},
                                                  {3, 4},
                                                  {1, 3},
                                                  {1, 5},
                                                  {3, 5},
                                                  {2, 4},
                                                  {2, 5},
                                                  {4, 5}};
    constexpr double tet_angle_sign[12] =
      {1., 1., 1., -1., -1., 1., 1., -1., -1., 1., 1., 1.};

    /// The sym4 slots of angle t's six blocks (ii, ij, ik, jj, jk, kk; i
    /// its vertex, j < k the others) and of edge e's three (ii, jj, ij).
    struct BlockSlots
    {
      int angle[12][6];
      int edge[6][3];
    };
    constexpr BlockSlots
    make_block_slots()
    {
      BlockSlots b{};
      for (int t = 0; t < 12; ++t)
        {
          const int i = tet_angle_vertices[t][0], j = tet_angle_vertices[t][1],
                    k = tet_angle_vertices[t][2];
          const int s[6] = {
            sym4[i][i], sym4[i][j], sym4[i][k], sym4[j][j], sym4[j][k], sym4[k][k]};
          for (int m = 0; m < 6; ++m)
            b.angle[t][m] = s[m];
        }
      for (int e = 0; e < 6; ++e)
        {
          const int i = tet_edge_vertices[e][0], j = tet_edge_vertices[e][1];
          b.edge[e][0] = sym4[i][i];
          b.edge[e][1] = sym4[j][j];
          b.edge[e][2] = sym4[i][j];
        }
      return b;
    }
    constexpr BlockSlots block_slots = make_block_slots();
  } // namespace internal

  /// An upper bound (N/m) on the spectral norm of the Hessian d2W_cell/dx2 of
  /// a tetrahedron at current positions xc[12], with the arguments of
  /// evaluate_cell() (per edge 1/l0, per angle cos theta0 in CellTopology
  /// order, constants a, b of either sign). Derivation above. Broken bonds
  /// (rt >= r0) add nothing; a zero, infinite or NaN bond length gives +inf.
  /// Allocation-free. Cost: about 0.6x evaluate_cell() with the gradient
  /// (12 exp for the 6 bonds dominate the rest), but 3x a cell's share of
  /// add_internal_forces(), which computes each bond once for all its cells
  /// and vectorises over cells.
  template <class Potential>
  double
  cell_stiffness_bound(const Potential &potential,
                       const double    *xc,
                       const double    *inv_l0,
                       const double    *c0,
                       const double     a,
                       const double     b)
  {
    using namespace internal;
    constexpr double inf = std::numeric_limits<double>::infinity();
    const BondCurvatureEvaluator<Potential> curvature(potential);

    // Per bond: direction, 1/L, the energy's first and second derivative in
    // L through this bond alone (D1, D2; the angles add theirs below), and
    // the radial factor with its derivatives per unit length.
    double u[6][3], iL[6], D1[6], D2[6], G[6], dG[6], d2G[6];
    for (int e = 0; e < 6; ++e)
      {
        const int i = tet_edge_vertices[e][0], j = tet_edge_vertices[e][1];
        double    d[3];
        for (int k = 0; k < 3; ++k)
          d[k] = xc[3 * j + k] - xc[3 * i + k];
        const double L = std::sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]);
        if (!(L > 0.) || !(L < inf))
          return inf;
        iL[e] = 1. / L;
        for (int k = 0; k < 3; ++k)
          u[e][k] = d[k] * iL[e];
        const double        il = inv_l0[e];
        const BondCurvature bc = curvature(L * il, il);
        D1[e]                  = a * bc.dP * il;
        D2[e]                  = a * bc.d2P * il * il;
        G[e]                   = bc.G;
        dG[e]                  = bc.dG * il;
        d2G[e]                 = bc.d2G * il * il;
      }

    // The angles, branch-free (a broken bond has G = G' = G'' = 0, which
    // zeroes all of its angles' terms) and in arrays over the 12 angles, so
    // that the arithmetic vectorises. First the inputs of each angle.
    double c[12], a1[12], a2[12], G1[12], G2[12], dG1[12], dG2[12];
    for (int t = 0; t < 12; ++t)
      {
        const int e1 = tet_angle_edges[t][0], e2 = tet_angle_edges[t][1];
        c[t]  = tet_angle_sign[t] * (u[e1][0] * u[e2][0] + u[e1][1] * u[e2][1] +
                                    u[e1][2] * u[e2][2]);
        a1[t] = iL[e1];
        a2[t] = iL[e2];
        G1[t] = G[e1];
        G2[t] = G[e2];
        dG1[t] = dG[e1];
        dG2[t] = dG[e2];
      }
    // Per angle: the 6 blocks (i,i) (i,j) (i,k) (j,j) (j,k) (k,k) of the
    // positive (p) and negative (n) part; the terms in one bond length alone
    // go to that bond (step 3) through bF = b F.
    double blk_p[6][12], blk_n[6][12], bF[12];
    for (int t = 0; t < 12; ++t)
      {
        const Derivs2 F   = potential.angular(c[t], c0[t]);
        const double  G12 = G1[t] * G2[t];
        bF[t]             = b * F.v;
        const double Wcc  = b * F.d2 * G12;
        const double aWc  = std::abs(b * F.d1 * G12);
        const double aW12 = std::abs(bF[t] * dG1[t] * dG2[t]);
        const double aWc1 = std::abs(b * F.d1 * dG1[t] * G2[t]);
        const double aWc2 = std::abs(b * F.d1 * G1[t] * dG2[t]);

        // block norms at (i, j, k) of grad c (nc) and of grad L1, grad L2
        // ((1, 1, 0), (1, 0, 1)); the latter enter the mixed terms through
        // r = aWc1 (1, 1, 0) + aWc2 (1, 0, 1)
        const double s2 = std::max(0., 1. - c[t] * c[t]);
        const double s  = std::sqrt(s2);
        const double nci =
          std::sqrt(s2 * std::max(0.,
                                  a1[t] * a1[t] + a2[t] * a2[t] -
                                    2. * c[t] * a1[t] * a2[t]));
        const double ncj = s * a1[t], nck = s * a2[t];
        const double ri = aWc1 + aWc2, rj = aWc1, rk = aWc2;
        // block norm bounds of grad2 c (step 4), with
        // sqrt(4 - 3c^2) <= 2 - 3c^2/4 (concavity)
        const double alpha = 0.5 * (std::abs(c[t]) + 2. - 0.75 * c[t] * c[t]);
        const double h11   = aWc * alpha * a1[t] * a1[t],
                     h22   = aWc * alpha * a2[t] * a2[t],
                     h12   = aWc * a1[t] * a2[t];
        // indefinite: nc r^T + r nc^T + aW12 (n1 n2^T + n2 n1^T) + aWc C
        const double ind[6] = {2. * nci * ri + 2. * aW12 + h11 + h22 + 2. * h12,
                               nci * rj + ri * ncj + aW12 + h11 + h12,
                               nci * rk + ri * nck + aW12 + h12 + h22,
                               2. * ncj * rj + h11,
                               ncj * rk + rj * nck + aW12 + h12,
                               2. * nck * rk + h22};
        // definite, by the sign of Wcc: Wcc nc nc^T
        const double wp = std::max(Wcc, 0.), wn = std::max(-Wcc, 0.);
        const double nn[6] = {
          nci * nci, nci * ncj, nci * nck, ncj * ncj, ncj * nck, nck * nck};
        for (int m = 0; m < 6; ++m)
          {
            blk_p[m][t] = ind[m] + wp * nn[m];
            blk_n[m][t] = ind[m] + wn * nn[m];
          }
      }

    // Block-norm bounds (upper triangles, sym4) of the positive (Np) and
    // negative (Nn) parts. Unrolled: the slots are then constants and the
    // sums stay in registers.
    double Np[10] = {}, Nn[10] = {};
#pragma GCC unroll 12
    for (int t = 0; t < 12; ++t)
      {
#pragma GCC unroll 6
        for (int m = 0; m < 6; ++m)
          {
            Np[block_slots.angle[t][m]] += blk_p[m][t];
            Nn[block_slots.angle[t][m]] += blk_n[m][t];
          }
        const int e1 = tet_angle_edges[t][0], e2 = tet_angle_edges[t][1];
        D1[e1] += bF[t] * dG1[t] * G2[t];
        D1[e2] += bF[t] * G1[t] * dG2[t];
        D2[e1] += bF[t] * d2G[e1] * G2[t];
        D2[e2] += bF[t] * G1[t] * d2G[e2];
      }
    for (int e = 0; e < 6; ++e)
      {
        // D2 u u^T + D1/L (I - u u^T): its positive and negative parts
        const double mp = std::max(std::max(D2[e], 0.), D1[e] * iL[e]);
        const double mn = std::max(std::max(-D2[e], 0.), -D1[e] * iL[e]);
        for (const int slot : block_slots.edge[e])
          {
            Np[slot] += mp;
            Nn[slot] += mn;
          }
      }
    double P[4][4], Q[4][4];
    for (int p = 0; p < 4; ++p)
      for (int q = 0; q < 4; ++q)
        {
          P[p][q] = Np[sym4[p][q]];
          Q[p][q] = Nn[sym4[p][q]];
        }
    double rho_P, rho_Q;
    perron_root_bounds(P, Q, rho_P, rho_Q);
    return std::max(rho_P, rho_Q);
  }

  /// The stability watch's sensitivity S of a potential (1 per unit rt): an
  /// estimate from above of |d ln(cell_stiffness_bound) / d rt| for a bond
  /// near its reference length. The bound is made of the radial factors
  /// P'', G^2, G dG, dG^2 and G d2G (and |P'| / rt, zero at rest, small
  /// beside P''); each behaves like exp(c / (rt - r0)) times powers, whose
  /// log-slope c / (r0 - rt)^2 falls in compression and rises in tension
  /// (where the factors themselves fall). Taken: the steepest log-slope of
  /// the factors at rest and at 0.1 % and 1 % compression, tripled for what
  /// the cosines add as the angles change with the lengths (F'(c) dG, zero
  /// at rest). Checked against the bound itself on random cells and states
  /// (tests/model/test_stable_time_step.cc), not proven. At least 10: with
  /// constant curvature only the cosines' geometry changes the bound.
  template <class Potential>
  double
  compression_sensitivity(const Potential &potential)
  {
    const internal::BondCurvatureEvaluator<Potential> eval(potential);
    const auto factors = [&](const double rt, double f[5]) {
      const internal::BondCurvature b = eval(rt, 1.); // below any peak
      f[0] = std::abs(b.d2P);
      f[1] = b.G * b.G;
      f[2] = b.G * std::abs(b.dG);
      f[3] = b.dG * b.dG;
      f[4] = b.G * std::abs(b.d2G);
    };
    double       S = 10.;
    const double h = 1e-7;
    for (const double rt : {1., 0.999, 0.99})
      {
        double f[5], g[5];
        factors(rt, f);
        factors(rt - h, g);
        for (int k = 0; k < 5; ++k)
          if (f[k] > 0. && g[k] > 0.)
            S = std::max(S, 3. * std::abs(std::log(g[k] / f[k])) / h);
      }
    return S;
  }

  /// The largest ln(h) a watch window takes: the half-width is min(ln(h),
  /// this) / S. S is the factors' log-slope at rest and in compression;
  /// toward the cut-off it rises as 1 / (r0 - rt)^2 while the bound falls by
  /// hundreds of orders of magnitude, so ln(h) / S grew far beyond what the
  /// steeper slope allows on the way back (a cell stretched to 1.010 and
  /// shortened by its window: 7e13 times the limit; a bound that underflows
  /// to 0: an infinite window). Capped, a window is at most 50 / S (1.1e-3
  /// for the paper's law) wide, and a cell that soft stays far below the
  /// limit within it (theory §8; tested: windows up to ln(h) = 400 held).
  inline constexpr double window_log_headroom_cap = 50.;

  /// dt_crit = 2 / omega with omega^2 = stiffness_bound / cell_mass, for the
  /// bound of one cell and the mass it lumps to each of its particles
  /// (rho V / 4: the cell's own share, not the assembled nodal mass, which the
  /// element inequality does not use), cell_mass > 0. +inf for a bound <= 0
  /// (no stiffness); 0 for a NaN bound, so that a minimum over cells cannot
  /// swallow it. The step of the mesh is the minimum over its cells.
  inline double
  critical_time_step(const double stiffness_bound, const double cell_mass)
  {
    if (std::isnan(stiffness_bound))
      return 0.;
    if (!(stiffness_bound > 0.))
      return std::numeric_limits<double>::infinity();
    return 2. / std::sqrt(stiffness_bound / cell_mass);
  }
} // namespace clbc::model

#endif
