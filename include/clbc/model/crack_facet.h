// The crack facet of an over-stretched tetrahedron (paper Eq. 39 and Fig. 9),
// for post-processing only: the forces never see it.
//
// A tet with at least 3 of its 6 bonds stretched beyond a threshold (the
// paper's rt = 1 + 10 eps_t) holds one facet: the surface separating its
// vertices into two groups, through the midpoints of the bonds it cuts. A 1|3
// split (a lone vertex) cuts the 3 bonds at that vertex and gives a triangle;
// a 2|2 split cuts the 4 bonds not inside either pair and gives a
// quadrilateral, in fact always a parallelogram: for {a,b}|{c,d} its sides are
// (x_a - x_b)/2 and (x_d - x_c)/2.
//
// Choice of the split. The over-stretched set O is rarely exactly one of the 7
// cut sets (4 of type 1|3, 3 of type 2|2). Among the 7 partitions, the one
// whose cut set C maximises, in this order:
//   1. |C n O|, the over-stretched bonds it cuts;
//   2. -|C \ O|, the intact bonds it would cut (a crack runs through
//      over-stretched bonds: where a triangle and a quad tie on 1., e.g. 4
//      bonds of which 3 meet at a vertex, the triangle wins);
//   3. the mean rt over C (all of C's bonds; a mean, so triangles and quads
//      compare fairly);
//   4. the first in the order {0}, {1}, {2}, {3}, {0,1}, {0,2}, {0,3} (exact
//      ties, e.g. symmetric test cells).
#ifndef clbc_model_crack_facet_h
#define clbc_model_crack_facet_h

#include <cstdint>

namespace clbc::model
{
  struct CrackFacet
  {
    int n_points = 0; ///< 3 (1|3 split) or 4 (2|2 split), 0 if none
    /// The polygon, convex and in cyclic order, counter-clockwise seen from
    /// the tip of `normal` (its vector area is area * normal).
    double points[4][3] = {};
    double area         = 0.; ///< m^2
    double centroid[3]  = {}; ///< area centroid
    /// Unit normal, pointing from the separated group `vertices` to the other
    /// one; zero for a degenerate (zero-area) facet.
    double normal[3] = {};
    /// Bit e: edge e (CellTopology order (0,1)(0,2)(0,3)(1,2)(1,3)(2,3)) is
    /// cut by the facet.
    std::uint8_t cut_edges = 0;
    /// Bit v: vertex v is on the side `normal` points away from: the lone
    /// vertex of a 1|3 split, the pair holding vertex 0 of a 2|2 split.
    std::uint8_t vertices = 0;
    /// points[k] is the midpoint of edge point_edges[k] (CellTopology order).
    std::uint8_t point_edges[4] = {};
  };

  /// The tet face that side k of the facet (from points[k] to
  /// points[(k + 1) % n_points]) lies in, as the vertex opposite it: the
  /// side joins the midpoints of two edges of that face. Two cells sharing a
  /// face both reach the side when both cut that face.
  int
  facet_side_opposite_vertex(const CrackFacet &f, int k);

  /// The facet of a tet with vertex positions xc[12] (any configuration:
  /// reference or current) whose bonds have normalised stretches rt[6]
  /// (CellTopology edge order); a bond is over-stretched when
  /// rt[e] > threshold. Returns false (and f.n_points = 0) when fewer than 3
  /// bonds are over-stretched; else chooses the split by the rule above.
  bool
  crack_facet(const double xc[12],
              const double rt[6],
              double       threshold,
              CrackFacet  &f);
  /// The same with a threshold per bond: over-stretched when rt[e] >
  /// threshold[e].
  bool
  crack_facet(const double xc[12],
              const double rt[6],
              const double threshold[6],
              CrackFacet  &f);

  /// The facet of a given split, for a vertex group `vertices` (bit v: vertex
  /// v) of 1 or 2 vertices, 2 only if holding vertex 0: one of
  /// 0x1, 0x2, 0x4, 0x8, 0x3, 0x5, 0x9. Throws std::invalid_argument otherwise.
  void
  crack_facet_of_split(const double xc[12],
                       std::uint8_t vertices,
                       CrackFacet  &f);
} // namespace clbc::model

#endif
