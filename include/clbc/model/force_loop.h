// The hot path: internal forces of a tetrahedral lattice on flat arrays.
//
// Layout (decided here for the static solver and the explicit integrator that
// follows): a bond's reference length is the same in every cell that holds it
// and a cell's calibration only scales its two-body term, so the two-body force
// and the radial factors G, G' are computed once per unique edge (a tet mesh
// has about 1.2 edges per cell against 6 cell-edges), with the edge's two-body
// coefficient the sum of its cells' a (for the energy). The per-cell pass
// reads the edge results for its 12 angle terms and adds its own share a P'
// of its 6 bonds' two-body forces, simd::width cells at a time (see
// internal::cosine_squared_angle_pass), so no force is scattered per edge.
//
// Several materials: each cell has a material group g (0..n_groups-1) with its
// own potential (same type, its own cut-off and shape) and its own a, b. The
// edge terms depend on the cut-off, so an edge is one record per (n0, n1, g):
// an edge on the interface between two groups has two records, each with the
// sum of a over its own group's cells. Edges are stored group-major, so the
// vectorised potential pass runs once per group over a contiguous range.
//
// Nothing here allocates per step or knows about deal.II: callers pass raw
// arrays of current positions and receive raw arrays of forces.
#ifndef clbc_model_force_loop_h
#define clbc_model_force_loop_h

#include <clbc/model/cell_kernel.h>
#include <clbc/model/huge_page_allocator.h>
#include <clbc/model/potential.h>
#include <clbc/model/simd.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <stdexcept>
#include <type_traits>
#include <string>
#include <utility>
#include <vector>

namespace clbc::model
{
  /// Per-cell and per-edge constants of a tetrahedral lattice in local node
  /// numbering 0..n_nodes-1.
  struct TetLattice
  {
    unsigned int        n_nodes = 0;
    std::vector<double> X; ///< reference positions, 3 per node

    /// Edges (one per (n0, n1, group), each with one record while it is in
    /// use, see edge_record), group-major: those of group g are
    /// [group_edge_begin[g], group_edge_begin[g + 1]), within a group in the
    /// order the cells first reach them.
    hot_vector<int> edge_nodes; ///< 2 per edge, first < second
    /// 3 x first node and 3 x second node of each edge: gather offsets
    hot_vector<int>     edge_offset[2];
    hot_vector<double>  edge_inv_l0; ///< 1 / reference length
    std::vector<double> edge_a;      ///< sum of its group's holding cells' a
    /// The stability watch (solvers::StabilityWatch): per edge the window
    /// [lo, hi] of reduced lengths rt = L / l0 within which the cells holding
    /// it need no new full stiffness bound; empty: no watch. The edge passes
    /// keep min over their edges of min(rt - lo, hi - rt) in
    /// EdgeScratch::watch_margin (NaN once an rt is NaN).
    hot_vector<double> edge_watch_lo, edge_watch_hi;
    /// Per edge a squared length (m^2) above which the edge passes list the
    /// edge in EdgeScratch::flagged (the crack bookkeeping's candidates:
    /// lattice::Lattice::crack_candidate_cells); empty: no list.
    hot_vector<double>        edge_flag_L2;
    std::vector<unsigned int> group_edge_begin; ///< n_groups() + 1 offsets
    /// Per group: its edges with a ghost node (see build()) are the last,
    /// [group_edge_split[g], group_edge_begin[g + 1]).
    std::vector<unsigned int> group_edge_split;

    /// 4 per cell, in increasing order: every cell edge (a, b), a < b, then
    /// runs from its lower to its higher node, the direction of its record.
    hot_vector<int> cell_nodes;
    std::vector<int>
      cell_edges; ///< 6 per cell, local edges (0,1)(0,2)(0,3)(1,2)(1,3)(2,3)
    std::vector<int>    cell_group; ///< material group, 0..n_groups()-1
    std::vector<double> cell_a;     ///< two-body constant (J)
    std::vector<double> cell_b;     ///< three-body constant (J)
    std::vector<double>
      cell_c0; ///< 12 per cell: reference cosines, CellTopology order

    /// Where each edge's record lives in EdgeScratch::edges: 8 x its slot
    /// (a double offset). Slots are reused once the cells that read a
    /// record are done (see build()), so there are n_record_slots of them,
    /// fewer than edges.
    hot_vector<int> edge_record;
    unsigned int    n_record_slots = 0;

    /// The angle pass's copy of the cell data, in batches of batch_width
    /// cells, lane-major so that one vector load reads a batch's value:
    /// batch k's slot s of lane l at [(k * slots + s) * batch_width + l].
    /// The last batch is padded with copies of the last cell with b = 0.
    unsigned int       batch_width = 0;
    hot_vector<int>    batch_edge_offset; ///< 6 slots: edge_record
    hot_vector<double> batch_c0;          ///< 12 slots
    /// The same rounded to float (use_single_precision_cosines(): the angle
    /// pass then reads these, and batch_c0 is freed).
    hot_vector<float> batch_c0_single;

    /// The reduced path: the angle pass's reference cosines rounded to
    /// float. Its forces are those of the exact path on a lattice whose
    /// cell_c0 are so rounded (float to double is exact), to round-off.
    void
    use_single_precision_cosines();
    hot_vector<double> batch_a;           ///< 1 slot
    hot_vector<double> batch_b;           ///< 1 slot

    /// Cells come in parts (one unless build() was given more), part p the
    /// cells [part_cell_begin[p], part_cell_begin[p + 1]) and the batches
    /// [part_batch_begin[p], part_batch_begin[p + 1]) (each part padded).
    std::vector<unsigned int> part_cell_begin, part_batch_begin;

    /// The force loop runs chunk by chunk: chunk i is the batches
    /// [chunk_batch_begin[i], chunk_batch_begin[i + 1]) of one part (part p's
    /// chunks [part_chunk_begin[p], part_chunk_begin[p + 1])); its edge passes
    /// compute the records its cells reach first, those of group g and class
    /// k (0: no ghost node, 1: a ghost node) up to
    /// chunk_edge_end[2 n_groups() i + 2 g + k], from where chunk i - 1's
    /// ended (from the class's first record for i = 0). The records are then
    /// still in the L1/L2 cache when the chunk's angle pass loads them.
    static constexpr unsigned int default_chunk_batches = 32;
    std::vector<unsigned int>     part_chunk_begin, chunk_batch_begin;
    std::vector<unsigned int>     chunk_edge_end;
    /// The edges that chunk i computes in group g and class k (see above):
    /// [first, second).
    std::pair<unsigned int, unsigned int>
    chunk_edge_range(const unsigned int i,
                     const unsigned int g,
                     const unsigned int k) const
    {
      const unsigned int n = 2 * n_groups();
      return {i > 0  ? chunk_edge_end[n * (i - 1) + 2 * g + k] :
              k == 0 ? group_edge_begin[g] :
                       group_edge_split[g],
              chunk_edge_end[n * i + 2 * g + k]};
    }

    unsigned int
    n_chunks() const
    {
      return chunk_batch_begin.empty() ? 0 : chunk_batch_begin.size() - 1;
    }

    unsigned int
    n_batches() const
    {
      return batch_b.size() / std::max(batch_width, 1u);
    }
    unsigned int
    n_parts() const
    {
      return part_cell_begin.empty() ? 0 : part_cell_begin.size() - 1;
    }

    unsigned int
    n_cells() const
    {
      return cell_b.size();
    }
    unsigned int
    n_edges() const
    {
      return edge_inv_l0.size();
    }
    /// Number of material groups: one more than the largest cell group (a
    /// group may hold no cell, e.g. on one MPI rank); 0 before build().
    unsigned int
    n_groups() const
    {
      return group_edge_begin.empty() ? 0 : group_edge_begin.size() - 1;
    }

    /// Upper bound on n_groups() accepted by build().
    static constexpr unsigned int max_groups = 1u << 16;

    /// Cell c's current positions xc[12] (from x, 3 per node) and its bonds'
    /// inverse reference lengths il[6], as the generic cell kernel wants them.
    void
    gather_cell(const unsigned int c,
                const double      *x,
                double            *xc,
                double            *il) const
    {
      for (int v = 0; v < 4; ++v)
        for (int k = 0; k < 3; ++k)
          xc[3 * v + k] = x[3 * cell_nodes[4 * c + v] + k];
      for (int e = 0; e < 6; ++e)
        il[e] = edge_inv_l0[cell_edges[6 * c + e]];
    }

    /// The normalised lengths rt = L / l0 of cell c's 6 bonds at positions x
    /// (3 per node), in the order of cell_edges.
    void
    cell_stretches(const unsigned int c, const double *x, double *rt) const
    {
      constexpr int ends[6][2] = {
        {0, 1}, {0, 2}, {0, 3}, {1, 2}, {1, 3}, {2, 3}};
      for (int e = 0; e < 6; ++e)
        {
          const double *xi = x + 3 * cell_nodes[4 * c + ends[e][0]];
          const double *xj = x + 3 * cell_nodes[4 * c + ends[e][1]];
          double        L2 = 0.;
          for (int k = 0; k < 3; ++k)
            L2 += (xj[k] - xi[k]) * (xj[k] - xi[k]);
          rt[e] = std::sqrt(L2) * edge_inv_l0[cell_edges[6 * c + e]];
        }
    }

    /// Builds the arrays from reference positions and cell connectivity
    /// (4 local node indices per cell), per-cell constants a, b and the
    /// cells' material groups (empty: all cells in group 0). For a force
    /// evaluation in stages (MPI: the ghost exchange overlapped with work),
    /// `node_is_ghost` marks the nodes whose positions come last (their
    /// edges are stored after the others of their group) and
    /// `cell_part_begin` splits the cells, in the given order, into parts
    /// (empty: one part); `chunk_batches` sets the chunks' size (the
    /// forces do not depend on it beyond round-off);
    /// `reuse_record_slots = false` gives every edge its own record (for
    /// tests that inspect them after an evaluation). Throws
    /// std::invalid_argument for inconsistent sizes or a group outside
    /// [0, max_groups).
    static TetLattice
    build(unsigned int                     n_nodes,
          const std::vector<double>       &X,
          const std::vector<int>          &cell_nodes,
          const std::vector<double>       &a,
          const std::vector<double>       &b,
          const std::vector<int>          &cell_group      = {},
          const std::vector<std::uint8_t> &node_is_ghost   = {},
          const std::vector<unsigned int> &cell_part_begin = {},
          unsigned int chunk_batches      = default_chunk_batches,
          bool         reuse_record_slots = true);
  };

  /// Scratch of one force evaluation, an edge record per record slot of the
  /// lattice (TetLattice::edge_record): sized once, reused every step.
  ///
  /// The angle pass works with the bonds' half squared lengths H = L^2 / 2:
  /// a cell's angle terms depend on its 6 bond lengths only (the cosine at
  /// vertex i between its bonds p and q is (H_p + H_q - H_o) / (L_p L_q),
  /// o the bond opposite i in the face), so its energy W(H_1..H_6) gives the
  /// forces as dW/dH_e times the bond vectors d_e, with no per-angle vector
  /// algebra (see internal::angle_vertex).
  struct EdgeScratch
  {
    /// One cache line per record, loaded whole by the angle pass.
    struct alignas(64) Edge
    {
      double inv_L; ///< 1 / L
      double H;     ///< L^2 / 2
      double G;     ///< radial factor of the angle terms
      /// (dG/dH) / (2 G), set to 0 where G = 0 (see angle_vertex): exact as
      /// long as dG vanishes with G, as for G = exp(gamma / (rt - r0) - ..)
      /// (dG/drt = -gamma G / (rt - r0)^2) and beyond the cut-off
      double R;
      double d[3]; ///< bond vector, second node minus first
      double dPH;  ///< dP/dH per unit a: dP/drt / (l0 L)
    };
    hot_vector<Edge> edges;

    /// The edge passes run over blocks of at most `block` edges, with the
    /// block's geometry, the potential's input rt = L / l0 and its results
    /// dP/drt, G, dG/drt in these arrays (SoA for the vectorised passes,
    /// small enough to stay in the L1 cache).
    static constexpr unsigned int block = 128;
    struct alignas(64) Block
    {
      double d0[block], d1[block], d2[block], L2[block];
      double rt[block], dP[block], G[block], dG[block];
    } soa;

    /// The angle pass's node forces, 4 doubles per node (x, y, z and a pad
    /// that collects junk): one 256-bit load, subtract and store per cell
    /// node instead of three scalar ones. Zeroed before a part, added to the
    /// caller's forces (3 per node) after it.
    struct alignas(32) NodeForce
    {
      double v[4];
    };
    hot_vector<NodeForce> node_force;

    /// min of min(rt - edge_watch_lo, edge_watch_hi - rt) (TetLattice) over
    /// the edges evaluated since it was last reset (+inf), NaN if an rt was
    /// NaN.
    double watch_margin = std::numeric_limits<double>::infinity();
    /// The edges among those that left their windows (rt outside [lo, hi]
    /// or NaN) with their rt, in the order evaluated: a trip's recheck
    /// starts from them instead of testing every edge again (and finds the
    /// cells that left their own windows from the rt alone). Appended to by
    /// the blocks whose margin is negative only, so it costs nothing while no
    /// bond trips.
    struct WatchOut
    {
      unsigned int edge;
      double       rt;
    };
    std::vector<WatchOut> watch_out;
    /// The edges evaluated whose squared length is above
    /// TetLattice::edge_flag_L2, in the order evaluated (blocks without one
    /// cost a compare per edge), while list_flagged (off by default: the
    /// time loop asks for it on the steps that read it). Both lists are
    /// emptied when an evaluation starts (part 0).
    std::vector<unsigned int> flagged;
    bool                      list_flagged = false;

    void
    resize(const unsigned int n_record_slots, const unsigned int n_nodes)
    {
      edges.resize(n_record_slots);
      node_force.resize(n_nodes);
    }
  };

  namespace internal
  {
    // For each local vertex: its three edges (toward other vertices in
    // increasing order) and whether the edge points away from it.
    constexpr int  tet_vertex_edge[4][3] = {{0, 1, 2},
                                            {0, 3, 4},
                                            {1, 3, 5},
                                            {2, 4, 5}};
    constexpr bool tet_vertex_out[4][3]  = {{true, true, true},
                                            {false, true, true},
                                            {false, false, true},
                                            {false, false, false}};
    constexpr int  tet_edge_ends[6][2] =
      {{0, 1}, {0, 2}, {0, 3}, {1, 2}, {1, 3}, {2, 3}};
    constexpr int tet_vertex_other[4][3] = {{1, 2, 3},
                                            {0, 2, 3},
                                            {0, 1, 3},
                                            {0, 1, 2}};

    // For each local vertex and each of its pairs of edges (0,1) (0,2) (1,2):
    // the edge opposite it, between the pair's far nodes.
    constexpr int tet_vertex_opposite[4][3] = {{3, 4, 5},
                                               {1, 2, 5},
                                               {0, 2, 4},
                                               {0, 1, 3}};

    /// The three angle terms b (c - c0)^2 G_p G_q at vertex i of a batch of
    /// cells, their derivatives in the half squared lengths H added to T
    /// (T_e = dW/dH_e) and twice their energy to `energy2`. With o the edge
    /// opposite the pair (p, q) and ipq = 1 / (L_p L_q):
    ///   c = (H_p + H_q - H_o) ipq,
    ///   dc/dH_p = ipq - c / L_p^2,   dc/dH_o = -ipq,
    /// and with R = (dG/dH) / (2 G) per edge (so that 2 b d^2 G_q dG_p/dH_p
    /// = X d R_p, X = 2 b d G_p G_q = dW_t/dc):
    ///   dW_t/dH_p = X (ipq - c / L_p^2 + d R_p),   dW_t/dH_o = -X ipq:
    /// 15 multiply-adds per angle, none of them on vectors. The factor 2 of
    /// 2 b d is folded into b2 = 2 b. A broken bond has G = 0, so X = 0 in
    /// both its angles (and R = 0).
    template <int i, bool compute_energy, class V, class C0>
    inline __attribute__((always_inline)) void
    angle_vertex(const V (&iL)[6],
                 const V (&Q)[6], // 1 / L^2
                 const V (&H)[6],
                 const V (&G)[6],
                 const V (&R)[6],
                 const C0     *c0,
                 const V       b2,
                 V (&T)[6],
                 V &energy2)
    {
      constexpr int W = sizeof(V) / sizeof(double);
      // pairs t = (0,1), (0,2), (1,2) of the vertex's edges
      constexpr int p[3] = {0, 0, 1}, q[3] = {1, 2, 2};
      for (int t = 0; t < 3; ++t)
        {
          const int ep = tet_vertex_edge[i][p[t]];
          const int eq = tet_vertex_edge[i][q[t]];
          const int eo = tet_vertex_opposite[i][t];
          V c0t;
          if constexpr (std::is_same_v<C0, float>)
            {
              // the reduced path: W floats, widened (exactly)
              typedef float VF __attribute__((vector_size(W * sizeof(float))));
              VF c0f;
              std::memcpy(&c0f, c0 + (3 * i + t) * W, sizeof(VF));
              c0t = __builtin_convertvector(c0f, V);
            }
          else
            std::memcpy(&c0t, c0 + (3 * i + t) * W, sizeof(V));
          const V ipq = iL[ep] * iL[eq];
          const V c   = (H[ep] + H[eq] - H[eo]) * ipq;
          const V d   = c - c0t;
          const V bd2 = b2 * d;                // 2 b d
          const V X   = bd2 * (G[ep] * G[eq]); // dW_t/dc
          if constexpr (compute_energy)
            energy2 += X * d; // 2 b d^2 G_p G_q
          T[ep] += X * (ipq - c * Q[ep] + d * R[ep]);
          T[eq] += X * (ipq - c * Q[eq] + d * R[eq]);
          T[eo] -= X * ipq;
        }
    }
  } // namespace internal

  namespace internal
  {
    /// The angle pass of add_internal_forces() for F(c) = (c - c0)^2: adds
    /// the angle terms' forces to `force` and returns their energy when
    /// compute_energy (else 0). The energy's products feed no force term and
    /// take none of the force terms' multiply-adds (the one product the
    /// energy shares, X = 2 b d G_p G_q, only ever feeds multiplications), so
    /// both instantiations give the same forces bit for bit (tested:
    /// model.ForceLoop.*).
    template <class Potential, bool compute_energy, class C0>
    __attribute__((noinline)) double
    cosine_squared_angle_pass(const TetLattice  &lat,
                              EdgeScratch       &scratch,
                              const unsigned int part,
                              const unsigned int k_begin,
                              const unsigned int k_end)
    {
      // The 12 angle terms, simd::width cells at a time: each batch loads
      // its cells' 6 edge records, sums dW/dH per bond (its share of the
      // two-body term and the angle terms of angle_vertex()), forms the node
      // gradients from the bond vectors and scatters them (scalar: cells
      // share nodes).
      using simd::vdouble;
      constexpr int W = simd::width;
      if (lat.batch_width != W)
        throw std::logic_error(
          "add_internal_forces: the lattice was built for batches of " +
          std::to_string(lat.batch_width) + " cells, this code computes " +
          std::to_string(W));
      const double *const rec =
        reinterpret_cast<const double *>(scratch.edges.data());
      EdgeScratch::NodeForce *const nf      = scratch.node_force.data();
      const int *const              cn      = lat.cell_nodes.data();
      const unsigned int            c_first = lat.part_cell_begin[part];
      const unsigned int            c_end   = lat.part_cell_begin[part + 1];
      const unsigned int            k_first = lat.part_batch_begin[part];
      vdouble                       en2{};
      for (unsigned int k = k_begin; k < k_end; ++k)
        {
          const int *const eo = &lat.batch_edge_offset[6 * W * k];
          const vdouble    a  = simd::load(&lat.batch_a[W * k]);
          vdouble          iL[6], Q[6], H[6], G[6], R[6], T[6];
          for (int e = 0; e < 6; ++e)
            {
              vdouble r[5];
              simd::load_record_heads(rec, eo + W * e, r);
              iL[e] = r[0];
              Q[e]  = r[0] * r[0];
              H[e]  = r[1];
              G[e]  = r[2];
              R[e]  = r[3];
              // the cell's two-body term a P(L / l0) on edge e
              T[e] = a * r[4];
            }
          const C0 *c0;
          if constexpr (std::is_same_v<C0, float>)
            c0 = &lat.batch_c0_single[12 * W * k];
          else
            c0 = &lat.batch_c0[12 * W * k];
          const vdouble       b2 = 2. * simd::load(&lat.batch_b[W * k]);
          angle_vertex<0, compute_energy>(iL, Q, H, G, R, c0, b2, T, en2);
          angle_vertex<1, compute_energy>(iL, Q, H, G, R, c0, b2, T, en2);
          angle_vertex<2, compute_energy>(iL, Q, H, G, R, c0, b2, T, en2);
          angle_vertex<3, compute_energy>(iL, Q, H, G, R, c0, b2, T, en2);
          // dH_e/dx is +d_e at the edge's higher node, -d_e at the lower:
          // per cell, its 4 node forces (256-bit rows) take -T_e d_e at the
          // higher node and +T_e d_e at the lower, with d_e read from the
          // record's upper half (d and dP/dH: the pad takes T_e dP/dH)
          alignas(64) double Ts[6][W];
          for (int e = 0; e < 6; ++e)
            simd::store(Ts[e], T[e]);
          const unsigned int c_begin = c_first + W * (k - k_first);
          const unsigned int n_lanes =
            std::min<unsigned int>(W, c_end - c_begin);
          for (unsigned int l = 0; l < n_lanes; ++l)
            {
              const int *const nodes = cn + 4 * (c_begin + l);
              simd::vdouble4  *f[4];
              simd::vdouble4   F[4];
              for (int a = 0; a < 4; ++a)
                {
                  f[a] = reinterpret_cast<simd::vdouble4 *>(nf + nodes[a]);
                  F[a] = *f[a];
                }
              for (int e = 0; e < 6; ++e)
                {
                  const simd::vdouble4 t = simd::broadcast4(Ts[e][l]) *
                                           simd::load4(rec + eo[W * e + l] + 4);
                  F[tet_edge_ends[e][1]] -= t;
                  F[tet_edge_ends[e][0]] += t;
                }
              for (int a = 0; a < 4; ++a)
                *f[a] = F[a];
            }
        }
      return 0.5 * simd::sum(en2);
    }
  } // namespace internal

  /// The generic cell kernel (energy, and gradient / exact Hessian when the
  /// pointers are given) for cell c of the lattice at positions x (3 per node).
  /// With several material groups pass the cell's own group's potential,
  /// potentials[lat.cell_group[c]].
  template <class Potential>
  CellDiagnostics
  evaluate_tet(const Potential   &potential,
               const TetLattice  &lat,
               const unsigned int c,
               const double      *x,
               double            *grad,
               double            *hess)
  {
    double xc[12], il[6];
    lat.gather_cell(c, x, xc, il);
    return evaluate_cell(potential,
                         CellTopology::tetrahedron(),
                         xc,
                         il,
                         &lat.cell_c0[12 * c],
                         lat.cell_a[c],
                         lat.cell_b[c],
                         grad,
                         hess);
  }

  namespace internal
  {
    /// The edge passes over the n <= EdgeScratch::block edges from e0 (of one
    /// group), with its potential: bond geometry, the potential's radial
    /// factors and two-body derivative into the edges' records and, for a
    /// generic angular(), the two-body forces. Returns the bonds' strain
    /// energy when compute_energy, else 0.
    template <class Potential, bool compute_energy>
    double
    edge_block_terms(const Potential   &potential,
                     const TetLattice  &lat,
                     const double      *x,
                     double            *force,
                     EdgeScratch       &scratch,
                     const unsigned int e0,
                     const unsigned int n)
    {
      using simd::vdouble;
      constexpr unsigned int W = simd::width;
      double *const    rec   = reinterpret_cast<double *>(scratch.edges.data());
      const int *const ro    = lat.edge_record.data() + e0;
      const int *const en    = lat.edge_nodes.data() + 2 * e0;
      const int *const o0    = lat.edge_offset[0].data() + e0;
      const int *const o1    = lat.edge_offset[1].data() + e0;
      const double *const il = lat.edge_inv_l0.data() + e0;
      EdgeScratch::Block &B  = scratch.soa;
      const bool          watch = !lat.edge_watch_lo.empty();
      const double *const watch_lo =
        watch ? lat.edge_watch_lo.data() + e0 : nullptr;
      const double *const watch_hi =
        watch ? lat.edge_watch_hi.data() + e0 : nullptr;
      vdouble margin, nan_rt{};
      for (int l = 0; l < static_cast<int>(W); ++l)
        margin[l] = std::numeric_limits<double>::infinity();
      // Pass 1: geometry, simd::width edges at a time (positions gathered,
      // one vector square root), the rest one by one.
      unsigned int j = 0;
      for (; j + W <= n; j += W)
        {
          const vdouble d0 = simd::gather(x, o1 + j) - simd::gather(x, o0 + j);
          const vdouble d1 =
            simd::gather(x + 1, o1 + j) - simd::gather(x + 1, o0 + j);
          const vdouble d2 =
            simd::gather(x + 2, o1 + j) - simd::gather(x + 2, o0 + j);
          const vdouble L2 = d0 * d0 + d1 * d1 + d2 * d2;
          simd::store(B.d0 + j, d0);
          simd::store(B.d1 + j, d1);
          simd::store(B.d2 + j, d2);
          simd::store(B.L2 + j, L2);
          const vdouble rt = simd::sqrt(L2) * simd::load(il + j);
          simd::store(B.rt + j, rt);
          if (watch)
            {
              // the smallest margin; a NaN rt (the only way to a NaN
              // margin: the windows are finite or +-inf) is kept apart, off
              // the minimum's chain
              const vdouble lo = rt - simd::load(watch_lo + j);
              const vdouble hi = simd::load(watch_hi + j) - rt;
              const vdouble m  = lo < hi ? lo : hi;
              margin           = m < margin ? m : margin;
              nan_rt           = rt != rt ? rt : nan_rt;
            }
        }
      for (; j < n; ++j)
        {
          const double *x0 = x + 3 * en[2 * j], *x1 = x + 3 * en[2 * j + 1];
          B.d0[j] = x1[0] - x0[0];
          B.d1[j] = x1[1] - x0[1];
          B.d2[j] = x1[2] - x0[2];
          B.L2[j] = B.d0[j] * B.d0[j] + B.d1[j] * B.d1[j] + B.d2[j] * B.d2[j];
          B.rt[j] = std::sqrt(B.L2[j]) * il[j];
        }
      if (watch)
        {
          double m = std::numeric_limits<double>::infinity();
          for (int l = 0; l < static_cast<int>(W); ++l)
            {
              if (margin[l] < m)
                m = margin[l];
              if (nan_rt[l] != nan_rt[l])
                m = nan_rt[l];
            }
          for (unsigned int k = j - (n % W); k < n; ++k)
            {
              const double d =
                std::min(B.rt[k] - watch_lo[k], watch_hi[k] - B.rt[k]);
              if (d < m || d != d)
                m = d;
            }
          if (!(m >= 0.)) // rare: a bond of this block left its window
            for (unsigned int k = 0; k < n; ++k)
              {
                // the margin's own test, NaN included
                const double lo = B.rt[k] - watch_lo[k];
                const double hi = watch_hi[k] - B.rt[k];
                if (!((lo < hi ? lo : hi) >= 0.))
                  scratch.watch_out.push_back({e0 + k, B.rt[k]});
              }
          // once NaN, the margin stays NaN until reset
          const double before  = scratch.watch_margin;
          scratch.watch_margin = before != before ? before :
                                 (m < before || m != m) ? m :
                                                          before;
        }
      if (scratch.list_flagged && !lat.edge_flag_L2.empty())
        {
          const double *const bound = lat.edge_flag_L2.data() + e0;
          bool                any   = false;
#pragma omp simd reduction(| : any)
          for (unsigned int k = 0; k < n; ++k)
            any |= B.L2[k] > bound[k];
          if (any)
            for (unsigned int k = 0; k < n; ++k)
              if (B.L2[k] > bound[k])
                scratch.flagged.push_back(e0 + k);
        }
      // Pass 2: the potential's exponentials, vectorised; with a post-peak
      // law the bonds past the peak (few but in a crack's process zone) take
      // their two-body force at the stretched rt' (PostPeakStretch), one by
      // one
      potential.edge_terms_batch(B.rt, n, B.dP, B.G, B.dG);
      if constexpr (Potential::has_radial_factor)
        if (potential.stretch().active())
          {
            const double rp = potential.stretch().rt_p;
            for (j = 0; j < n; ++j)
              if (B.rt[j] > rp)
                B.dP[j] = potential.pair_force(B.rt[j], il[j]);
          }
      // Pass 3: the records, W at a time, transposed in registers:
      // 1/L = l0^-1 / rt, dG/dH = dG/drt / (l0 L), dP/dH = dP/drt / (l0 L);
      // R = (dG/dH) / (2 G) (not a length's derivative: 0 where G = 0)
      const auto record = [&](const auto il0, const unsigned int j, auto &f) {
        using T       = std::remove_reference_t<decltype(f[0])>;
        const auto ld = [j](const double *p) {
          if constexpr (std::is_same_v<T, double>)
            return p[j];
          else
            return simd::load(p + j);
        };
        const T iL = il0 / ld(B.rt);
        const T s  = il0 * iL;
        f[0]       = iL;
        f[1]       = 0.5 * ld(B.L2);
        const T Gv = ld(B.G);
        f[2]       = Gv;
        f[3]       = Gv > 0. ? (0.5 * s) * ld(B.dG) / Gv : T{};
        f[4]       = ld(B.d0);
        f[5]       = ld(B.d1);
        f[6]       = ld(B.d2);
        f[7]       = s * ld(B.dP);
      };
      for (j = 0; j + W <= n; j += W)
        {
          vdouble f[8];
          record(simd::load(il + j), j, f);
          simd::store_records(rec, ro + j, f);
        }
      for (; j < n; ++j)
        {
          double f[8];
          record(il[j], j, f);
          std::memcpy(rec + ro[j], f, sizeof(f));
        }
      // the energy is the strain energy, W - W(rest): each bond's term
      // taken relative to its (cohesive, negative) value at rest, where it
      // is small; the two-body forces here only for a generic angular(), the
      // closed-form angle pass adds each cell's share a_c dP/dH d itself (no
      // scatter per edge)
      double energy = 0.;
      if constexpr (compute_energy)
        {
          double *P = B.dG; // spent: the records are written
          potential.pair_values_batch(B.rt, n, il, P);
          // the energy at rest the same way, so that a bond at rest adds 0
          // exactly (the batch's lanes of 4 and its scalar tail round
          // differently)
          const double ones[4] = {1., 1., 1., 1.};
          double       rest[4];
          potential.pair_values_batch(ones, 4, ones, rest);
          const double       P_tail = potential.pair(1., 1.).v;
          const unsigned int n4     = n - n % 4;
          for (j = 0; j < n; ++j)
            energy += lat.edge_a[e0 + j] * (P[j] - (j < n4 ? rest[0] : P_tail));
        }
      if constexpr (!Potential::cosine_squared_angles)
        for (j = 0; j < n; ++j)
          {
            const EdgeScratch::Edge &E =
              scratch.edges[lat.edge_record[e0 + j] / 8];
            const double f = lat.edge_a[e0 + j] * E.dPH;
            for (int k = 0; k < 3; ++k)
              {
                force[3 * en[2 * j] + k] += f * E.d[k];
                force[3 * en[2 * j + 1] + k] -= f * E.d[k];
              }
          }
      return energy;
    }

  } // namespace internal

  namespace internal
  {
    /// The angle pass over the batches [k_begin, k_end) of part `part` (and,
    /// for F(c) = (c - c0)^2, their two-body terms), from the records the edge
    /// passes left in `scratch` for all their edges. Returns the angle (and
    /// two-body) terms' energy when compute_energy, else 0.
    template <class Potential, bool compute_energy>
    double
    angle_terms(const TetLattice  &lat,
                EdgeScratch       &scratch,
                double            *force,
                const unsigned int part,
                const unsigned int k_begin,
                const unsigned int k_end)
    {
      // The angle pass serves the cells of all groups with one angular(): it
      // must not depend on the potential's constants.
      static_assert(std::is_same_v<decltype(&Potential::angular),
                                   Derivs2 (*)(double, double)>,
                    "Potential::angular must be a static function");
      using namespace internal;
      if constexpr (Potential::cosine_squared_angles)
        {
          if (!lat.batch_c0_single.empty())
            return cosine_squared_angle_pass<Potential, compute_energy, float>(
              lat, scratch, part, k_begin, k_end);
          return cosine_squared_angle_pass<Potential, compute_energy, double>(
            lat, scratch, part, k_begin, k_end);
        }
      else
        {
          double                         energy = 0.;
          const EdgeScratch::Edge *const es     = scratch.edges.data();
          // the batches' cells
          const unsigned int c_part = lat.part_cell_begin[part];
          const unsigned int k_part = lat.part_batch_begin[part];
          const unsigned int c_first =
            c_part + lat.batch_width * (k_begin - k_part);
          const unsigned int n_cells =
            std::min(lat.part_cell_begin[part + 1],
                     c_part + lat.batch_width * (k_end - k_part));
          // The 12 angle terms, cells in batches of `lanes`: gathered into
          // small lane-major arrays so the arithmetic vectorises (AVX2: 4 cells
          // at once); the scatter to the nodes stays scalar (cells share
          // nodes).
          constexpr int       lanes = 4;
          const int *const    cn    = lat.cell_nodes.data();
          const int *const    ce    = lat.cell_edges.data();
          const double *const c0s   = lat.cell_c0.data();
          for (unsigned int c_begin = c_first; c_begin < n_cells;
               c_begin += lanes)
            {
              const unsigned int n_lanes =
                std::min<unsigned int>(lanes, n_cells - c_begin);
              alignas(64) double v[6][3][lanes], iL[6][lanes], G[6][lanes],
                dG[6][lanes];
              alignas(64) double b[lanes], c0[12][lanes], g[4][3][lanes] = {};
              alignas(64) double en[lanes] = {};
              for (int l = 0; l < lanes; ++l)
                {
                  // padding lanes repeat the last cell with b = 0: they add
                  // nothing
                  const unsigned int c =
                    c_begin + std::min<int>(l, n_lanes - 1);
                  for (int k = 0; k < 6; ++k)
                    {
                      const EdgeScratch::Edge &E =
                        es[lat.edge_record[ce[6 * c + k]] / 8];
                      v[k][0][l] = E.d[0] * E.inv_L;
                      v[k][1][l] = E.d[1] * E.inv_L;
                      v[k][2][l] = E.d[2] * E.inv_L;
                      iL[k][l]   = E.inv_L;
                      G[k][l]    = E.G;
                      dG[k][l]   = 2. * E.R * E.G / E.inv_L; // dG/dL
                    }
                  for (int t = 0; t < 12; ++t)
                    c0[t][l] = c0s[12 * c + t];
                  b[l] = l < static_cast<int>(n_lanes) ? lat.cell_b[c] : 0.;
                }
              for (int i = 0; i < 4; ++i)
                {
                  constexpr int pairs[3][2] = {{0, 1}, {0, 2}, {1, 2}};
                  for (int t = 0; t < 3; ++t)
                    {
                      const int p = pairs[t][0], q = pairs[t][1];
                      const int ep    = tet_vertex_edge[i][p],
                                eq    = tet_vertex_edge[i][q];
                      const double sp = tet_vertex_out[i][p] ? 1. : -1.;
                      const double sq = tet_vertex_out[i][q] ? 1. : -1.;
                      const int    jp = tet_vertex_other[i][p],
                                jq    = tet_vertex_other[i][q];
#pragma omp simd
                      for (int l = 0; l < lanes; ++l)
                        {
                          const double wp[3] = {sp * v[ep][0][l],
                                                sp * v[ep][1][l],
                                                sp * v[ep][2][l]};
                          const double wq[3] = {sq * v[eq][0][l],
                                                sq * v[eq][1][l],
                                                sq * v[eq][2][l]};
                          const double cs =
                            wp[0] * wq[0] + wp[1] * wq[1] + wp[2] * wq[2];
                          const double Gpq = G[ep][l] * G[eq][l];
                          // a broken bond has G = dG = 0: the term vanishes, no
                          // branch
                          const Derivs2 F =
                            Potential::angular(cs, c0[3 * i + t][l]);
                          if constexpr (compute_energy)
                            en[l] += b[l] * F.v * Gpq;
                          const double Wc = b[l] * F.d1 * Gpq;
                          const double Wp = b[l] * F.v * dG[ep][l] * G[eq][l];
                          const double Wq = b[l] * F.v * G[ep][l] * dG[eq][l];
                          for (int k = 0; k < 3; ++k)
                            {
                              const double gp =
                                Wc * (wq[k] - cs * wp[k]) * iL[ep][l] +
                                Wp * wp[k];
                              const double gq =
                                Wc * (wp[k] - cs * wq[k]) * iL[eq][l] +
                                Wq * wq[k];
                              g[jp][k][l] += gp;
                              g[jq][k][l] += gq;
                              g[i][k][l] -= gp + gq;
                            }
                        }
                    }
                }
              for (unsigned int l = 0; l < n_lanes; ++l)
                {
                  const unsigned int c = c_begin + l;
                  for (int a = 0; a < 4; ++a)
                    {
                      double *f = force + 3 * cn[4 * c + a];
                      f[0] -= g[a][0][l];
                      f[1] -= g[a][1][l];
                      f[2] -= g[a][2][l];
                    }
                  if constexpr (compute_energy)
                    energy += en[l];
                }
            }
          return energy;
        }
    }
  } // namespace internal

  /// The forces of the cells of part `part` (all their terms) added to
  /// `force`, chunk by chunk: the edge passes for the records the chunk's
  /// cells reach first, then the chunk's angle pass. The parts must be
  /// evaluated in order, each once (a part computes the records the later
  /// ones share). Part p reads the positions of ghost nodes only if its
  /// cells have one (TetLattice::build: the staged evaluation). Returns the
  /// part's strain energy when compute_energy, else 0.
  template <class Potential, bool compute_energy = false>
  double
  add_part_forces(const Potential   *potentials,
                  const TetLattice  &lat,
                  const double      *x,
                  double            *force,
                  EdgeScratch       &scratch,
                  const unsigned int part)
  {
    scratch.resize(lat.n_record_slots, lat.n_nodes);
    if (part == 0)
      {
        scratch.watch_out.clear();
        scratch.flagged.clear();
      }
    const unsigned int i_begin = lat.part_chunk_begin[part];
    const unsigned int i_end   = lat.part_chunk_begin[part + 1];
    if (i_begin == i_end)
      return 0.;
    // the closed-form angle pass accumulates in scratch.node_force
    constexpr bool padded = Potential::cosine_squared_angles;
    if constexpr (padded)
      std::memset(static_cast<void *>(scratch.node_force.data()),
                  0,
                  sizeof(EdgeScratch::NodeForce) * lat.n_nodes);
    double energy = 0.;
    for (unsigned int i = i_begin; i < i_end; ++i)
      {
        for (unsigned int g = 0; g < lat.n_groups(); ++g)
          for (unsigned int k = 0; k < 2; ++k)
            {
              const auto [begin, end] = lat.chunk_edge_range(i, g, k);
              for (unsigned int e = begin; e < end; e += EdgeScratch::block)
                energy += internal::edge_block_terms<Potential, compute_energy>(
                  potentials[g],
                  lat,
                  x,
                  force,
                  scratch,
                  e,
                  std::min(end - e, EdgeScratch::block));
            }
        energy += internal::angle_terms<Potential, compute_energy>(
          lat,
          scratch,
          force,
          part,
          lat.chunk_batch_begin[i],
          lat.chunk_batch_begin[i + 1]);
      }
    if constexpr (padded)
      for (unsigned int n = 0; n < lat.n_nodes; ++n)
        for (int k = 0; k < 3; ++k)
          force[3 * n + k] += scratch.node_force[n].v[k];
    return energy;
  }

  /// Adds the internal forces f = -dW/dx of all cells to `force` (3 per node)
  /// for current positions x (3 per node), with potentials[g] the potential
  /// of material group g (lat.n_groups() of them). Returns the strain energy
  /// W - W(rest) when compute_energy, else 0.
  template <class Potential, bool compute_energy = false>
  double
  add_internal_forces(const Potential  *potentials,
                      const TetLattice &lat,
                      const double     *x,
                      double           *force,
                      EdgeScratch      &scratch)
  {
    double energy = 0.;
    for (unsigned int p = 0; p < lat.n_parts(); ++p)
      energy += add_part_forces<Potential, compute_energy>(
        potentials, lat, x, force, scratch, p);
    return energy;
  }

  /// The same for a lattice of one material group (all cells in group 0).
  /// (Not for pointers: a non-const Potential* must reach the overload above.)
  template <class Potential,
            bool compute_energy                                  = false,
            std::enable_if_t<!std::is_pointer_v<Potential>, int> = 0>
  double
  add_internal_forces(const Potential  &potential,
                      const TetLattice &lat,
                      const double     *x,
                      double           *force,
                      EdgeScratch      &scratch)
  {
    if (lat.n_groups() > 1)
      throw std::invalid_argument(
        "add_internal_forces: the lattice has " +
        std::to_string(lat.n_groups()) +
        " material groups: pass one potential per group");
    return add_internal_forces<Potential, compute_energy>(
      &potential, lat, x, force, scratch);
  }
} // namespace clbc::model

#endif
