// Crack facets of tetrahedra: closed-form areas of hand-built cells, the
// choice of the split, and the geometric invariants (planar, convex, normal
// orthogonal, centroid inside) on random cells.
#include <clbc/model/crack_facet.h>

#include <gtest/gtest.h>

#include <cmath>
#include <random>

using namespace clbc::model;

namespace
{
  constexpr std::uint8_t groups[7] = {0x1, 0x2, 0x4, 0x8, 0x3, 0x5, 0x9};
  constexpr std::uint8_t cuts[7]   = {0x07, 0x19, 0x2A, 0x34, 0x1E, 0x2D, 0x33};
  constexpr int          edge_vertices[6][2] =
    {{0, 1}, {0, 2}, {0, 3}, {1, 2}, {1, 3}, {2, 3}};

  const double corner[12] = {0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1};

  // The regular tet of edge L: alternate corners of a cube of side L/sqrt(2).
  void
  regular_tet(const double L, double *x)
  {
    const double s     = L / (2. * std::sqrt(2.));
    const double v[12] = {1, 1, 1, 1, -1, -1, -1, 1, -1, -1, -1, 1};
    for (int k = 0; k < 12; ++k)
      x[k] = s * v[k];
  }

  void
  sub(const double *a, const double *b, double *c)
  {
    for (int d = 0; d < 3; ++d)
      c[d] = a[d] - b[d];
  }

  void
  cross(const double *a, const double *b, double *c)
  {
    c[0] = a[1] * b[2] - a[2] * b[1];
    c[1] = a[2] * b[0] - a[0] * b[2];
    c[2] = a[0] * b[1] - a[1] * b[0];
  }

  double
  dot(const double *a, const double *b)
  {
    return a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
  }

  double
  norm(const double *a)
  {
    return std::sqrt(dot(a, a));
  }

  // Calls f(x) for n random cells (vertices offset + uniform(-1, 1) per
  // coordinate, from seed), skipping near-flat ones.
  template <class F>
  void
  for_random_cells(const unsigned int seed,
                   const int          n,
                   const double       offset,
                   F                &&f)
  {
    std::mt19937                           rng(seed);
    std::uniform_real_distribution<double> u(-1., 1.);
    int                                    n_checked = 0;
    while (n_checked < n)
      {
        double x[12];
        for (double &v : x)
          v = offset + u(rng);
        double e[3][3], c[3];
        for (int k = 0; k < 3; ++k)
          sub(x + 3 * (k + 1), x, e[k]);
        cross(e[1], e[2], c);
        if (std::abs(dot(e[0], c)) < 0.05) // skip near-flat cells
          continue;
        f(x);
        ++n_checked;
      }
  }

  // rt = 1 on all bonds, `high` on the bonds of mask `over`.
  void
  stretches(const unsigned over, const double high, double *rt)
  {
    for (int e = 0; e < 6; ++e)
      rt[e] = (over >> e) & 1 ? high : 1.;
  }

  // Barycentric coordinates of p in the tet x.
  void
  barycentric(const double *x, const double *p, double *lambda)
  {
    double e[3][3], r[3];
    for (int k = 0; k < 3; ++k)
      sub(x + 3 * (k + 1), x, e[k]);
    sub(p, x, r);
    double c12[3], c20[3], c01[3];
    cross(e[1], e[2], c12);
    cross(e[2], e[0], c20);
    cross(e[0], e[1], c01);
    const double det = dot(e[0], c12);
    lambda[1]        = dot(r, c12) / det;
    lambda[2]        = dot(r, c20) / det;
    lambda[3]        = dot(r, c01) / det;
    lambda[0]        = 1. - lambda[1] - lambda[2] - lambda[3];
  }

  // Area of the facet of group g computed independently: half the cross
  // product for a triangle, |d1 x d2| / 2 of the diagonals for a
  // parallelogram (the midpoints of a tet's 4 cut edges are coplanar).
  double
  independent_area(const double *x, const std::uint8_t g)
  {
    int in[2], out[3], n_in = 0, n_out = 0;
    for (int v = 0; v < 4; ++v)
      if ((g >> v) & 1)
        in[n_in++] = v;
      else
        out[n_out++] = v;
    auto mid = [&](int i, int j, double *m) {
      for (int d = 0; d < 3; ++d)
        m[d] = 0.5 * (x[3 * i + d] + x[3 * j + d]);
    };
    double a[3], b[3], c[3], d1[3], d2[3], n[3];
    if (n_in == 1)
      {
        mid(in[0], out[0], a);
        mid(in[0], out[1], b);
        mid(in[0], out[2], c);
        sub(b, a, d1);
        sub(c, a, d2);
      }
    else
      {
        double m_bd[3], m_ad[3];
        mid(in[0], out[0], a); // ac
        mid(in[1], out[0], b); // bc
        mid(in[1], out[1], m_bd);
        mid(in[0], out[1], m_ad);
        sub(m_bd, a, d1);
        sub(m_ad, b, d2);
      }
    cross(d1, d2, n);
    return 0.5 * norm(n);
  }

  // The invariants every facet must satisfy, for the tet x.
  void
  check_invariants(const double *x, const CrackFacet &f, const char *what)
  {
    SCOPED_TRACE(what);
    ASSERT_TRUE(f.n_points == 3 || f.n_points == 4);
    double scale = 0.;
    for (int e = 0; e < 6; ++e)
      {
        double d[3];
        sub(x + 3 * edge_vertices[e][1], x + 3 * edge_vertices[e][0], d);
        scale = std::max(scale, norm(d));
      }
    EXPECT_NEAR(norm(f.normal), 1., 1e-14);
    EXPECT_NEAR(f.area, independent_area(x, f.vertices), 1e-13 * scale * scale);
    // every point a midpoint of a cut edge, each cut edge used once
    int used = 0;
    for (int k = 0; k < f.n_points; ++k)
      for (int e = 0; e < 6; ++e)
        {
          double m[3], d[3];
          for (int c = 0; c < 3; ++c)
            m[c] = 0.5 * (x[3 * edge_vertices[e][0] + c] +
                          x[3 * edge_vertices[e][1] + c]);
          sub(m, f.points[k], d);
          if (norm(d) < 1e-14 * scale)
            {
              EXPECT_TRUE((f.cut_edges >> e) & 1) << "edge " << e;
              used |= 1 << e;
            }
        }
    EXPECT_EQ(used, f.cut_edges);
    // planar, normal orthogonal to every side, and convex with the
    // counter-clockwise order about the normal (no bow-tie)
    for (int k = 0; k < f.n_points; ++k)
      {
        const double *p = f.points[k], *q = f.points[(k + 1) % f.n_points],
                     *r = f.points[(k + 2) % f.n_points];
        double s1[3], s2[3], n[3];
        sub(q, p, s1);
        sub(r, q, s2);
        EXPECT_NEAR(dot(s1, f.normal), 0., 1e-13 * scale);
        cross(s1, s2, n);
        EXPECT_GT(dot(n, f.normal), 0.) << "corner " << k;
      }
    // the normal points from the group to the other side
    double    g[3] = {}, o[3] = {}, d[3];
    const int n_in = f.n_points == 3 ? 1 : 2;
    for (int v = 0; v < 4; ++v)
      for (int c = 0; c < 3; ++c)
        ((f.vertices >> v) & 1 ? g : o)[c] +=
          x[3 * v + c] / ((f.vertices >> v) & 1 ? n_in : 4 - n_in);
    sub(o, g, d);
    EXPECT_GT(dot(d, f.normal), 0.);
    // the area centroid: inside the tet and on the facet's plane
    double lambda[4];
    barycentric(x, f.centroid, lambda);
    for (int v = 0; v < 4; ++v)
      EXPECT_GT(lambda[v], 0.);
    sub(f.centroid, f.points[0], d);
    EXPECT_NEAR(dot(d, f.normal), 0., 1e-13 * scale);
  }
} // namespace

TEST(CrackFacet, CornerTetrahedronClosedForms)
{
  // Lone vertex 0: the midpoints (1/2,0,0), (0,1/2,0), (0,0,1/2) form an
  // equilateral triangle of side |(1/2,-1/2,0)| = 1/sqrt(2), so
  // area = sqrt(3)/4 * (1/sqrt(2))^2 = sqrt(3)/8 (equally: half of
  // |(-1/2,1/2,0) x (-1/2,0,1/2)| = |(1/4,1/4,1/4)| / 2), normal (1,1,1)/sqrt3,
  // centroid (1/6,1/6,1/6).
  CrackFacet f;
  double     rt[6];
  stretches(0x07, 1.2, rt);
  ASSERT_TRUE(crack_facet(corner, rt, 1.1, f));
  EXPECT_EQ(f.n_points, 3);
  EXPECT_EQ(f.vertices, 0x1);
  EXPECT_EQ(f.cut_edges, 0x07);
  EXPECT_NEAR(f.area, std::sqrt(3.) / 8., 1e-15);
  for (int d = 0; d < 3; ++d)
    {
      EXPECT_NEAR(f.normal[d], 1. / std::sqrt(3.), 1e-15);
      EXPECT_NEAR(f.centroid[d], 1. / 6., 1e-15);
    }
  check_invariants(corner, f, "corner {0}");

  // Lone vertex 1 = (1,0,0): midpoints (1/2,0,0), (1/2,1/2,0), (1/2,0,1/2),
  // a right triangle with legs 1/2 in the plane x = 1/2: area 1/8, normal
  // toward the other vertices -e_x.
  stretches(0x19, 1.2, rt);
  ASSERT_TRUE(crack_facet(corner, rt, 1.1, f));
  EXPECT_EQ(f.vertices, 0x2);
  EXPECT_NEAR(f.area, 1. / 8., 1e-15);
  EXPECT_NEAR(f.normal[0], -1., 1e-15);
  check_invariants(corner, f, "corner {1}");

  // {0,1}|{2,3}: a parallelogram with sides (x0 - x1)/2 = (-1/2,0,0) and
  // (x3 - x2)/2 = (0,-1/2,1/2); they are orthogonal, so a rectangle of
  // 1/2 x sqrt(2)/2: area sqrt(2)/4, normal (0,1,1)/sqrt(2).
  stretches(0x1E, 1.2, rt);
  ASSERT_TRUE(crack_facet(corner, rt, 1.1, f));
  EXPECT_EQ(f.n_points, 4);
  EXPECT_EQ(f.vertices, 0x3);
  EXPECT_NEAR(f.area, std::sqrt(2.) / 4., 1e-15);
  EXPECT_NEAR(f.normal[0], 0., 1e-15);
  EXPECT_NEAR(f.normal[1], 1. / std::sqrt(2.), 1e-15);
  EXPECT_NEAR(f.normal[2], 1. / std::sqrt(2.), 1e-15);
  check_invariants(corner, f, "corner {0,1}");
}

TEST(CrackFacet, RegularTetrahedronClosedForms)
{
  // Edge L: a 1|3 facet is the equilateral triangle of side L/2 (midpoint
  // theorem), area sqrt(3)/16 L^2; a 2|2 facet is the parallelogram of sides
  // L/2 along two opposite edges, which are orthogonal in a regular tet: a
  // square, area L^2/4. The centroid of any 2|2 facet is the tet's centroid
  // (each vertex is on two of its four cut edges): here 0.
  const double L = 0.37;
  double       x[12], rt[6];
  regular_tet(L, x);
  for (int s = 0; s < 7; ++s)
    {
      CrackFacet f;
      stretches(cuts[s], 1.3, rt);
      ASSERT_TRUE(crack_facet(x, rt, 1.25, f));
      EXPECT_EQ(f.vertices, groups[s]);
      if (s < 4)
        EXPECT_NEAR(f.area, std::sqrt(3.) / 16. * L * L, 1e-15);
      else
        {
          EXPECT_NEAR(f.area, L * L / 4., 1e-15);
          for (int d = 0; d < 3; ++d)
            EXPECT_NEAR(f.centroid[d], 0., 1e-15);
          // a square: its sides have length L/2 and its corners are right
          for (int k = 0; k < 4; ++k)
            {
              double s1[3], s2[3];
              sub(f.points[(k + 1) % 4], f.points[k], s1);
              sub(f.points[(k + 2) % 4], f.points[(k + 1) % 4], s2);
              EXPECT_NEAR(norm(s1), L / 2., 1e-15);
              EXPECT_NEAR(dot(s1, s2), 0., 1e-15);
            }
        }
      check_invariants(x, f, "regular");
    }
}

TEST(CrackFacet, EachSplitWhenExactlyItsCutSetIsOverStretched)
{
  const double X[12] = {
    0.05, -0.02, 0.01, 1.02, 0.03, -0.04, 0.1, 0.97, 0.02, -0.03, 0.05, 1.04};
  for (int s = 0; s < 7; ++s)
    {
      CrackFacet f;
      double     rt[6];
      stretches(cuts[s], 1.02, rt);
      ASSERT_TRUE(crack_facet(X, rt, 1.01, f));
      EXPECT_EQ(f.vertices, groups[s]) << "split " << s;
      EXPECT_EQ(f.cut_edges, cuts[s]);
      EXPECT_EQ(f.n_points, s < 4 ? 3 : 4);
      check_invariants(X, f, "irregular");
    }
}

TEST(CrackFacet, FewerThanThreeOverStretchedBondsGiveNone)
{
  double rt[6];
  for (unsigned over = 0; over < 64; ++over)
    {
      int n = 0;
      for (int e = 0; e < 6; ++e)
        n += (over >> e) & 1;
      stretches(over, 1.5, rt);
      CrackFacet f;
      f.n_points = 7; // must be reset
      EXPECT_EQ(crack_facet(corner, rt, 1.1, f), n >= 3);
      if (n < 3)
        {
          EXPECT_EQ(f.n_points, 0);
          EXPECT_EQ(f.area, 0.);
        }
      else
        EXPECT_GE(f.n_points, 3);
    }
  // the threshold is strict: rt equal to it is not over-stretched
  stretches(0x07, 1.1, rt);
  CrackFacet f;
  EXPECT_FALSE(crack_facet(corner, rt, 1.1, f));
}

TEST(CrackFacet, ThreeBondsOfOneFace)
{
  // Face (0,1,2): bonds 01, 02, 12 (edges 0, 1, 3). Any cut set meets a
  // triangle in 0 or 2 edges, so six splits tie at 2 over-stretched bonds
  // cut. The triangles {0}, {1}, {2} cut one intact bond, the quads two: a
  // triangle wins, the one with the largest mean rt over its 3 bonds:
  // {0} (1.4 + 1.5 + 1) / 3 = 1.30, {1} (1.4 + 1.6 + 1) / 3 = 1.33,
  // {2} (1.5 + 1.6 + 1) / 3 = 1.37.
  double     rt[6] = {1.4, 1.5, 1., 1.6, 1., 1.};
  CrackFacet f;
  ASSERT_TRUE(crack_facet(corner, rt, 1.2, f));
  EXPECT_EQ(f.vertices, 0x4);
  EXPECT_EQ(f.n_points, 3);
  check_invariants(corner, f, "face, triangle {2}");
  // swapping the stretches of 01 and 12 makes {1} the largest: (1.6 + 1.5 +
  // 1) / 3 = 1.37 against 1.33 and 1.30
  const double rt2[6] = {1.6, 1.4, 1., 1.5, 1., 1.};
  ASSERT_TRUE(crack_facet(corner, rt2, 1.2, f));
  EXPECT_EQ(f.vertices, 0x2);
  check_invariants(corner, f, "face, triangle {1}");
}

TEST(CrackFacet, FiveAndSixBonds)
{
  // All but 23: {0,1}|{2,3} cuts the 4 others (02 03 12 13), more than any
  // triangle (3) or other quad (3): the intact bond stays inside a pair.
  const double rt[6] = {1.5, 1.5, 1.5, 1.5, 1.5, 1.};
  CrackFacet   f;
  ASSERT_TRUE(crack_facet(corner, rt, 1.2, f));
  EXPECT_EQ(f.vertices, 0x3);
  EXPECT_EQ(f.cut_edges, 0x1E);
  // all but 02: {0,2}|{1,3}
  const double rt2[6] = {1.3, 1.1, 1.4, 1.5, 1.6, 1.7};
  ASSERT_TRUE(crack_facet(corner, rt2, 1.2, f));
  EXPECT_EQ(f.vertices, 0x5);
  // all six: every quad cuts 4, the largest rt sum over its 4 bonds wins:
  // {0,1}|{2,3} 1.35 + 1.4 + 1.5 + 1.6 = 5.85, {0,2}|{1,3} 1.3 + 1.4 + 1.5 +
  // 1.9 = 6.1, {0,3}|{1,2} 1.3 + 1.35 + 1.6 + 1.9 = 6.15
  const double rt3[6] = {1.3, 1.35, 1.4, 1.5, 1.6, 1.9};
  ASSERT_TRUE(crack_facet(corner, rt3, 1.2, f));
  EXPECT_EQ(f.vertices, 0x9);
  check_invariants(corner, f, "six");
  // exact ties: the first split in the documented order
  const double rt4[6] = {1.5, 1.5, 1.5, 1.5, 1.5, 1.5};
  ASSERT_TRUE(crack_facet(corner, rt4, 1.2, f));
  EXPECT_EQ(f.vertices, 0x3);
}

TEST(CrackFacet, FourBondsThreeAtAVertex)
{
  // 01, 02, 03, 12: the triangle {0} cuts 3 over-stretched bonds and no
  // intact one; {0,1}|{2,3} (02 03 12) and {0,2}|{1,3} (01 03 12) also cut 3
  // but one intact bond each: the triangle wins.
  double     rt[6] = {1.5, 1.5, 1.5, 1.5, 1.01, 1.};
  CrackFacet f;
  ASSERT_TRUE(crack_facet(corner, rt, 1.2, f));
  EXPECT_EQ(f.vertices, 0x1);
  EXPECT_EQ(f.cut_edges, 0x07);
}

TEST(CrackFacet, RandomCellsAllSplits)
{
  // off the origin: tolerances scale with the size
  for_random_cells(3, 200, 10., [](const double *x) {
    for (int s = 0; s < 7; ++s)
      {
        CrackFacet f;
        crack_facet_of_split(x, groups[s], f);
        EXPECT_EQ(f.cut_edges, cuts[s]);
        check_invariants(x, f, "random");
      }
  });
  CrackFacet f;
  EXPECT_THROW(crack_facet_of_split(corner, 0x6, f), std::invalid_argument);
  EXPECT_THROW(crack_facet_of_split(corner, 0x0, f), std::invalid_argument);
}

TEST(CrackFacet, DegenerateCellGivesZeroAreaNoNaN)
{
  // all four vertices on a line: the facet has zero area and no normal
  const double x[12] = {0, 0, 0, 1, 0, 0, 2, 0, 0, 3, 0, 0};
  const double rt[6] = {2, 2, 2, 2, 2, 2};
  CrackFacet   f;
  ASSERT_TRUE(crack_facet(x, rt, 1.5, f));
  EXPECT_EQ(f.area, 0.);
  for (int d = 0; d < 3; ++d)
    {
      EXPECT_EQ(f.normal[d], 0.);
      EXPECT_TRUE(std::isfinite(f.centroid[d]));
    }
}

// Each point is the midpoint of its recorded edge, the recorded edges are the
// cut set, and each side lies in the face opposite the vertex that
// facet_side_opposite_vertex names: both its ends are in that face's plane,
// and the opposite vertex is off it. Independent of how the cycle was built.
TEST(CrackFacet, SidesLieInTheFacesNamed)
{
  for_random_cells(5, 50, 0., [](const double *x) {
    for (int s = 0; s < 7; ++s)
      {
        CrackFacet f;
        crack_facet_of_split(x, groups[s], f);
        unsigned int edges = 0;
        for (int k = 0; k < f.n_points; ++k)
          {
            const int ed = f.point_edges[k];
            edges |= 1u << ed;
            for (int d = 0; d < 3; ++d)
              EXPECT_NEAR(f.points[k][d],
                          0.5 * (x[3 * edge_vertices[ed][0] + d] +
                                 x[3 * edge_vertices[ed][1] + d]),
                          1e-15);
          }
        EXPECT_EQ(edges, cuts[s]);
        int faces_seen = 0;
        for (int k = 0; k < f.n_points; ++k)
          {
            const int opp = facet_side_opposite_vertex(f, k);
            ASSERT_GE(opp, 0);
            ASSERT_LT(opp, 4);
            faces_seen |= 1 << opp;
            // the plane of the face: through its 3 vertices
            int fv[3], n = 0;
            for (int v = 0; v < 4; ++v)
              if (v != opp)
                fv[n++] = v;
            double a[3], b[3], nrm[3];
            sub(x + 3 * fv[1], x + 3 * fv[0], a);
            sub(x + 3 * fv[2], x + 3 * fv[0], b);
            cross(a, b, nrm);
            const double scale = norm(nrm);
            for (const int q : {k, (k + 1) % f.n_points})
              {
                double r[3];
                sub(f.points[q], x + 3 * fv[0], r);
                EXPECT_NEAR(dot(r, nrm) / scale, 0., 1e-12);
              }
            double r[3];
            sub(x + 3 * opp, x + 3 * fv[0], r);
            EXPECT_GT(std::abs(dot(r, nrm) / scale), 1e-3);
          }
        // a triangle's sides lie in the 3 faces at its lone vertex, a
        // quad's in all 4
        EXPECT_EQ(__builtin_popcount(faces_seen), f.n_points);
      }
  });
  CrackFacet none;
  EXPECT_THROW(facet_side_opposite_vertex(none, 0), std::invalid_argument);
}
