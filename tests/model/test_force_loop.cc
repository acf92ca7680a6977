// The edge-based hot path against the generic cell kernel summed over cells,
// each cell with its own material group's potential; its energy against
// central differences of itself; broken bonds; the per-group edge records.
#include <clbc/model/cell_kernel.h>
#include <clbc/model/force_loop.h>
#include <clbc/model/fracture_law.h>
#include <clbc/model/structured_lattice.h>

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdint>
#include <map>
#include <random>
#include <set>
#include <tuple>

using namespace clbc::model;

namespace
{
  constexpr double eps = std::numeric_limits<double>::epsilon();

  // A lattice with its inputs, kept to build the reference independently of
  // TetLattice::build.
  struct Case
  {
    std::vector<double> X;
    std::vector<int>    cells;
    std::vector<double> a, b;
    std::vector<int>    group; // empty: one group
    TetLattice          lat;

    unsigned
    n_cells() const
    {
      return cells.size() / 4;
    }
    int
    group_of(unsigned c) const
    {
      return group.empty() ? 0 : group[c];
    }
  };

  // Structured mesh, cells with centroid x < x_split in group 0 and the rest
  // in group 1 (x_split = infinity: one group, built without groups);
  // material of group g: E[g], nu[g], potential pots[g].
  template <class Pot>
  Case
  make_case(const std::vector<Pot>    &pots,
            const std::vector<double> &E,
            const std::vector<double> &nu,
            double                     x_split)
  {
    const StructuredTetMesh mesh(3, 0.12, 3);
    Case                    s;
    s.X              = mesh.X;
    s.cells          = mesh.cells;
    const unsigned n = s.n_cells();
    s.a.resize(n);
    s.b.resize(n);
    if (std::isfinite(x_split))
      s.group.resize(n);
    for (unsigned c = 0; c < n; ++c)
      {
        double Xc[12], cx = 0.;
        for (int v = 0; v < 4; ++v)
          for (int k = 0; k < 3; ++k)
            Xc[3 * v + k] = s.X[3 * s.cells[4 * c + v] + k];
        for (int v = 0; v < 4; ++v)
          cx += 0.25 * Xc[3 * v];
        const int g = cx < x_split ? 0 : 1;
        if (!s.group.empty())
          s.group[c] = g;
        EXPECT_GT(tetrahedron_volume(Xc), 0.);
        pots[g].calibrate(
          E[g], nu[g], tetrahedron_volume(Xc), 4, s.a[c], s.b[c]);
      }
    s.lat = TetLattice::build(s.X.size() / 3, s.X, s.cells, s.a, s.b, s.group);
    return s;
  }

  std::vector<double>
  deformed(const std::vector<double> &X,
           double                     strain_z,
           double                     strain_lateral,
           double                     noise)
  {
    std::mt19937                           rng(5);
    std::uniform_real_distribution<double> u(-noise, noise);
    std::vector<double>                    x(X.size());
    for (unsigned i = 0; i < X.size(); ++i)
      x[i] = X[i] * (1. + (i % 3 == 2 ? strain_z : strain_lateral)) + u(rng);
    return x;
  }

  // What check() saw, for the callers' own assertions.
  struct Seen
  {
    std::vector<unsigned> broken;    // per group: edge records with rt >= r0
    std::vector<double>   rt, dP, G; // per edge record: rt, dP/dH, G
  };

  // No two edges that share a record slot are in use at the same time: the
  // chunks whose cells read one edge (from its first to its last) and those
  // of the other do not overlap.
  void
  expect_slots_outlive_their_readers(const TetLattice &lat)
  {
    const unsigned int W = lat.batch_width;
    std::vector<int>   cell_chunk(lat.n_cells(), -1);
    for (unsigned p = 0; p < lat.n_parts(); ++p)
      for (unsigned i = lat.part_chunk_begin[p];
           i < lat.part_chunk_begin[p + 1];
           ++i)
        for (unsigned k = lat.chunk_batch_begin[i];
             k < lat.chunk_batch_begin[i + 1];
             ++k)
          for (unsigned l = 0; l < W; ++l)
            {
              const unsigned c =
                lat.part_cell_begin[p] + W * (k - lat.part_batch_begin[p]) + l;
              if (c < lat.part_cell_begin[p + 1])
                cell_chunk[c] = i;
            }
    std::vector<int> first(lat.n_edges(), 1 << 30), last(lat.n_edges(), -1);
    for (unsigned c = 0; c < lat.n_cells(); ++c)
      {
        ASSERT_GE(cell_chunk[c], 0) << c;
        for (int k = 0; k < 6; ++k)
          {
            const int e = lat.cell_edges[6 * c + k];
            first[e]    = std::min(first[e], cell_chunk[c]);
            last[e]     = std::max(last[e], cell_chunk[c]);
          }
      }
    std::map<int, std::vector<std::pair<int, int>>> users; // slot: intervals
    for (unsigned e = 0; e < lat.n_edges(); ++e)
      {
        ASSERT_EQ(lat.edge_record[e] % 8, 0);
        ASSERT_LT(lat.edge_record[e] / 8, int(lat.n_record_slots));
        users[lat.edge_record[e] / 8].push_back({first[e], last[e]});
      }
    unsigned shared = 0;
    for (auto &[slot, intervals] : users)
      {
        std::sort(intervals.begin(), intervals.end());
        for (unsigned j = 1; j < intervals.size(); ++j, ++shared)
          EXPECT_LT(intervals[j - 1].second, intervals[j].first)
            << "slot " << slot;
      }
    EXPECT_GT(shared, 0u);
  }

  // The force loop against the generic kernel (forces, strain energy), its
  // forces against a central difference of its own energy on a few DoFs, and
  // the broken bonds: counted, carrying nothing, and counted alike by the
  // kernel.
  template <class Pot>
  Seen
  check(const std::vector<Pot>    &pots,
        const Case                &s,
        const std::vector<double> &x)
  {
    const TetLattice &lat = s.lat;
    const unsigned    nd  = x.size();
    EXPECT_EQ(lat.n_groups(), pots.size());

    std::vector<double> f(nd, 0.);
    EdgeScratch         scratch;
    const double        W = add_internal_forces<Pot, true>(
      pots.data(), lat, x.data(), f.data(), scratch);
    Seen seen;
    // Record slots. Chunks of one batch, where records share slots the most,
    // with and without slot reuse: the same forces bit for bit (reuse changes
    // no arithmetic), and the chunks' forces those of the default chunks to
    // round-off. The lattice without reuse keeps every record for the checks
    // of the edge terms below.
    const auto build_chunks_of_one = [&](const bool reuse) {
      return TetLattice::build(
        s.X.size() / 3, s.X, s.cells, s.a, s.b, s.group, {}, {}, 1, reuse);
    };
    const TetLattice all_records    = build_chunks_of_one(false);
    const TetLattice shared_records = build_chunks_of_one(true);
    EXPECT_EQ(all_records.n_record_slots, all_records.n_edges());
    EXPECT_LT(2 * shared_records.n_record_slots, shared_records.n_edges());
    expect_slots_outlive_their_readers(shared_records);
    EdgeScratch         all_scratch, shared_scratch;
    std::vector<double> f_all(nd, 0.), f_shared(nd, 0.);
    add_internal_forces<Pot, true>(
      pots.data(), all_records, x.data(), f_all.data(), all_scratch);
    add_internal_forces<Pot, true>(
      pots.data(), shared_records, x.data(), f_shared.data(), shared_scratch);
    EXPECT_EQ(f_shared, f_all);
    const double f_norm =
      *std::max_element(f.begin(), f.end(), [](double p, double q) {
        return std::abs(p) < std::abs(q);
      });
    for (unsigned i = 0; i < nd; ++i)
      EXPECT_NEAR(f_all[i], f[i], 1e-13 * std::abs(f_norm)) << i;
    // the edge terms from the records: rt = sqrt(2 H) / l0 is the loop's
    // sqrt(L^2) / l0 bit for bit, dPH and R vanish with dP/drt and G
    std::vector<double> hdG;
    for (unsigned e = 0; e < lat.n_edges(); ++e)
      {
        const EdgeScratch::Edge &E =
          all_scratch.edges[all_records.edge_record[e] / 8];
        seen.rt.push_back(std::sqrt(2. * E.H) * lat.edge_inv_l0[e]);
        seen.dP.push_back(E.dPH);
        seen.G.push_back(E.G);
        hdG.push_back(E.R);
      }

    // reference: the generic kernel per cell, geometry from X (not from lat)
    const CellTopology &tet = CellTopology::tetrahedron();
    std::vector<double> f_ref(nd, 0.), scale(nd, 0.);
    double              W_ref = 0., W_rest = 0., W_abs = 0.;
    int                 kernel_broken = 0;
    for (unsigned c = 0; c < s.n_cells(); ++c)
      {
        const Pot &pot = pots[s.group_of(c)];
        double     xc[12], Xc[12], g[12], il[6], c0[12];
        for (int v = 0; v < 4; ++v)
          for (int k = 0; k < 3; ++k)
            {
              xc[3 * v + k] = x[3 * s.cells[4 * c + v] + k];
              Xc[3 * v + k] = s.X[3 * s.cells[4 * c + v] + k];
            }
        compute_reference_geometry(tet, Xc, il, c0);
        const CellDiagnostics d =
          evaluate_cell(pot, tet, xc, il, c0, s.a[c], s.b[c], g, nullptr);
        W_ref += d.energy;
        W_abs += std::abs(d.energy);
        W_rest += 6. * s.a[c] * pot.pair(1.).v;
        kernel_broken += d.n_broken;
        for (int v = 0; v < 4; ++v)
          for (int k = 0; k < 3; ++k)
            {
              f_ref[3 * s.cells[4 * c + v] + k] -= g[3 * v + k];
              scale[3 * s.cells[4 * c + v] + k] += std::abs(g[3 * v + k]);
            }
      }
    W_abs += std::abs(W_rest);

    // forces: to 1e-12 of the largest force, and at every DoF to 1e-10 of
    // the sum of its cells' contributions' magnitudes (so that the soft parts
    // of the lattice are checked too, where the largest force, of a
    // compressed bond, would hide any error). Not tighter: near rt = 1 both
    // implementations form B rt^-p - rt^-q ~ B - 1 (-7.8e-4 for r0 = 1.0114)
    // and multiply it by 1/h0^2 (7,700), an absolute round-off of about
    // 1e-15 a per bond that dominates where a DoF's forces nearly vanish.
    double worst = 0., err_max = 0., f_max = 0.;
    for (unsigned i = 0; i < nd; ++i)
      {
        EXPECT_GT(scale[i], 0.) << i;
        worst   = std::max(worst, std::abs(f[i] - f_ref[i]) / scale[i]);
        err_max = std::max(err_max, std::abs(f[i] - f_ref[i]));
        f_max   = std::max(f_max, std::abs(f_ref[i]));
      }
    EXPECT_LT(err_max, 1e-12 * f_max);
    EXPECT_LT(worst, 1e-10);

    // the loop returns the strain energy: W minus the bonds' energy at rest
    EXPECT_NEAR(W, W_ref - W_rest, 1e-12 * W_abs);
    EXPECT_GT(W, 0.);
    EXPECT_GT(W, 1e-3 * W_abs); // the comparison above is not all round-off

    // the force-only evaluation, and the one-potential overload when there is
    // one group, give the same forces bit for bit (and no energy)
    std::vector<double> f2(nd, 0.), f3(nd, 0.), dummy(nd);
    add_internal_forces(pots.data(), lat, x.data(), f2.data(), scratch);
    EXPECT_EQ(f, f2);
    if (pots.size() == 1)
      {
        add_internal_forces(pots[0], lat, x.data(), f3.data(), scratch);
        EXPECT_EQ(f, f3);
      }
    else
      EXPECT_THROW(
        add_internal_forces(pots[0], lat, x.data(), f3.data(), scratch),
        std::invalid_argument);

    // f = -dW/dx by central differences (fourth order) of the returned
    // energy. Tolerance: 1e-6 of the DoF's force scale (truncation) plus the
    // round-off of W, 100 eps W_abs per evaluation, over the step. W is a sum
    // over the whole lattice, so DoFs with a force scale below 1e3 times that
    // round-off cannot be resolved: the check takes 6 DoFs spread over those
    // that can (at least a quarter of all) and the one of the largest force.
    const double          h        = 1e-7;
    const double          roundoff = 100. * eps * W_abs / h;
    std::vector<unsigned> resolvable;
    for (unsigned i = 0; i < nd; ++i)
      if (roundoff < 1e-3 * scale[i])
        resolvable.push_back(i);
    EXPECT_GE(4 * resolvable.size(), nd);
    std::vector<unsigned> dofs;
    for (unsigned k = 0; k < 6 && !resolvable.empty(); ++k)
      dofs.push_back(resolvable[(k * (resolvable.size() - 1)) / 5]);
    dofs.push_back(std::max_element(f.begin(),
                                    f.end(),
                                    [](double p, double q) {
                                      return std::abs(p) < std::abs(q);
                                    }) -
                   f.begin());
    for (const unsigned i : dofs)
      {
        auto energy = [&](double shift) {
          std::vector<double> xs = x;
          xs[i] += shift;
          return add_internal_forces<Pot, true>(
            pots.data(), lat, xs.data(), dummy.data(), scratch);
        };
        const double fd = -(-energy(2. * h) + 8. * energy(h) - 8. * energy(-h) +
                            energy(-2. * h)) /
                          (12. * h);
        EXPECT_NEAR(f[i], fd, 1e-6 * scale[i] + roundoff) << "DoF " << i;
      }

    // broken bonds: rt >= the group's cut-off, no force, no angle term
    seen.broken.assign(lat.n_groups(), 0);
    int lattice_broken = 0; // over cell-edges, as the kernel counts
    for (unsigned g = 0; g < lat.n_groups(); ++g)
      for (unsigned e = lat.group_edge_begin[g];
           e < lat.group_edge_begin[g + 1];
           ++e)
        if (seen.rt[e] >= pots[g].cutoff(lat.edge_inv_l0[e]))
          {
            ++seen.broken[g];
            EXPECT_EQ(seen.dP[e], 0.) << e;
            // (the radial factor ends at r0 itself, also when a post-peak
            // stretch s < 1 breaks the pair term before it)
            if (seen.rt[e] >= pots[g].cutoff())
              {
                EXPECT_EQ(seen.G[e], 0.) << e;
                EXPECT_EQ(hdG[e], 0.) << e;
              }
          }
        else if constexpr (Pot::has_radial_factor)
          {
            // intact: force and radial factor nonzero unless they underflow
            // (exp(x) < 1e-304 for x < -700: the last per mille before r0)
            const auto  &sh = pots[g].shape();
            const double rt = pots[g].reduced(seen.rt[e], lat.edge_inv_l0[e]);
            const double x  = 1. / (rt - sh.r0) - 1. / (1. - sh.r0);
            const double xg = seen.rt[e] < sh.r0 ?
                                1. / (seen.rt[e] - sh.r0) - 1. / (1. - sh.r0) :
                                -1e300;
            if (x > -700.)
              EXPECT_NE(seen.dP[e], 0.) << e;
            if (sh.gamma * xg > -700.)
              EXPECT_GT(seen.G[e], 0.) << e;
          }
    for (unsigned c = 0; c < s.n_cells(); ++c)
      for (int k = 0; k < 6; ++k)
        {
          const unsigned e = lat.cell_edges[6 * c + k];
          lattice_broken +=
            seen.rt[e] >= pots[s.group_of(c)].cutoff(lat.edge_inv_l0[e]);
        }
    EXPECT_EQ(lattice_broken, kernel_broken);
    return seen;
  }

  template <class Pot>
  unsigned
  compare(const Pot &pot, double nu, double strain, double noise)
  {
    const std::vector<Pot> pots{pot};
    const Case             s = make_case(pots, {1.}, {nu}, INFINITY);
    EXPECT_LT(s.lat.n_edges(), 6 * s.n_cells());
    EXPECT_EQ(s.lat.n_groups(), 1u);
    const auto x = deformed(s.X, strain, -0.3 * strain, noise);
    return check(pots, s, x).broken[0];
  }
} // namespace

TEST(ForceLoop, NonlinearMatchesCellKernel)
{
  const NonlinearSW pot({12., 6., 1.05, 0.8});
  EXPECT_EQ(compare(pot, 0.1, 0.01, 0.003), 0u);
  EXPECT_EQ(compare(pot, 0.3, -0.01, 0.003), 0u);
  // strained into the cut-off: some bonds broken (and carry nothing), most not
  const unsigned broken = compare(pot, 0.2, 0.045, 0.01);
  EXPECT_GE(broken, 5u);
  EXPECT_LT(broken, 100u);
}

TEST(ForceLoop, PostPeakStretchMatchesCellKernel)
{
  // the perturbed mesh's bonds are 1.1 to 1.8 long: the law scaled so that
  // bonds up to 1.6 soften along the tail alone (s2 from 0.7 to s_min) and
  // longer ones from the peak itself (s1 < 1): the edge pass's rt' against
  // the kernel's pair(rt, il) on both pieces
  const NonlinearShape shape{12., 6., 1.05, 0.8};
  PostPeakStretch      st =
    stretch_for_fracture_energy(NonlinearSW(shape), 1., 0.2, 1.);
  st.share *= 1.6 / tail_share_bond_length(st);
  const NonlinearSW pot(shape, st);
  EXPECT_EQ(compare(pot, 0.2, 0.004, 0.002), 0u);
  const unsigned broken = compare(pot, 0.2, 0.11, 0.015);
  EXPECT_GE(broken, 5u);
  EXPECT_LT(broken, 150u);
}

TEST(ForceLoop, LinearMatchesCellKernel)
{
  compare(LinearSW(), 0.2, 0.02, 0.005);
}

TEST(ForceLoop, TwoMaterialsMatchCellKernel)
{
  // split by x into two materials; the cut-offs of the fracture examples
  const std::vector<NonlinearSW> pots{NonlinearSW({12., 6., 1.0114, 0.8}),
                                      NonlinearSW({12., 6., 1.0144, 0.8})};
  const Case s = make_case(pots, {1., 2.5}, {0.1, 0.3}, 1.5);
  ASSERT_EQ(s.lat.n_groups(), 2u);
  for (int g = 0; g < 2; ++g)
    EXPECT_GT(std::count(s.group.begin(), s.group.end(), g), 50);

  // near rest, and stretched along z so that bonds break in group 0 whose
  // length group 1 still holds: r0(group 0) <= rt < r0(group 1), with a
  // force that does not underflow (exp(1/h - 1/h0) > 1e-304: rt below
  // about 1.0131)
  auto held_by_group_1 = [&](double rt) {
    return rt >= pots[0].cutoff() && rt < pots[1].cutoff() &&
           1. / (rt - 1.0144) - 1. / (1. - 1.0144) > -700.;
  };
  check(pots, s, deformed(s.X, 0.001, -0.0002, 0.0003));
  const auto  x    = deformed(s.X, 0.012, 0., 0.002);
  const Seen  seen = check(pots, s, x);
  const auto &gb   = s.lat.group_edge_begin;
  EXPECT_GT(seen.broken[0], 5u);
  unsigned held = 0;
  for (unsigned e = gb[1]; e < gb[2]; ++e)
    if (held_by_group_1(seen.rt[e]))
      {
        ++held;
        EXPECT_NE(seen.dP[e], 0.);
        EXPECT_GT(seen.G[e], 0.);
      }
  EXPECT_GT(held, 5u);

  // interface edges: one record per group; the same bond broken in group 0
  // and not in group 1
  std::map<std::pair<int, int>, std::vector<unsigned>> records;
  for (unsigned e = 0; e < s.lat.n_edges(); ++e)
    records[{s.lat.edge_nodes[2 * e], s.lat.edge_nodes[2 * e + 1]}].push_back(
      e);
  unsigned interface = 0, split = 0;
  for (const auto &[nodes, r] : records)
    {
      ASSERT_LE(r.size(), 2u);
      if (r.size() < 2)
        continue;
      ++interface;
      ASSERT_TRUE(r[0] < gb[1] && r[1] >= gb[1]); // one in each group
      EXPECT_EQ(s.lat.edge_inv_l0[r[0]], s.lat.edge_inv_l0[r[1]]);
      EXPECT_EQ(seen.rt[r[0]], seen.rt[r[1]]);
      if (held_by_group_1(seen.rt[r[0]]))
        {
          ++split;
          EXPECT_EQ(seen.dP[r[0]], 0.);
          EXPECT_NE(seen.dP[r[1]], 0.);
        }
    }
  EXPECT_GT(interface, 10u);
  EXPECT_GT(split, 0u);
}

TEST(ForceLoop, EdgeRecordsPerGroup)
{
  const std::vector<NonlinearSW> pots{NonlinearSW({12., 6., 1.0114, 0.8}),
                                      NonlinearSW({12., 6., 1.0144, 0.8})};
  const Case        s   = make_case(pots, {1., 2.5}, {0.1, 0.3}, 1.5);
  const TetLattice &lat = s.lat;
  const auto       &gb  = lat.group_edge_begin;
  ASSERT_EQ(gb.size(), 3u);
  EXPECT_EQ(gb[0], 0u);
  EXPECT_EQ(gb[2], lat.n_edges());
  EXPECT_EQ(lat.cell_group, s.group);

  // one record per distinct (n0, n1, group), a the sum over that group's
  // cells holding the edge, records of a group in first-appearance order
  const auto &edges = CellTopology::tetrahedron().edges();
  std::map<std::tuple<int, int, int>, double> a_sum;
  std::vector<unsigned>                       first_cell(lat.n_edges(), ~0u);
  for (unsigned c = 0; c < s.n_cells(); ++c)
    for (int k = 0; k < 6; ++k)
      {
        // the cell's nodes are stored in increasing order, so that each cell
        // edge runs like its record
        const int n0 = lat.cell_nodes[4 * c + edges[k].first],
                  n1 = lat.cell_nodes[4 * c + edges[k].second];
        ASSERT_LT(n0, n1);
        if (k == 0)
          {
            std::vector<int> in(&s.cells[4 * c], &s.cells[4 * c] + 4);
            std::sort(in.begin(), in.end());
            EXPECT_EQ(in,
                      std::vector<int>(&lat.cell_nodes[4 * c],
                                       &lat.cell_nodes[4 * c] + 4));
          }
        a_sum[{n0, n1, s.group[c]}] += s.a[c];
        const unsigned e = lat.cell_edges[6 * c + k];
        ASSERT_GE(e, gb[s.group[c]]);
        ASSERT_LT(e, gb[s.group[c] + 1]);
        EXPECT_EQ(lat.edge_nodes[2 * e], n0);
        EXPECT_EQ(lat.edge_nodes[2 * e + 1], n1);
        first_cell[e] = std::min(first_cell[e], c);
      }
  EXPECT_EQ(a_sum.size(), lat.n_edges());
  for (unsigned g = 0; g < 2; ++g)
    for (unsigned e = gb[g]; e < gb[g + 1]; ++e)
      {
        const std::tuple<int, int, int> key{lat.edge_nodes[2 * e],
                                            lat.edge_nodes[2 * e + 1],
                                            g};
        ASSERT_EQ(a_sum.count(key), 1u);
        EXPECT_NEAR(lat.edge_a[e], a_sum[key], 1e-14 * a_sum[key]);
        if (e > gb[g])
          EXPECT_LE(first_cell[e - 1], first_cell[e]);
      }

  // without groups, and with all cells in group 0: the same one-group layout
  const TetLattice one =
    TetLattice::build(s.X.size() / 3, s.X, s.cells, s.a, s.b);
  const TetLattice zero = TetLattice::build(
    s.X.size() / 3, s.X, s.cells, s.a, s.b, std::vector<int>(s.n_cells(), 0));
  EXPECT_EQ(one.n_groups(), 1u);
  EXPECT_EQ(one.group_edge_begin, (std::vector<unsigned>{0, one.n_edges()}));
  EXPECT_EQ(one.edge_nodes, zero.edge_nodes);
  EXPECT_EQ(one.cell_edges, zero.cell_edges);
  EXPECT_EQ(one.cell_group, zero.cell_group);
  EXPECT_EQ(std::set<int>(one.cell_group.begin(), one.cell_group.end()),
            std::set<int>{0});
  EXPECT_LT(one.n_edges(), lat.n_edges());

  // an empty group in the middle is allowed; bad groups are not
  std::vector<int> g02 = s.group;
  for (int &g : g02)
    g *= 2;
  const TetLattice gap =
    TetLattice::build(s.X.size() / 3, s.X, s.cells, s.a, s.b, g02);
  EXPECT_EQ(gap.n_groups(), 3u);
  EXPECT_EQ(gap.group_edge_begin[1], gap.group_edge_begin[2]);
  EXPECT_EQ(gap.n_edges(), lat.n_edges());
  std::vector<int> bad = s.group;
  bad[7]               = -1;
  EXPECT_THROW(TetLattice::build(s.X.size() / 3, s.X, s.cells, s.a, s.b, bad),
               std::invalid_argument);
  bad.pop_back();
  EXPECT_THROW(TetLattice::build(s.X.size() / 3, s.X, s.cells, s.a, s.b, bad),
               std::invalid_argument);
}

// The evaluation in stages that overlaps the MPI ghost exchange: with some
// nodes marked as ghosts and the cells in three parts (the second holding
// every cell with a ghost node), the edges without ghosts plus part 0, then
// the edges with ghosts plus part 1, then part 2 give the forces and energy
// of the one-stage evaluation of the same cells, and the first stage never
// reads a ghost node's position (they are NaN until the second stage).
TEST(ForceLoop, StagedEvaluationMatchesOneStage)
{
  const std::vector<NonlinearSW> pots{NonlinearSW({12., 6., 1.0114, 0.8}),
                                      NonlinearSW({12., 6., 1.0144, 0.8})};
  const Case     s       = make_case(pots, {1., 2.5}, {0.1, 0.3}, 1.5);
  const unsigned n_nodes = s.X.size() / 3;
  // ghosts: the nodes with x above 2.2, as if another rank owned them
  std::vector<std::uint8_t> ghost(n_nodes, 0);
  for (unsigned i = 0; i < n_nodes; ++i)
    ghost[i] = s.X[3 * i] > 2.2;
  // cells reordered: half of the interior ones, the ghost cells, the rest
  std::vector<unsigned> interior, with_ghost;
  for (unsigned c = 0; c < s.n_cells(); ++c)
    {
      bool g = false;
      for (int v = 0; v < 4; ++v)
        g = g || ghost[s.cells[4 * c + v]];
      (g ? with_ghost : interior).push_back(c);
    }
  ASSERT_GT(with_ghost.size(), 20u);
  ASSERT_GT(interior.size(), 20u);
  std::vector<unsigned> order(interior.begin(),
                              interior.begin() + interior.size() / 2);
  order.insert(order.end(), with_ghost.begin(), with_ghost.end());
  order.insert(order.end(),
               interior.begin() + interior.size() / 2,
               interior.end());
  std::vector<int>    cells, group;
  std::vector<double> a, b;
  for (const unsigned c : order)
    {
      cells.insert(cells.end(), &s.cells[4 * c], &s.cells[4 * c] + 4);
      group.push_back(s.group[c]);
      a.push_back(s.a[c]);
      b.push_back(s.b[c]);
    }
  const unsigned n1 = interior.size() / 2, n2 = n1 + with_ghost.size();
  // chunks of 1 and 3 batches and the default
  for (const unsigned chunk_batches :
       {1u, 3u, TetLattice::default_chunk_batches})
    {
      SCOPED_TRACE("chunks of " + std::to_string(chunk_batches) + " batches");
      const TetLattice staged = TetLattice::build(n_nodes,
                                                  s.X,
                                                  cells,
                                                  a,
                                                  b,
                                                  group,
                                                  ghost,
                                                  {0, n1, n2, s.n_cells()},
                                                  chunk_batches);
      // several chunks per part (chunk boundaries inside each part)
      ASSERT_GE(staged.part_chunk_begin[2] - staged.part_chunk_begin[1],
                chunk_batches < 8 ? 2u : 1u);
      ASSERT_EQ(staged.n_parts(), 3u);
      if (chunk_batches == 1)
        expect_slots_outlive_their_readers(staged);
      for (unsigned g = 0; g < 2; ++g)
        {
          // group 0 (x < 1.5) has no ghost node, group 1 has both kinds
          EXPECT_LT(staged.group_edge_begin[g], staged.group_edge_split[g]);
          if (g == 1)
            EXPECT_LT(staged.group_edge_split[g],
                      staged.group_edge_begin[g + 1]);
          for (unsigned e = staged.group_edge_begin[g];
               e < staged.group_edge_begin[g + 1];
               ++e)
            EXPECT_EQ(e >= staged.group_edge_split[g],
                      ghost[staged.edge_nodes[2 * e]] ||
                        ghost[staged.edge_nodes[2 * e + 1]]);
        }

      const auto          x = deformed(s.X, 0.003, -0.0005, 0.001);
      std::vector<double> f_ref(x.size(), 0.), f(x.size(), 0.);
      EdgeScratch         scratch_ref, scratch;
      const double        W_ref = add_internal_forces<NonlinearSW, true>(
        pots.data(), s.lat, x.data(), f_ref.data(), scratch_ref);

      std::vector<double> xs = x;
      for (unsigned i = 0; i < n_nodes; ++i)
        if (ghost[i])
          for (int k = 0; k < 3; ++k)
            xs[3 * i + k] = std::numeric_limits<double>::quiet_NaN();
      double W = add_part_forces<NonlinearSW, true>(
        pots.data(), staged, xs.data(), f.data(), scratch, 0);
      for (unsigned i = 0; i < f.size(); ++i)
        ASSERT_TRUE(std::isfinite(f[i])) << "stage 1 read a ghost position";
      xs = x;
      W += add_part_forces<NonlinearSW, true>(
        pots.data(), staged, xs.data(), f.data(), scratch, 1);
      // after stage 2 the forces on the ghost nodes are complete
      std::vector<double> f_after_2 = f;
      W += add_part_forces<NonlinearSW, true>(
        pots.data(), staged, xs.data(), f.data(), scratch, 2);

      double f_max = 0.;
      for (const double v : f_ref)
        f_max = std::max(f_max, std::abs(v));
      for (unsigned i = 0; i < f.size(); ++i)
        {
          EXPECT_NEAR(f[i], f_ref[i], 1e-13 * f_max) << i;
          if (ghost[i / 3])
            EXPECT_EQ(f_after_2[i], f[i]) << i;
        }
      EXPECT_NEAR(W, W_ref, 1e-12 * std::abs(W_ref));
    }
}

// The stability watch's margin from the edge passes (width-wide and the
// scalar tail): min over edges of the distance of rt to its window [lo, hi]
// against a plain loop,
// forces unchanged by the watch, NaN kept, +inf when disarmed.
TEST(ForceLoop, WatchMarginMatchesPlainLoop)
{
  const std::vector<NonlinearSW> pots{NonlinearSW({12., 6., 1.0114, 0.8})};
  Case                           s =
    make_case(pots, {50e9}, {0.2}, std::numeric_limits<double>::infinity());
  TetLattice               &lat = s.lat;
  const std::vector<double> x0  = deformed(s.X, -2e-4, 1e-4, 1e-7);
  const std::vector<double> x1  = deformed(s.X, -3e-4, 2e-4, 3e-7);
  const auto rt_of = [&](const std::vector<double> &x, const unsigned e) {
    double L2 = 0.;
    for (int k = 0; k < 3; ++k)
      {
        const double d =
          x[lat.edge_offset[1][e] + k] - x[lat.edge_offset[0][e] + k];
        L2 += d * d;
      }
    return std::sqrt(L2) * lat.edge_inv_l0[e];
  };
  std::vector<double> f0(x0.size(), 0.), f1(x0.size(), 0.);
  EdgeScratch         scratch;
  add_internal_forces<NonlinearSW, false>(
    pots.data(), lat, x1.data(), f0.data(), scratch);
  EXPECT_EQ(scratch.watch_margin, std::numeric_limits<double>::infinity());

  // windows of half-width 1e-4 about the rt of x0
  lat.edge_watch_lo.resize(lat.n_edges());
  lat.edge_watch_hi.resize(lat.n_edges());
  const double d = 1e-4;
  for (unsigned e = 0; e < lat.n_edges(); ++e)
    {
      lat.edge_watch_lo[e] = rt_of(x0, e) - d;
      lat.edge_watch_hi[e] = rt_of(x0, e) + d;
    }
  double expected = std::numeric_limits<double>::infinity();
  for (unsigned e = 0; e < lat.n_edges(); ++e)
    expected = std::min({expected,
                         rt_of(x1, e) - lat.edge_watch_lo[e],
                         lat.edge_watch_hi[e] - rt_of(x1, e)});
  ASSERT_GT(lat.n_edges() % simd::width, 0u)
    << "the case must have a scalar tail";
  add_internal_forces<NonlinearSW, false>(
    pots.data(), lat, x1.data(), f1.data(), scratch);
  EXPECT_NEAR(scratch.watch_margin, expected, 1e-15);
  EXPECT_LT(scratch.watch_margin, d);
  EXPECT_EQ(f0, f1);

  std::vector<double> xn = x1;
  xn[3 * s.cells[7] + 1] = std::numeric_limits<double>::quiet_NaN();
  scratch.watch_margin   = std::numeric_limits<double>::infinity();
  add_internal_forces<NonlinearSW, false>(
    pots.data(), lat, xn.data(), f1.data(), scratch);
  EXPECT_TRUE(std::isnan(scratch.watch_margin));
}

TEST(Simd, RecordsRoundTrip)
{
  // load_records() and store_records() at this build's width: lane l's
  // record at an offset of its own, field f of lane l in out[f][l], and back
  constexpr int          W = simd::width;
  std::vector<double>    rec(8 * 3 * W, -1.), back(8 * 3 * W, -1.);
  const std::vector<int> idx = [] {
    std::vector<int> i;
    for (int l = 0; l < W; ++l)
      i.push_back(8 * ((5 * l + 2) % (3 * W))); // distinct, not in order
    return i;
  }();
  for (int l = 0; l < W; ++l)
    for (int f = 0; f < 8; ++f)
      rec[idx[l] + f] = 100. * l + f;
  simd::vdouble out[8];
  simd::load_records(rec.data(), idx.data(), out);
  for (int f = 0; f < 8; ++f)
    for (int l = 0; l < W; ++l)
      EXPECT_EQ(out[f][l], 100. * l + f) << "field " << f << " lane " << l;
  simd::store_records(back.data(), idx.data(), out);
  EXPECT_EQ(back, rec); // the records written, nothing else
  // the angle pass's load of fields 0-3 and 7
  simd::vdouble heads[5];
  simd::load_record_heads(rec.data(), idx.data(), heads);
  for (int h = 0; h < 5; ++h)
    for (int l = 0; l < W; ++l)
      EXPECT_EQ(heads[h][l], 100. * l + (h < 4 ? h : 7))
        << "head " << h << " lane " << l;
}

// The reduced path (Potential/Reference cosine precision = single): the
// angle pass reads the reference cosines rounded to float, widened exactly,
// so its forces are the exact path's on the lattice whose cosines are so
// rounded; that lattice differs from the exact one by reference angles moved
// by at most 2^-24 in their cosines (relative), which leaves each cell a
// residual force at rest: of the order of the force at a strain of 2^-24
// (angle terms: b (c - c0) against b dc, dc ~ strain), measured here as the
// strain at which the exact forces are as large.
TEST(ForceLoop, SinglePrecisionCosinesAreTheRoundedLattice)
{
  const NonlinearSW pot({12., 6., 1.05, 0.8});
  const Case        s  = make_case(std::vector<NonlinearSW>{pot}, {1.}, {0.2},
                           INFINITY);
  const unsigned    nd = s.X.size();
  const auto        forces = [&](const TetLattice          &lat,
                          const std::vector<double> &x) {
    EdgeScratch         scratch;
    std::vector<double> f(nd, 0.);
    add_internal_forces(pot, lat, x.data(), f.data(), scratch);
    return f;
  };
  const auto largest = [](const std::vector<double> &f) {
    double m = 0.;
    for (const double v : f)
      m = std::max(m, std::abs(v));
    return m;
  };
  TetLattice single = s.lat, rounded = s.lat;
  single.use_single_precision_cosines();
  EXPECT_TRUE(single.batch_c0.empty());
  ASSERT_EQ(single.batch_c0_single.size(), s.lat.batch_c0.size());
  std::size_t n_changed = 0;
  for (double &c : rounded.batch_c0)
    {
      const double r = static_cast<float>(c);
      EXPECT_LE(std::abs(r - c), std::ldexp(std::abs(c), -24));
      n_changed += r != c;
      c = r;
    }
  EXPECT_GT(n_changed, s.lat.batch_c0.size() / 2); // the test is not empty

  // 1. the reduced path is the rounded lattice's exact path
  const auto x = deformed(s.X, 0.01, -0.003, 0.003);
  const auto f_single = forces(single, x), f_rounded = forces(rounded, x),
             f_exact  = forces(s.lat, x);
  const double scale  = largest(f_exact);
  double       d_rounded = 0., d_exact = 0.;
  for (unsigned i = 0; i < nd; ++i)
    {
      d_rounded = std::max(d_rounded, std::abs(f_single[i] - f_rounded[i]));
      d_exact   = std::max(d_exact, std::abs(f_single[i] - f_exact[i]));
    }
  EXPECT_LE(d_rounded, 1e-14 * scale);
  // against the exact lattice at 1 % strain: the rounding is 2^-24 of the
  // cosines against changes of 1e-2, so the forces differ by about 1e-6 of
  // the largest (measured 3.2e-7), not by round-off
  EXPECT_LE(d_exact, 1e-5 * scale);
  EXPECT_GT(d_exact, 1e3 * eps * scale);

  // 2. at rest: the exact lattice is stress free (to 1e-13 in these units);
  // the rounded one carries the force of a strain of at most about 2^-24
  // (6e-8; measured 1.5e-9, the roundings of a node's angles partly cancel
  // and the strained forces include the two-body terms): below 1e-6
  const double e        = 1e-4;
  const double f_strain = largest(forces(s.lat, deformed(s.X, e, 0., 0.)));
  const double f_rest_exact = largest(forces(s.lat, s.X));
  const double f_rest       = largest(forces(single, s.X));
  EXPECT_LE(f_rest_exact, 1e-9 * f_strain);
  const double equivalent_strain = e * f_rest / f_strain;
  EXPECT_LT(equivalent_strain, 1e-6);
  EXPECT_GT(equivalent_strain, 1e-11); // the rounding is seen
  std::cout << "single-precision cosines: forces at 1 % strain within "
            << d_exact / scale << " of the largest; at rest, the force of a "
            << "strain of " << equivalent_strain << std::endl;
}
