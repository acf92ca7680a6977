#include <clbc/model/crack_facet.h>

#include <cmath>
#include <stdexcept>

namespace clbc::model
{
  namespace
  {
    // The 7 splits as the separated group (bit v: vertex v), in the order of
    // the header's last tie-break, and the bonds each one cuts.
    constexpr std::uint8_t split_group[7] = {0x1, 0x2, 0x4, 0x8, 0x3, 0x5, 0x9};
    constexpr std::uint8_t split_cut[7] =
      {0x07, 0x19, 0x2A, 0x34, 0x1E, 0x2D, 0x33};

    constexpr int edge_vertices[6][2] =
      {{0, 1}, {0, 2}, {0, 3}, {1, 2}, {1, 3}, {2, 3}};

    int
    edge_index(const int i, const int j)
    {
      const int lo = i < j ? i : j, hi = i < j ? j : i;
      // (0,1)(0,2)(0,3)(1,2)(1,3)(2,3)
      return lo == 0 ? hi - 1 : lo == 1 ? hi + 1 : 5;
    }

    int
    popcount6(const unsigned int m)
    {
      int n = 0;
      for (int e = 0; e < 6; ++e)
        n += (m >> e) & 1;
      return n;
    }

    void
    cross(const double *a, const double *b, double *c)
    {
      c[0] = a[1] * b[2] - a[2] * b[1];
      c[1] = a[2] * b[0] - a[0] * b[2];
      c[2] = a[0] * b[1] - a[1] * b[0];
    }

    double
    norm(const double *a)
    {
      return std::sqrt(a[0] * a[0] + a[1] * a[1] + a[2] * a[2]);
    }
  } // namespace

  void
  crack_facet_of_split(const double      *xc,
                       const std::uint8_t vertices,
                       CrackFacet        &f)
  {
    int s = 0;
    while (s < 7 && split_group[s] != vertices)
      ++s;
    if (s == 7)
      throw std::invalid_argument(
        "crack_facet_of_split: the vertex group must be one of 0x1, 0x2, 0x4, "
        "0x8, 0x3, 0x5, 0x9");
    f           = CrackFacet();
    f.vertices  = vertices;
    f.cut_edges = split_cut[s];

    // The cut edges in cyclic order: the 3 edges at the lone vertex, or for
    // {a,b}|{c,d} ac, bc, bd, ad (consecutive ones share a vertex, so the
    // polygon follows the tet's edge cycle and cannot bow-tie).
    int cycle[4];
    int in[2], out[3], n_in = 0, n_out = 0;
    for (int v = 0; v < 4; ++v)
      if ((vertices >> v) & 1)
        in[n_in++] = v;
      else
        out[n_out++] = v;
    if (n_in == 1)
      {
        f.n_points = 3;
        for (int k = 0; k < 3; ++k)
          cycle[k] = edge_index(in[0], out[k]);
      }
    else
      {
        f.n_points = 4;
        cycle[0]   = edge_index(in[0], out[0]);
        cycle[1]   = edge_index(in[1], out[0]);
        cycle[2]   = edge_index(in[1], out[1]);
        cycle[3]   = edge_index(in[0], out[1]);
      }
    for (int k = 0; k < f.n_points; ++k)
      {
        f.point_edges[k] = cycle[k];
        for (int d = 0; d < 3; ++d)
          f.points[k][d] = 0.5 * (xc[3 * edge_vertices[cycle[k]][0] + d] +
                                  xc[3 * edge_vertices[cycle[k]][1] + d]);
      }

    // Fan from point 0: one triangle, or two.
    const int n_tri  = f.n_points - 2;
    double    vec[3] = {0., 0., 0.}, weighted[3] = {0., 0., 0.};
    for (int t = 0; t < n_tri; ++t)
      {
        const double *p0 = f.points[0], *p1 = f.points[t + 1],
                     *p2 = f.points[t + 2];
        double e1[3], e2[3], n[3];
        for (int d = 0; d < 3; ++d)
          {
            e1[d] = p1[d] - p0[d];
            e2[d] = p2[d] - p0[d];
          }
        cross(e1, e2, n);
        const double A = 0.5 * norm(n);
        f.area += A;
        for (int d = 0; d < 3; ++d)
          {
            vec[d] += 0.5 * n[d];
            weighted[d] += A * (p0[d] + p1[d] + p2[d]) / 3.;
          }
      }
    for (int d = 0; d < 3; ++d)
      {
        double mean = 0.;
        for (int k = 0; k < f.n_points; ++k)
          mean += f.points[k][d];
        f.centroid[d] = f.area > 0. ? weighted[d] / f.area : mean / f.n_points;
      }

    // Orient the normal from the group to the other side; reversing the
    // order keeps point 0 and the fan's triangles, so area and centroid stay.
    const double vn = norm(vec);
    if (!(vn > 0.))
      return;
    double side = 0.;
    for (int d = 0; d < 3; ++d)
      {
        double g = 0., o = 0.;
        for (int k = 0; k < n_in; ++k)
          g += xc[3 * in[k] + d] / n_in;
        for (int k = 0; k < n_out; ++k)
          o += xc[3 * out[k] + d] / n_out;
        side += vec[d] * (o - g);
      }
    const double sign = side < 0. ? -1. : 1.;
    for (int d = 0; d < 3; ++d)
      f.normal[d] = sign * vec[d] / vn;
    if (sign < 0.)
      {
        for (int d = 0; d < 3; ++d)
          {
            const double p1             = f.points[1][d];
            f.points[1][d]              = f.points[f.n_points - 1][d];
            f.points[f.n_points - 1][d] = p1;
          }
        const std::uint8_t e1         = f.point_edges[1];
        f.point_edges[1]              = f.point_edges[f.n_points - 1];
        f.point_edges[f.n_points - 1] = e1;
      }
  }

  int
  facet_side_opposite_vertex(const CrackFacet &f, const int k)
  {
    if (f.n_points < 3 || k < 0 || k >= f.n_points)
      throw std::invalid_argument(
        "facet_side_opposite_vertex: no such side of the facet");
    const int a = f.point_edges[k], b = f.point_edges[(k + 1) % f.n_points];
    // the face's 3 vertices are those of the two edges; 0+1+2+3 = 6
    int in_face = 0;
    for (const int e : {a, b})
      for (const int v : edge_vertices[e])
        in_face |= 1 << v;
    int opposite = -1, n_in = 0;
    for (int v = 0; v < 4; ++v)
      if ((in_face >> v) & 1)
        ++n_in;
      else
        opposite = v;
    if (n_in != 3)
      throw std::logic_error(
        "facet_side_opposite_vertex: consecutive points of a facet are not on "
        "one face");
    return opposite;
  }

  bool
  crack_facet(const double *xc,
              const double *rt,
              const double  threshold,
              CrackFacet   &f)
  {
    const double thresholds[6] = {
      threshold, threshold, threshold, threshold, threshold, threshold};
    return crack_facet(xc, rt, thresholds, f);
  }

  bool
  crack_facet(const double *xc,
              const double *rt,
              const double *threshold,
              CrackFacet   &f)
  {
    unsigned int over = 0;
    for (int e = 0; e < 6; ++e)
      if (rt[e] > threshold[e])
        over |= 1u << e;
    const int n_over = popcount6(over);
    if (n_over < 3)
      {
        f = CrackFacet();
        return false;
      }
    int    best = -1, best_cut = 0, best_intact = 0;
    double best_mean = 0.;
    for (int s = 0; s < 7; ++s)
      {
        const int n_cut  = popcount6(split_cut[s]);
        const int cut    = popcount6(split_cut[s] & over);
        const int intact = n_cut - cut;
        double    sum    = 0.;
        for (int e = 0; e < 6; ++e)
          if ((split_cut[s] >> e) & 1)
            sum += rt[e];
        const double mean = sum / n_cut;
        if (best < 0 || cut > best_cut ||
            (cut == best_cut && (intact < best_intact ||
                                 (intact == best_intact && mean > best_mean))))
          {
            best        = s;
            best_cut    = cut;
            best_intact = intact;
            best_mean   = mean;
          }
      }
    crack_facet_of_split(xc, split_group[best], f);
    return true;
  }
} // namespace clbc::model
