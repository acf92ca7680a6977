// The crack front and its branches, from the facets of the main crack at
// one observation (post-processing only; CrackSites finds the main crack).
//
// Front: the sides of crack facets that border an uncracked cell, i.e. a side
// in a face whose other cell holds no facet; sides on the domain boundary
// are the surface's outer edge, not front. Its position is the farthest
// reach of a front side's midpoint from the notch tip along the tip
// direction.
//
// Branches: the crack surface is cut by a section normal to the tip
// direction, a band of width w centred `lag` behind the front position.
// Facets in the band that share a cut bond (a facet vertex) are connected;
// each connected piece at least `min_width` long in the specimen plane (the
// diagonal of its facets' extent along the tip direction and across the
// path: the thickness coordinate does not count, so a column of process-zone
// cells through the thickness is no branch, nor are scattered cells, while
// a crack crossing the band spans its width) is one branch. When two or more
// are first seen, the surface behind is cut into bands of width w and the
// branch point is where the count first exceeds one.
//
// Roughness: the facet centroids' deviation, along the mean crack normal,
// from a least-squares line of the path in each window of crack length.
//
// Lengths left at 0 in the parameters follow h, the edge of a regular
// tetrahedron of the mean volume of the facets' own cells, at each
// observation: a graded mesh's coarse cells away from the crack do not widen
// the windows.
#ifndef clbc_fracture_crack_front_h
#define clbc_fracture_crack_front_h

#include <clbc/fracture/cell_neighbours.h>
#include <clbc/fracture/fracture_parameters.h>
#include <clbc/lattice/lattice.h>
#include <clbc/model/crack_facet.h>

#include <deal.II/base/point.h>

#include <array>
#include <cstdint>
#include <limits>
#include <string>
#include <vector>

namespace clbc::fracture
{
  struct Facet;

  /// What the front remembers between observations, for checkpoints.
  struct FrontState
  {
    /// m along the tip direction; NaN: no front yet
    double       position     = std::numeric_limits<double>::quiet_NaN();
    unsigned int n_branches   = 0;
    unsigned int max_branches = 0;
    /// m, the h of the last observation; NaN: the mesh's mean (no facet
    /// yet)
    double cell_size = std::numeric_limits<double>::quiet_NaN();
    /// s; NaN: no branch yet
    double first_branch_time = std::numeric_limits<double>::quiet_NaN();
    dealii::Point<3> first_branch_position;
    /// A section with two branches or more, not yet a branch: it becomes
    /// the first branch once the front has run on by a section width with
    /// two branches or more at every check (two pieces that join again
    /// while the front stands are a bridged crack, not two arms). Its time
    /// (s; NaN: none pending), the front then (m) and its branch point.
    double branch_candidate_time  = std::numeric_limits<double>::quiet_NaN();
    double branch_candidate_front = std::numeric_limits<double>::quiet_NaN();
    dealii::Point<3> branch_candidate_position;
  };

  /// One window of roughness.csv.
  struct RoughnessWindow
  {
    double       start, end; // m along the tip direction from the notch tip
    unsigned int n_facets;
    double       area;      // m^2
    double       rms;       // m
    double       mean_time; // s, area-weighted time the facets appeared
  };

  class CrackFront
  {
  public:
    CrackFront(const lattice::Lattice &lattice, const FractureParameters &prm);

    /// The front and branches of the main crack's local facets `facets`
    /// at time t, with `cracked` the flag of every cell that holds a facet
    /// (of any site); h from the facets' cells; collective.
    void
    observe(const std::vector<Facet>        &facets,
            const std::vector<std::uint8_t> &cracked,
            double                           t);
    /// The same when no rank has a facet (every rank knows it): what
    /// observe() would find, without its collectives.
    void
    observe_uncracked();

    /// Front position (m along the tip direction from the notch tip); NaN
    /// before the first front side (then the last one seen).
    double
    position() const
    {
      return s.position;
    }
    /// Front sides over all ranks at the last observation.
    unsigned long
    n_front_sides() const
    {
      return n_sides;
    }
    unsigned int
    n_branches() const
    {
      return s.n_branches;
    }
    const FrontState &
    state() const
    {
      return s;
    }
    void
    set_state(const FrontState &state);
    /// h in use (m): of the main crack's cells, or the mesh's mean cell
    /// before the first facet.
    double
    cell_size() const
    {
      return h;
    }
    /// Band width, lag and minimum branch width in use (m).
    double
    section_width() const
    {
      return width;
    }
    double
    section_lag() const
    {
      return lag;
    }
    double
    min_branch_width() const
    {
      return min_width;
    }
    double
    roughness_window() const
    {
      return window;
    }
    /// The sides of the local facets that are front, as point pairs.
    const std::vector<std::array<dealii::Point<3>, 2>> &
    local_sides() const
    {
      return sides;
    }

    /// Roughness per window of crack length for facets `facets`, on rank 0
    /// (empty elsewhere), and in `rms_before_branch` the area-weighted RMS
    /// over the windows ahead of the notch tip and behind the first branch
    /// point of the facets that had appeared by the first branch (all of
    /// them without a branch; NaN without facets); collective.
    std::vector<RoughnessWindow>
    roughness(const std::vector<Facet> &facets,
              double                   &rms_before_branch) const;

    /// The global key of the bond between local nodes i and j.
    std::uint64_t
    bond_key(int i, int j) const;

  private:
    /// Branches among the facets whose reach lies in [lo, hi): the pieces
    /// gathered on rank 0, the count broadcast; `centroid` (if given)
    /// receives the area-weighted centroid of those facets.
    unsigned int
    count_branches(const std::vector<Facet> &facets,
                   double                    lo,
                   double                    hi,
                   dealii::Point<3>         *centroid) const;
    double
    reach(const double *p) const;
    /// Where the branches seen in the section begin: the centroid of the
    /// last band behind it with one branch (or none) and the band after
    /// it; collective.
    dealii::Point<3>
    branch_point(const std::vector<Facet> &facets) const;
    /// width, lag, min_width and window of h = cell_size
    void
    set_lengths(double cell_size);

    const lattice::Lattice    &lat;
    const FractureParameters  &prm;
    CellNeighbours             neighbours;
    std::vector<std::uint32_t> node_id; // global, per local node
    double                     mesh_h = 0., h = 0.;
    double        width = 0., lag = 0., min_width = 0., window = 0.;
    FrontState    s;
    unsigned long n_sides = 0;
    std::vector<std::array<dealii::Point<3>, 2>> sides;
  };
} // namespace clbc::fracture

#endif
