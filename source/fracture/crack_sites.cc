#include <clbc/fracture/crack_sites.h>
#include <clbc/fracture/crack_tracker.h>
#include <clbc/utilities/gather_arrays.h>

#include <deal.II/base/mpi.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>

namespace clbc::fracture
{
  using namespace dealii;

  namespace
  {
    constexpr unsigned int width = 9; // 4 node ids, centroid, area, volume

    unsigned int
    find_root(std::vector<unsigned int> &parent, unsigned int i)
    {
      while (parent[i] != i)
        i = parent[i] = parent[parent[i]];
      return i;
    }

    // the edge of a regular tetrahedron of volume V
    double
    edge_of_volume(const double V)
    {
      return std::cbrt(6. * std::sqrt(2.) * V);
    }
  } // namespace

  CrackSiteFinder::CrackSiteFinder(const lattice::Lattice   &lattice,
                                   const FractureParameters &prm)
    : lat(lattice)
    , prm(prm)
  {
    const auto &layout = lat.layout();
    node_id.resize(layout.n_nodes());
    for (unsigned int i = 0; i < layout.n_nodes(); ++i)
      node_id[i] = static_cast<std::uint32_t>(layout.node_dofs()[3 * i]);
  }

  double
  CrackSiteFinder::distance_to_notch(const Point<3> &p) const
  {
    Tensor<1, 3> r = p - prm.notch_tip;
    r -= (r * prm.thickness_direction) * prm.thickness_direction;
    return r.norm();
  }

  CrackSites
  CrackSiteFinder::find(const std::vector<Facet> &facets) const
  {
    const auto         &A = lat.arrays();
    std::vector<double> mine;
    mine.reserve(width * facets.size());
    for (const auto &f : facets)
      {
        for (int v = 0; v < 4; ++v)
          mine.push_back(node_id[A.cell_nodes[4 * f.cell + v]]);
        const auto &g = f.geometry;
        mine.insert(mine.end(),
                    {g.centroid[0],
                     g.centroid[1],
                     g.centroid[2],
                     g.area,
                     lat.cell_volume()[f.cell]});
      }
    // every rank's facets in rank order (no serialisation of what may be
    // 10^5 values every check)
    const MPI_Comm            comm = lat.layout().communicator();
    std::size_t               mine_at;
    const std::vector<double> F =
      utilities::all_gather_arrays(comm, mine, &mine_at);
    const unsigned int offset = mine_at / width; // this rank's first facet
    const unsigned int n = F.size() / width;

    // facets sharing a node are joined
    std::vector<std::pair<double, unsigned int>> by_node;
    by_node.reserve(4 * n);
    for (unsigned int i = 0; i < n; ++i)
      for (int v = 0; v < 4; ++v)
        by_node.emplace_back(F[width * i + v], i);
    std::sort(by_node.begin(), by_node.end());
    std::vector<unsigned int> parent(n);
    std::iota(parent.begin(), parent.end(), 0u);
    for (std::size_t j = 1; j < by_node.size(); ++j)
      if (by_node[j].first == by_node[j - 1].first)
        {
          const unsigned int a   = find_root(parent, by_node[j].second),
                             b   = find_root(parent, by_node[j - 1].second);
          parent[std::max(a, b)] = std::min(a, b); // the lowest index roots
        }

    // per component: area and area-weighted centroid; and the facet nearest
    // the notch tip line
    std::vector<unsigned int> component(n, 0), root_component(n, n);
    std::vector<double>       area;
    std::vector<Point<3>>     moment;
    double                    nearest = std::numeric_limits<double>::max();
    unsigned int              nearest_facet = n;
    for (unsigned int i = 0; i < n; ++i)
      {
        const unsigned int root = find_root(parent, i);
        if (root_component[root] == n)
          {
            root_component[root] = area.size();
            area.push_back(0.);
            moment.emplace_back();
          }
        const unsigned int k = component[i] = root_component[root];
        const double      *f                = &F[width * i];
        const Point<3>     c(f[4], f[5], f[6]);
        area[k] += f[7];
        moment[k] += f[7] * c;
        const double d = distance_to_notch(c);
        if (d < nearest)
          nearest = d, nearest_facet = i;
      }

    // the main crack first, then by decreasing area (ties: first found)
    const unsigned int n_components = area.size();
    unsigned int       main         = 0;
    if (nearest_facet < n &&
        nearest <= 2. * edge_of_volume(F[width * nearest_facet + 8]))
      main = component[nearest_facet];
    else
      for (unsigned int k = 1; k < n_components; ++k)
        if (area[k] > area[main])
          main = k;
    std::vector<unsigned int> order(n_components);
    std::iota(order.begin(), order.end(), 0u);
    std::stable_sort(order.begin(),
                     order.end(),
                     [&](const unsigned int a, const unsigned int b) {
                       if ((a == main) != (b == main))
                         return a == main;
                       return area[a] > area[b];
                     });
    std::vector<unsigned int> rank_of(n_components);
    CrackSites                sites;
    for (unsigned int j = 0; j < n_components; ++j)
      {
        const unsigned int k = order[j];
        rank_of[k]           = j;
        sites.area.push_back(area[k]);
        sites.centroid.push_back(area[k] > 0. ? moment[k] / area[k] :
                                                moment[k]);
      }
    double farthest = -std::numeric_limits<double>::infinity();
    for (unsigned int i = 0; i < n; ++i)
      if (component[i] == main)
        {
          const Point<3> c(F[width * i + 4],
                           F[width * i + 5],
                           F[width * i + 6]);
          const double   reach = (c - prm.notch_tip) * prm.tip_direction;
          if (reach > farthest)
            farthest = reach, sites.tip = c;
        }
    sites.site.resize(facets.size());
    for (unsigned int i = 0; i < facets.size(); ++i)
      sites.site[i] = rank_of[component[offset + i]];
    return sites;
  }
} // namespace clbc::fracture
