// cell_stiffness_bound() (stable_time_step.h) for many cells of a TetLattice
// at once: the stability watch's full check and its rechecks.
//
// The same bound, term for term and in the same order (the derivation in
// stable_time_step.h holds as it stands), computed simd::width cells at a
// time: a block of cells is gathered into flat lane-major arrays (per
// cell-edge direction, 1 / L, rt), the bonds' curvatures of the whole block
// go through one vectorised pass (bond_curvatures(): libmvec's exp instead
// of std::exp, the one source of difference beside contraction into FMA:
// the results agree with the scalar bound to round-off, tested), and the 12
// angles' block norms and the two Perron bounds run on vectors, branch-free
// (masks where the scalar code branches). The scalar code gathered each
// cell and took 12 exp and several divisions one by one.
//
// Potentials other than NonlinearSW (F(c) = (c - c0)^2 and G) take the
// scalar cell_stiffness_bound() per cell. Nothing allocates after the
// scratch's first use; no deal.II.
#ifndef clbc_model_stiffness_bounds_h
#define clbc_model_stiffness_bounds_h

#include <clbc/model/force_loop.h>
#include <clbc/model/potential.h>
#include <clbc/model/simd.h>
#include <clbc/model/stable_time_step.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <type_traits>

namespace clbc::model
{
  /// The bonds' curvatures of rt[n] (1 / l0 in il[n]) as
  /// internal::BondCurvatureEvaluator<NonlinearSW> gives them, post-peak
  /// stretch included: dP, d2P, G, dG, d2G per unit rt. Vectorised (libmvec,
  /// 4 lanes) where AVX2 is there and p, q are integers, else bond by bond;
  /// the special values (rt >= r0: zeros; NaN: NaN) are the scalar ones.
  void
  bond_curvatures(const NonlinearSW &potential,
                  const double      *rt,
                  const double      *il,
                  unsigned int       n,
                  double            *dP,
                  double            *d2P,
                  double            *G,
                  double            *dG,
                  double            *d2G);

  /// Work arrays of cell_stiffness_bounds(), one block of cells, sized at
  /// compile time: no allocation.
  struct StiffnessBoundScratch
  {
    /// cells per block: a multiple of any simd::width, the block's 6 x 64
    /// cell-edges small enough for the L1 cache
    static constexpr unsigned int block = 64;
    static constexpr unsigned int n_ce  = 6 * block;
    // per cell-edge, at [e * block + l] (edge e of the block's cell l)
    alignas(64) double u[3][n_ce];
    alignas(64) double iL[n_ce], il[n_ce], rt[n_ce];
    alignas(64) double dP[n_ce], d2P[n_ce], G[n_ce], dG[n_ce], d2G[n_ce];
    // per cell: angle t's c0 at [t * block + l], a, b, and whether a bond
    // length is not a positive finite number (the bound is then +inf)
    alignas(64) double c0[12 * block];
    alignas(64) double a[block], b[block], bad[block];
    // the curvature pass's packed input and output for one group of a
    // block whose cells are of several groups
    alignas(64) double prt[n_ce], pil[n_ce];
    alignas(64) double pdP[n_ce], pd2P[n_ce], pG[n_ce], pdG[n_ce], pd2G[n_ce];
    unsigned int  idx[n_ce];
    unsigned char todo[block];
  };

  namespace internal
  {
    using simd::vdouble;
    typedef long long vlong __attribute__((vector_size(sizeof(vdouble))));
    typedef decltype(vdouble{} < vdouble{}) vmask;

    // std::max, std::min and std::abs lane by lane, with their NaN rules
    // (std::max(a, b) is a < b ? b : a: a NaN first argument stays)
    inline vdouble
    vmax(const vdouble a, const vdouble b)
    {
      return a < b ? b : a;
    }
    inline vdouble
    vmin(const vdouble a, const vdouble b)
    {
      return b < a ? b : a;
    }
    inline vdouble
    vabs(const vdouble a)
    {
      constexpr long long m = 0x7fffffffffffffffLL;
      return (vdouble)((vlong)a & m);
    }
    inline vdouble
    vbroadcast(const double a)
    {
      vdouble v;
      for (int l = 0; l < simd::width; ++l)
        v[l] = a;
      return v;
    }

    /// perron_root_bounds() on simd::width pairs of matrices (upper
    /// triangles in sym4 slots), the same operations; its branches as masks.
    inline void
    perron_root_bounds(const vdouble (&Np)[10],
                       const vdouble (&Nn)[10],
                       vdouble &rho_P,
                       vdouble &rho_Q)
    {
      const vdouble inf = vbroadcast(std::numeric_limits<double>::infinity());
      const vdouble zero{}, one = vbroadcast(1.);
      vdouble       max_P{}, max_Q{}, sum_P{}, sum_Q{}, row_P{}, row_Q{};
      for (int r = 0; r < 4; ++r)
        {
          vdouble rp{}, rq{};
          for (int c = 0; c < 4; ++c)
            {
              const vdouble P = Np[sym4[r][c]], Q = Nn[sym4[r][c]];
              max_P = vmax(max_P, P);
              max_Q = vmax(max_Q, Q);
              sum_P += P;
              sum_Q += Q;
              rp += P;
              rq += Q;
            }
          row_P = vmax(row_P, rp);
          row_Q = vmax(row_Q, rq);
        }
      max_P               = sum_P < inf ? max_P : inf;
      max_Q               = sum_Q < inf ? max_Q : inf;
      const vdouble s_P   = max_P > zero ? one / max_P : zero;
      const vdouble s_Q   = max_Q > zero ? one / max_Q : zero;
      vdouble       zp[4] = {one, one, one, one}, zq[4] = {one, one, one, one};
      vdouble       yp[4], yq[4];
      constexpr int n_iterations = 3;
      for (int it = 0;; ++it)
        {
          for (int r = 0; r < 4; ++r)
            {
              yp[r] = Np[sym4[r][0]] * zp[0] + Np[sym4[r][1]] * zp[1] +
                      Np[sym4[r][2]] * zp[2] + Np[sym4[r][3]] * zp[3];
              yq[r] = Nn[sym4[r][0]] * zq[0] + Nn[sym4[r][1]] * zq[1] +
                      Nn[sym4[r][2]] * zq[2] + Nn[sym4[r][3]] * zq[3];
            }
          if (it + 1 >= n_iterations)
            break;
          for (int r = 0; r < 4; ++r)
            {
              zp[r] = yp[r] * s_P;
              zq[r] = yq[r] * s_Q;
            }
        }
      // the scalar cw(): the first zero z_r with y_r > 0 returns max_row
      const auto cw = [&](const vdouble *y,
                          const vdouble *z,
                          const vdouble  max_entry,
                          const vdouble  max_row) {
        vdouble ratio{};
        vmask   underflow{};
        for (int r = 0; r < 4; ++r)
          {
            const vmask pos = z[r] > zero;
            ratio           = pos ? vmax(ratio, y[r] / z[r]) : ratio;
            underflow |= ~pos & (y[r] > zero);
          }
        const vdouble v = underflow ? max_row : vmin(ratio, max_row);
        return max_entry < inf ? v : inf;
      };
      rho_P = cw(yp, zp, max_P, row_P);
      rho_Q = cw(yq, zq, max_Q, row_Q);
    }

    /// The bound of the simd::width cells at lanes [l0, l0 + width) of the
    /// scratch's block, after its gather and curvature passes: the arithmetic
    /// of cell_stiffness_bound() after the bonds' curvatures, on vectors.
    inline vdouble
    block_bounds(const StiffnessBoundScratch &s, const unsigned int l0)
    {
      constexpr unsigned int K = StiffnessBoundScratch::block;
      const auto    ld = [l0](const double *p) { return simd::load(p + l0); };
      const vdouble zero{};
      const vdouble a = ld(s.a), b = ld(s.b);
      vdouble       u[6][3], iL[6], D1[6], D2[6], G[6], dG[6], d2G[6];
      for (int e = 0; e < 6; ++e)
        {
          for (int k = 0; k < 3; ++k)
            u[e][k] = ld(s.u[k] + e * K);
          iL[e]            = ld(s.iL + e * K);
          const vdouble il = ld(s.il + e * K);
          D1[e]            = a * ld(s.dP + e * K) * il;
          D2[e]            = a * ld(s.d2P + e * K) * il * il;
          G[e]             = ld(s.G + e * K);
          dG[e]            = ld(s.dG + e * K) * il;
          d2G[e]           = ld(s.d2G + e * K) * il * il;
        }
      vdouble Np[10] = {}, Nn[10] = {};
#pragma GCC unroll 12
      for (int t = 0; t < 12; ++t)
        {
          const int     e1 = tet_angle_edges[t][0], e2 = tet_angle_edges[t][1];
          const vdouble c =
            tet_angle_sign[t] *
            (u[e1][0] * u[e2][0] + u[e1][1] * u[e2][1] + u[e1][2] * u[e2][2]);
          const vdouble a1 = iL[e1], a2 = iL[e2], G1 = G[e1], G2 = G[e2],
                        dG1 = dG[e1], dG2 = dG[e2];
          // NonlinearSW::angular: F = d^2, F' = 2 d, F'' = 2
          const vdouble d  = c - ld(s.c0 + t * K);
          const vdouble Fv = d * d, F1 = 2. * d;
          const vdouble G12  = G1 * G2;
          const vdouble bF   = b * Fv;
          const vdouble Wcc  = b * 2. * G12;
          const vdouble aWc  = vabs(b * F1 * G12);
          const vdouble aW12 = vabs(bF * dG1 * dG2);
          const vdouble aWc1 = vabs(b * F1 * dG1 * G2);
          const vdouble aWc2 = vabs(b * F1 * G1 * dG2);
          const vdouble s2   = vmax(zero, 1. - c * c);
          const vdouble sn   = simd::sqrt(s2);
          const vdouble nci =
            simd::sqrt(s2 * vmax(zero, a1 * a1 + a2 * a2 - 2. * c * a1 * a2));
          const vdouble ncj = sn * a1, nck = sn * a2;
          const vdouble ri = aWc1 + aWc2, rj = aWc1, rk = aWc2;
          const vdouble alpha = 0.5 * (vabs(c) + 2. - 0.75 * c * c);
          const vdouble h11   = aWc * alpha * a1 * a1,
                        h22 = aWc * alpha * a2 * a2, h12 = aWc * a1 * a2;
          const vdouble ind[6] = {2. * nci * ri + 2. * aW12 + h11 + h22 +
                                    2. * h12,
                                  nci * rj + ri * ncj + aW12 + h11 + h12,
                                  nci * rk + ri * nck + aW12 + h12 + h22,
                                  2. * ncj * rj + h11,
                                  ncj * rk + rj * nck + aW12 + h12,
                                  2. * nck * rk + h22};
          const vdouble wp = vmax(Wcc, zero), wn = vmax(-Wcc, zero);
          const vdouble nn[6] = {
            nci * nci, nci * ncj, nci * nck, ncj * ncj, ncj * nck, nck * nck};
#pragma GCC unroll 6
          for (int m = 0; m < 6; ++m)
            {
              Np[block_slots.angle[t][m]] += ind[m] + wp * nn[m];
              Nn[block_slots.angle[t][m]] += ind[m] + wn * nn[m];
            }
          D1[e1] += bF * dG1 * G2;
          D1[e2] += bF * G1 * dG2;
          D2[e1] += bF * d2G[e1] * G2;
          D2[e2] += bF * G1 * d2G[e2];
        }
      for (int e = 0; e < 6; ++e)
        {
          const vdouble mp = vmax(vmax(D2[e], zero), D1[e] * iL[e]);
          const vdouble mn = vmax(vmax(-D2[e], zero), -D1[e] * iL[e]);
          for (const int slot : block_slots.edge[e])
            {
              Np[slot] += mp;
              Nn[slot] += mn;
            }
        }
      vdouble rho_P, rho_Q;
      perron_root_bounds(Np, Nn, rho_P, rho_Q);
      const vdouble r = vmax(rho_P, rho_Q);
      return ld(s.bad) != zero ?
               vbroadcast(std::numeric_limits<double>::infinity()) :
               r;
    }

    /// Gathers cells cell(0 .. n - 1) (n <= block) into the scratch's lanes
    /// [0, n_lanes) (n rounded up to simd::width: the last lanes repeat the
    /// last cell), and with `rt_out` their bonds' rt at rt_out[6 c + e].
    /// simd::width cells at a time: positions and constants gathered, one
    /// vector square root and division per edge.
    template <class CellOf>
    inline void
    gather_block(const TetLattice      &lat,
                 const double          *x,
                 const CellOf          &cell,
                 const unsigned int     n,
                 const unsigned int     n_lanes,
                 StiffnessBoundScratch &s,
                 double                *rt_out)
    {
      constexpr unsigned int K = StiffnessBoundScratch::block;
      constexpr int          W = simd::width;
      const vdouble inf = vbroadcast(std::numeric_limits<double>::infinity());
      const vdouble zero{}, one = vbroadcast(1.);
      for (unsigned int l0 = 0; l0 < n_lanes; l0 += W)
        {
          alignas(64) int node[4][W], edge[6][W], c12[W], cw[W];
          for (int l = 0; l < W; ++l)
            {
              const unsigned int c = cell(std::min(l0 + l, n - 1));
              cw[l]                = c;
              c12[l]               = 12 * c;
              for (int v = 0; v < 4; ++v)
                node[v][l] = 3 * lat.cell_nodes[4 * c + v];
              for (int e = 0; e < 6; ++e)
                edge[e][l] = lat.cell_edges[6 * c + e];
            }
          vdouble X[4][3];
          for (int v = 0; v < 4; ++v)
            for (int k = 0; k < 3; ++k)
              X[v][k] = simd::gather(x + k, node[v]);
          vmask bad{};
          for (int e = 0; e < 6; ++e)
            {
              const int i = tet_edge_vertices[e][0],
                        j = tet_edge_vertices[e][1];
              vdouble d[3];
              for (int k = 0; k < 3; ++k)
                d[k] = X[j][k] - X[i][k];
              const vdouble L =
                simd::sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]);
              bad |= ~((L > zero) & (L < inf));
              const vdouble iL = one / L;
              const vdouble il = simd::gather(lat.edge_inv_l0.data(), edge[e]);
              for (int k = 0; k < 3; ++k)
                simd::store(s.u[k] + e * K + l0, d[k] * iL);
              simd::store(s.iL + e * K + l0, iL);
              simd::store(s.il + e * K + l0, il);
              const vdouble rt = L * il;
              simd::store(s.rt + e * K + l0, rt);
              if (rt_out != nullptr)
                for (int l = 0; l < W && l0 + l < n; ++l)
                  rt_out[6 * cw[l] + e] = rt[l];
            }
          for (int t = 0; t < 12; ++t)
            simd::store(s.c0 + t * K + l0,
                        simd::gather(lat.cell_c0.data() + t, c12));
          simd::store(s.a + l0, simd::gather(lat.cell_a.data(), cw));
          simd::store(s.b + l0, simd::gather(lat.cell_b.data(), cw));
          simd::store(s.bad + l0, bad ? one : zero);
        }
    }

    /// The curvatures of the block's lanes [0, n_lanes), group by group
    /// where its cells are of several (packed, passed, unpacked).
    template <class CellOf>
    inline void
    block_curvatures(const NonlinearSW     *potentials,
                     const TetLattice      &lat,
                     const CellOf          &cell,
                     const unsigned int     n,
                     const unsigned int     n_lanes,
                     StiffnessBoundScratch &s)
    {
      constexpr unsigned int K     = StiffnessBoundScratch::block;
      const auto             group = [&](const unsigned int l) {
        return lat.cell_group[cell(std::min(l, n - 1))];
      };
      const int g0        = group(0);
      bool      one_group = true;
      for (unsigned int l = 1; l < n; ++l)
        one_group &= group(l) == g0;
      if (one_group)
        {
          for (unsigned int e = 0; e < 6; ++e)
            {
              const unsigned int o = e * K;
              bond_curvatures(potentials[g0],
                              s.rt + o,
                              s.il + o,
                              n_lanes,
                              s.dP + o,
                              s.d2P + o,
                              s.G + o,
                              s.dG + o,
                              s.d2G + o);
            }
          return;
        }
      std::fill(s.todo, s.todo + n_lanes, 1);
      for (unsigned int first = 0; first < n_lanes; ++first)
        {
          if (!s.todo[first])
            continue;
          const int    g = group(first);
          unsigned int m = 0;
          for (unsigned int l = first; l < n_lanes; ++l)
            if (s.todo[l] && group(l) == g)
              {
                s.todo[l] = 0;
                for (unsigned int e = 0; e < 6; ++e, ++m)
                  {
                    s.idx[m] = e * K + l;
                    s.prt[m] = s.rt[e * K + l];
                    s.pil[m] = s.il[e * K + l];
                  }
              }
          bond_curvatures(
            potentials[g], s.prt, s.pil, m, s.pdP, s.pd2P, s.pG, s.pdG, s.pd2G);
          for (unsigned int j = 0; j < m; ++j)
            {
              const unsigned int i = s.idx[j];
              s.dP[i]              = s.pdP[j];
              s.d2P[i]             = s.pd2P[j];
              s.G[i]               = s.pG[j];
              s.dG[i]              = s.pdG[j];
              s.d2G[i]             = s.pd2G[j];
            }
        }
    }
  } // namespace internal

  /// cell_stiffness_bound() of the cells cells[0 .. n - 1] (cells ==
  /// nullptr: the cells 0 .. n - 1) at positions x (3 per node), each with
  /// its group's potential potentials[lat.cell_group[c]], into bound[c]; with
  /// `rt` also its bonds' rt = L / l0 at rt[6 c + e] (cell_edges order, as
  /// TetLattice::cell_stretches()).
  template <class Potential>
  void
  cell_stiffness_bounds(const Potential       *potentials,
                        const TetLattice      &lat,
                        const double          *x,
                        const unsigned int    *cells,
                        const unsigned int     n,
                        double                *bound,
                        StiffnessBoundScratch &scratch,
                        double                *rt = nullptr)
  {
    const auto cell_at = [cells](const unsigned int i) {
      return cells != nullptr ? cells[i] : i;
    };
    if constexpr (std::is_same_v<Potential, NonlinearSW>)
      {
        constexpr unsigned int K = StiffnessBoundScratch::block;
        constexpr unsigned int W = simd::width;
        static_assert(K % W == 0);
        for (unsigned int i0 = 0; i0 < n; i0 += K)
          {
            const unsigned int m       = std::min(K, n - i0);
            const unsigned int n_lanes = (m + W - 1) / W * W;
            const auto         cell    = [&](const unsigned int l) {
              return cell_at(i0 + l);
            };
            internal::gather_block(lat, x, cell, m, n_lanes, scratch, rt);
            internal::block_curvatures(
              potentials, lat, cell, m, n_lanes, scratch);
            for (unsigned int l0 = 0; l0 < m; l0 += W)
              {
                const simd::vdouble r = internal::block_bounds(scratch, l0);
                for (unsigned int l = l0; l < std::min(l0 + W, m); ++l)
                  bound[cell(l)] = r[l - l0];
              }
          }
      }
    else
      {
        (void)scratch;
        for (unsigned int i = 0; i < n; ++i)
          {
            const unsigned int c = cell_at(i);
            double             xc[12], il[6];
            lat.gather_cell(c, x, xc, il);
            bound[c] = cell_stiffness_bound(potentials[lat.cell_group[c]],
                                            xc,
                                            il,
                                            &lat.cell_c0[12 * c],
                                            lat.cell_a[c],
                                            lat.cell_b[c]);
            if (rt != nullptr)
              lat.cell_stretches(c, x, rt + 6 * c);
          }
      }
  }

  /// The bonds of a cell that its stiffness bound does not depend on (bit j:
  /// bond j in cell_edges order (0,1)(0,2)(0,3)(1,2)(1,3)(2,3)), from its six
  /// rt, each bond's pair cut-off `cut` (NonlinearSW::cutoff(il), post-peak
  /// stretch included) and the group's radial cut-off r0 (the radial factor
  /// G is 0, with all its derivatives, at rt >= r0).
  ///
  /// A bond past both cut-offs has no pair term, and no angle term that has
  /// it as an arm; its length still enters the angle opposite it in each of
  /// its two faces, through that angle's cosine. Where each of those faces
  /// has another bond past r0, that angle's term is 0 too, and no term of
  /// the bound sees the bond: the bound is the same for any length it takes
  /// past `cut`, while the `held` bonds stay past r0 (a cell torn in two,
  /// three bonds against one vertex or four between two pairs: all its
  /// broken bonds are `free`).
  struct DetachedBonds
  {
    unsigned int free = 0; ///< bonds the bound does not see while past cut
    unsigned int held = 0; ///< bonds that must stay past r0 meanwhile
  };
  inline DetachedBonds
  detached_bonds(const double rt[6], const double cut[6], const double r0)
  {
    // the faces as bond masks: (0,1,2) (0,1,3) (0,2,3) (1,2,3)
    constexpr unsigned int face[4] = {0b001011u,
                                      0b010101u,
                                      0b100110u,
                                      0b111000u};
    unsigned int           no_G = 0, no_pair = 0;
    for (unsigned int j = 0; j < 6; ++j)
      {
        no_G |= (rt[j] >= r0 ? 1u : 0u) << j;
        no_pair |= (rt[j] >= r0 && rt[j] >= cut[j] ? 1u : 0u) << j;
      }
    DetachedBonds d;
    for (unsigned int j = 0; j < 6; ++j)
      if ((no_pair >> j) & 1u)
        {
          bool detached = true;
          for (const unsigned int f : face)
            if ((f >> j) & 1u)
              detached &= (f & ~(1u << j) & no_G) != 0u;
          if (detached)
            d.free |= 1u << j;
        }
    d.held = d.free != 0u ? no_G & ~d.free : 0u;
    return d;
  }
} // namespace clbc::model

#endif
