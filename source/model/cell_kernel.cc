#include <clbc/model/cell_kernel.h>

#include <stdexcept>

namespace clbc::model
{
  void
  compute_reference_geometry(const CellTopology &topology,
                             const double       *X,
                             double             *inv_l0,
                             double             *c0)
  {
    const auto &edges = topology.edges();
    for (unsigned int e = 0; e < edges.size(); ++e)
      {
        double l2 = 0.;
        for (int k = 0; k < 3; ++k)
          {
            const double d =
              X[3 * edges[e].second + k] - X[3 * edges[e].first + k];
            l2 += d * d;
          }
        if (!(l2 > 0.))
          throw std::invalid_argument(
            "a unit cell has two coincident particles");
        inv_l0[e] = 1. / std::sqrt(l2);
      }
    const auto &angles = topology.angles();
    for (unsigned int t = 0; t < angles.size(); ++t)
      {
        const auto &A   = angles[t];
        double      dot = 0.;
        for (int k = 0; k < 3; ++k)
          dot += (X[3 * A.other[0] + k] - X[3 * A.vertex + k]) *
                 (X[3 * A.other[1] + k] - X[3 * A.vertex + k]);
        c0[t] = dot * inv_l0[A.edge[0]] * inv_l0[A.edge[1]];
      }
  }

  double
  tetrahedron_volume(const double *X)
  {
    double a[3], b[3], c[3];
    for (int k = 0; k < 3; ++k)
      {
        a[k] = X[3 + k] - X[k];
        b[k] = X[6 + k] - X[k];
        c[k] = X[9 + k] - X[k];
      }
    return (a[0] * (b[1] * c[2] - b[2] * c[1]) -
            a[1] * (b[0] * c[2] - b[2] * c[0]) +
            a[2] * (b[0] * c[1] - b[1] * c[0])) /
           6.;
  }
} // namespace clbc::model
