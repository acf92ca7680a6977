#include <clbc/fracture/crack_front.h>
#include <clbc/fracture/crack_tracker.h>
#include <clbc/utilities/agreed_error.h>
#include <clbc/utilities/gather_arrays.h>

#include <deal.II/base/mpi.h>
#include <deal.II/base/symmetric_tensor.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <stdexcept>

namespace clbc::fracture
{
  using namespace dealii;

  namespace
  {
    // CellTopology's edge order, as in model::crack_facet
    constexpr int edge_vertices[6][2] =
      {{0, 1}, {0, 2}, {0, 3}, {1, 2}, {1, 3}, {2, 3}};
    constexpr std::uint64_t no_key = std::numeric_limits<std::uint64_t>::max();

    double
    nan()
    {
      return std::numeric_limits<double>::quiet_NaN();
    }

    // union-find with path halving
    unsigned int
    find(std::vector<unsigned int> &parent, unsigned int i)
    {
      while (parent[i] != i)
        i = parent[i] = parent[parent[i]];
      return i;
    }
  } // namespace

  CrackFront::CrackFront(const lattice::Lattice   &lattice,
                         const FractureParameters &prm)
    : lat(lattice)
    , prm(prm)
    , neighbours(lattice)
  {
    const auto &layout = lat.layout();
    // the same test on every rank (the global DoF count), so that all throw
    if (layout.dof_handler().n_dofs() >
        std::numeric_limits<std::uint32_t>::max())
      throw Agreed<std::runtime_error>(
        "the crack front's bond keys need fewer than 2^32 degrees of freedom");
    node_id.resize(layout.n_nodes());
    for (unsigned int i = 0; i < layout.n_nodes(); ++i)
      node_id[i] = static_cast<std::uint32_t>(layout.node_dofs()[3 * i]);
    // h: the edge of a regular tet of the mean cell volume, V = h^3 / 6 sqrt 2
    const MPI_Comm comm = layout.communicator();
    const auto    &vol  = lat.cell_volume();
    const double   V =
      Utilities::MPI::sum(std::accumulate(vol.begin(), vol.end(), 0.), comm);
    const double n = Utilities::MPI::sum(double(vol.size()), comm);
    mesh_h         = n > 0. ? std::cbrt(6. * std::sqrt(2.) * V / n) : 0.;
    set_lengths(mesh_h);
    s.position = nan();
    s.first_branch_time     = nan();
    s.first_branch_position     = Point<3>(nan(), nan(), nan());
    s.branch_candidate_position = Point<3>(nan(), nan(), nan());
  }

  void
  CrackFront::set_lengths(const double cell_size)
  {
    h     = cell_size;
    width = prm.branch_section_width > 0. ? prm.branch_section_width : 3. * h;
    lag   = prm.branch_section_lag > 0. ? prm.branch_section_lag : 6. * h;
    min_width = prm.min_branch_width > 0. ? prm.min_branch_width : 2. * h;
    window    = prm.roughness_window > 0. ? prm.roughness_window : 5. * h;
  }

  void
  CrackFront::set_state(const FrontState &state)
  {
    s = state;
    set_lengths(std::isnan(s.cell_size) ? mesh_h : s.cell_size);
  }

  std::uint64_t
  CrackFront::bond_key(const int i, const int j) const
  {
    const std::uint64_t a = node_id[i], b = node_id[j];
    return a < b ? (a << 32) | b : (b << 32) | a;
  }

  double
  CrackFront::reach(const double *p) const
  {
    return (Point<3>(p[0], p[1], p[2]) - prm.notch_tip) * prm.tip_direction;
  }

  void
  CrackFront::observe(const std::vector<Facet>        &facets,
                      const std::vector<std::uint8_t> &cracked,
                      const double                     t)
  {
    const MPI_Comm comm = lat.layout().communicator();
    {
      double volume = 0.;
      for (const auto &f : facets)
        volume += lat.cell_volume()[f.cell];
      // their volume and count in one collective
      double Vn[2] = {volume, double(facets.size())};
      MPI_Allreduce(MPI_IN_PLACE, Vn, 2, MPI_DOUBLE, MPI_SUM, comm);
      const double V = Vn[0], n = Vn[1];
      if (n > 0.)
        {
          s.cell_size = std::cbrt(6. * std::sqrt(2.) * V / n);
          set_lengths(s.cell_size);
        }
    }
    neighbours.exchange(cracked);
    sides.clear();
    double farthest = -std::numeric_limits<double>::infinity();
    for (const auto &f : facets)
      {
        const auto &g = f.geometry;
        for (int k = 0; k < g.n_points; ++k)
          {
            const int nb =
              neighbours.across(f.cell,
                                model::facet_side_opposite_vertex(g, k));
            const bool front = nb >= 0 ? cracked[nb] == 0 :
                                         nb != CellNeighbours::boundary &&
                                           neighbours.ghost_flag(-2 - nb) == 0;
            if (!front)
              continue;
            const double *p = g.points[k], *q = g.points[(k + 1) % g.n_points];
            sides.push_back(
              {{Point<3>(p[0], p[1], p[2]), Point<3>(q[0], q[1], q[2])}});
            const double mid[3] = {0.5 * (p[0] + q[0]),
                                   0.5 * (p[1] + q[1]),
                                   0.5 * (p[2] + q[2])};
            farthest            = std::max(farthest, reach(mid));
          }
      }
    n_sides  = Utilities::MPI::sum<unsigned long>(sides.size(), comm);
    farthest = Utilities::MPI::max(farthest, comm);
    if (n_sides > 0)
      s.position = farthest;

    s.n_branches = 0;
    if (!std::isnan(s.position))
      {
        const double section = s.position - lag;
        s.n_branches         = count_branches(facets,
                                      section - 0.5 * width,
                                      section + 0.5 * width,
                                      nullptr);
      }
    s.max_branches = std::max(s.max_branches, s.n_branches);
    if (s.n_branches < 2)
      s.branch_candidate_time = nan();
    else if (std::isnan(s.first_branch_time))
      {
        if (std::isnan(s.branch_candidate_time))
          {
            s.branch_candidate_time     = t;
            s.branch_candidate_front    = s.position;
            s.branch_candidate_position = branch_point(facets);
          }
        if (s.position >= s.branch_candidate_front + width)
          {
            s.first_branch_time     = s.branch_candidate_time;
            s.first_branch_position = s.branch_candidate_position;
          }
      }
  }

  void
  CrackFront::observe_uncracked()
  {
    // no facet: no front side (the position stands), no branch
    sides.clear();
    n_sides                 = 0;
    s.n_branches            = 0;
    s.branch_candidate_time = nan();
  }

  Point<3>
  CrackFront::branch_point(const std::vector<Facet> &facets) const
  {
    // bands backwards from the section to the last one with one branch (or
    // none); the branch point is the centroid of it and the band after it
    const MPI_Comm comm    = lat.layout().communicator();
    double         nearest = std::numeric_limits<double>::infinity();
    for (const auto &f : facets)
      nearest = std::min(nearest, reach(f.geometry.centroid));
    nearest         = Utilities::MPI::min(nearest, comm);
    double hi       = s.position - lag + 0.5 * width;
    double lo_found = hi - width;
    // at most 10^4 bands (a width far below the crack's length would
    // otherwise take as many collective rounds; every rank stops alike)
    unsigned int n_bands = 0;
    for (double lo = hi - width; hi > nearest && n_bands < 10000;
         hi        = lo, lo -= width, ++n_bands)
      {
        lo_found = lo;
        if (count_branches(facets, lo, hi, nullptr) <= 1)
          break;
      }
    Point<3> centroid;
    count_branches(facets, lo_found, lo_found + 2. * width, &centroid);
    return centroid;
  }

  unsigned int
  CrackFront::count_branches(const std::vector<Facet> &facets,
                             const double              lo,
                             const double              hi,
                             Point<3>                 *centroid) const
  {
    const auto &A = lat.arrays();
    // centroid, area and the extent of its points in the specimen plane
    // (along the tip direction and across the path) per facet
    constexpr unsigned int width_g = 8;
    const Tensor<1, 3>     across =
      cross_product_3d(prm.thickness_direction, prm.tip_direction);
    std::vector<double>        geometry;
    std::vector<std::uint64_t> keys; // 4 per facet
    for (const auto &f : facets)
      {
        const auto  &g = f.geometry;
        const double r = reach(g.centroid);
        if (!(r >= lo && r < hi))
          continue;
        double box[4] = {std::numeric_limits<double>::max(),
                         std::numeric_limits<double>::lowest(),
                         std::numeric_limits<double>::max(),
                         std::numeric_limits<double>::lowest()};
        for (int k = 0; k < g.n_points; ++k)
          {
            const Point<3> p(g.points[k][0], g.points[k][1], g.points[k][2]);
            const double   along = p * prm.tip_direction, a = p * across;
            box[0] = std::min(box[0], along), box[1] = std::max(box[1], along);
            box[2] = std::min(box[2], a), box[3] = std::max(box[3], a);
          }
        geometry.insert(geometry.end(),
                        {g.centroid[0],
                         g.centroid[1],
                         g.centroid[2],
                         g.area,
                         box[0],
                         box[1],
                         box[2],
                         box[3]});
        for (int k = 0; k < 4; ++k)
          {
            if (k >= g.n_points)
              {
                keys.push_back(no_key);
                continue;
              }
            const int *ev = edge_vertices[g.point_edges[k]];
            keys.push_back(bond_key(A.cell_nodes[4 * f.cell + ev[0]],
                                    A.cell_nodes[4 * f.cell + ev[1]]));
          }
      }
    const MPI_Comm comm   = lat.layout().communicator();
    const std::vector<double> G = utilities::gather_arrays(comm, geometry, 0);
    const std::vector<std::uint64_t> K =
      utilities::gather_arrays(comm, keys, 0);
    unsigned int count  = 0;
    double       sum[4] = {0., 0., 0., 0.};
    if (Utilities::MPI::this_mpi_process(comm) == 0)
      {
        const unsigned int n = G.size() / width_g;
        // facets sharing a cut bond are joined
        std::vector<std::pair<std::uint64_t, unsigned int>> by_key;
        for (unsigned int i = 0; i < n; ++i)
          for (int k = 0; k < 4; ++k)
            if (K[4 * i + k] != no_key)
              by_key.emplace_back(K[4 * i + k], i);
        std::sort(by_key.begin(), by_key.end());
        std::vector<unsigned int> parent(n);
        std::iota(parent.begin(), parent.end(), 0u);
        for (std::size_t j = 1; j < by_key.size(); ++j)
          if (by_key[j].first == by_key[j - 1].first)
            parent[find(parent, by_key[j].second)] =
              find(parent, by_key[j - 1].second);
        // each piece's extent in the specimen plane, the diagonal of its
        // facets' box there: not through the thickness, which a column of
        // process-zone cells spans as much as a crack does
        std::vector<std::array<double, 4>> box(n);
        std::vector<char>                  seen(n, 0);
        for (unsigned int i = 0; i < n; ++i)
          {
            const double *g = &G[width_g * i];
            for (int c = 0; c < 3; ++c)
              sum[c] += g[3] * g[c];
            sum[3] += g[3];
            auto &b = box[find(parent, i)];
            if (!seen[find(parent, i)])
              b = {{g[4], g[5], g[6], g[7]}}, seen[find(parent, i)] = 1;
            b[0] = std::min(b[0], g[4]), b[1] = std::max(b[1], g[5]);
            b[2] = std::min(b[2], g[6]), b[3] = std::max(b[3], g[7]);
          }
        for (unsigned int i = 0; i < n; ++i)
          if (seen[i] && std::hypot(box[i][1] - box[i][0],
                                    box[i][3] - box[i][2]) >= min_width)
            ++count;
      }
    // the count with the centroid's sums, in one collective
    double shared[5] = {double(count), sum[0], sum[1], sum[2], sum[3]};
    MPI_Bcast(shared, centroid != nullptr ? 5 : 1, MPI_DOUBLE, 0, comm);
    count = static_cast<unsigned int>(shared[0]);
    std::copy(shared + 1, shared + 5, sum);
    if (centroid != nullptr)
      {
        *centroid =
          sum[3] > 0. ?
            Point<3>(sum[0] / sum[3], sum[1] / sum[3], sum[2] / sum[3]) :
            Point<3>(nan(), nan(), nan());
      }
    return count;
  }

  std::vector<RoughnessWindow>
  CrackFront::roughness(const std::vector<Facet> &facets,
                        double                   &rms_before_branch) const
  {
    std::vector<double> mine; // centroid, area, normal, time per facet
    for (const auto &f : facets)
      {
        const auto &g = f.geometry;
        mine.insert(mine.end(),
                    {g.centroid[0],
                     g.centroid[1],
                     g.centroid[2],
                     g.area,
                     g.normal[0],
                     g.normal[1],
                     g.normal[2],
                     f.time_appeared});
      }
    const MPI_Comm               comm = lat.layout().communicator();
    const std::vector<double>    F    = utilities::gather_arrays(comm, mine, 0);
    std::vector<RoughnessWindow> windows;
    double                       rms = nan();
    if (Utilities::MPI::this_mpi_process(comm) == 0)
      {
        const unsigned int n = F.size() / 8;
        // the mean crack normal: the main axis of sum A n (x) n, made normal
        // to the tip direction
        SymmetricTensor<2, 3> T;
        for (unsigned int i = 0; i < n; ++i)
          for (unsigned int a = 0; a < 3; ++a)
            for (unsigned int b = a; b < 3; ++b)
              T[a][b] += F[8 * i + 3] * F[8 * i + 4 + a] * F[8 * i + 4 + b];
        const Tensor<1, 3> &d = prm.tip_direction;
        Tensor<1, 3>        m;
        if (n > 0 && T.norm() > 0.)
          {
            m = eigenvectors(T)[0].second;
            m -= (m * d) * d;
          }
        if (m.norm() > 0.)
          {
            m /= m.norm();
            // the windows of the facets that `use` selects, in order
            const auto windows_of = [&](const auto &use) {
              std::vector<RoughnessWindow>               out;
              std::vector<std::pair<long, unsigned int>> in_window;
              for (unsigned int i = 0; i < n; ++i)
                if (use(&F[8 * i]))
                  in_window.emplace_back(static_cast<long>(std::floor(
                                           reach(&F[8 * i]) / window)),
                                         i);
              std::sort(in_window.begin(), in_window.end());
              for (std::size_t j = 0; j < in_window.size();)
                {
                  std::size_t e = j;
                  while (e < in_window.size() &&
                         in_window[e].first == in_window[j].first)
                    ++e;
                  // an area-weighted least-squares line h = alpha + beta s
                  double W = 0., ms = 0., mh = 0., mt = 0.;
                  for (std::size_t q = j; q < e; ++q)
                    {
                      const double *f = &F[8 * in_window[q].second];
                      const double  hq =
                        (Point<3>(f[0], f[1], f[2]) - prm.notch_tip) * m;
                      W += f[3], ms += f[3] * reach(f), mh += f[3] * hq,
                        mt += f[3] * f[7];
                    }
                  if (e - j >= 3 && W > 0.)
                    {
                      ms /= W, mh /= W, mt /= W;
                      double sss = 0., ssh = 0., shh = 0.;
                      for (std::size_t q = j; q < e; ++q)
                        {
                          const double *f  = &F[8 * in_window[q].second];
                          const double  ds = reach(f) - ms;
                          const double  dh =
                            (Point<3>(f[0], f[1], f[2]) - prm.notch_tip) * m -
                            mh;
                          sss += f[3] * ds * ds, ssh += f[3] * ds * dh,
                            shh += f[3] * dh * dh;
                        }
                      const double res = sss > 0. ? shh - ssh * ssh / sss : shh;
                      RoughnessWindow w;
                      w.start     = in_window[j].first * window;
                      w.end       = w.start + window;
                      w.n_facets  = e - j;
                      w.area      = W;
                      w.rms       = std::sqrt(std::max(0., res / W));
                      w.mean_time = mt;
                      out.push_back(w);
                    }
                  j = e;
                }
              return out;
            };
            windows = windows_of([](const double *) { return true; });
            // the summary's figure: the face the crack left before it
            // branched, i.e. the facets that had appeared by the first
            // branch, in the windows behind the branch point (fragments
            // damaged later do not enter it)
            const bool   branched = !std::isnan(s.first_branch_time);
            const double branch_reach =
              branched ? (s.first_branch_position - prm.notch_tip) * d :
                         std::numeric_limits<double>::infinity();
            double sum_a = 0., sum_a_rms2 = 0.;
            for (const auto &w : windows_of([&](const double *f) {
                   return !branched || f[7] <= s.first_branch_time;
                 }))
              if (w.start >= 0. && w.end <= branch_reach)
                sum_a += w.area, sum_a_rms2 += w.area * w.rms * w.rms;
            if (sum_a > 0.)
              rms = std::sqrt(sum_a_rms2 / sum_a);
          }
      }
    rms_before_branch = Utilities::MPI::broadcast(comm, rms, 0);
    return windows;
  }
} // namespace clbc::fracture
