// The crack bookkeeping of a dynamic run (paper Eq. 39, post-processing only:
// it never changes the forces). Every few steps: the over-stretched cells (at
// least 3 of 6 bonds beyond rt = 1 + 10 eps_t of the cell's material), their
// crack facets (model::crack_facet, in the reference configuration, so the
// area is a material measure), the crack area A(t), the apparent crack speed
// dA/dt over 15 steps divided by the thickness, the crack tip and the
// initiation time and place; the crack front, its speed and branches
// (CrackFront).
#ifndef clbc_fracture_crack_tracker_h
#define clbc_fracture_crack_tracker_h

#include <clbc/fracture/crack_front.h>
#include <clbc/fracture/fracture_parameters.h>
#include <clbc/lattice/lattice.h>
#include <clbc/model/crack_facet.h>

#include <deal.II/base/point.h>

#include <utility>
#include <vector>

namespace clbc::fracture
{
  /// A crack facet of a local cell.
  struct Facet
  {
    model::CrackFacet geometry;
    double       time_appeared; // s, when the cell was first over-stretched
    double       damage;        // fraction of the cell's bonds past the cut-off
    unsigned int cell;          // flat cell index
  };

  /// One observation of the crack area, kept for the 15-step speed.
  struct Observation
  {
    unsigned int step;
    double       time, area;
    double       front_position; // NaN: no front yet
  };

  /// Everything the tracker remembers, for checkpoints: set_state(state())
  /// continues bit for bit.
  struct TrackerState
  {
    std::vector<double>      first_time; // per flat cell, NaN: never
    std::vector<Facet>       facets;     // of the last observation
    std::vector<Observation> history;
    double                   area = 0., speed = 0., max_speed = 0.;
    unsigned int             n_overstretched = 0;
    dealii::Point<3>         tip;
    bool                     initiated       = false;
    double                   initiation_time = 0.;
    dealii::Point<3>         initiation_position;
    FrontState               front;
    double                   front_speed = 0., max_front_speed = 0.;
  };

  class CrackTracker
  {
  public:
    CrackTracker(const lattice::Lattice   &lattice,
                 const FractureParameters &prm);

    /// Checks every local cell at positions x (3 per particle) at time t
    /// after `step` steps; collective. Call every 'Check interval' steps.
    void
    observe(const std::vector<double> &x, double t, unsigned int step);

    // Global results of the last observation.
    double
    area() const
    {
      return st.area;
    }
    unsigned int
    n_overstretched() const
    {
      return st.n_overstretched;
    }
    /// (A(t) - A(t')) / (t - t') / thickness (m/s), t' the time 15 steps
    /// back, at observations on the check interval (others keep the last
    /// value); 0 until 15 steps have been observed.
    double
    speed() const
    {
      return st.speed;
    }
    double
    max_speed() const
    {
      return st.max_speed;
    }
    /// The facet centroid farthest from the notch tip along the tip
    /// direction; NaN until the first crack facet (then the last tip seen,
    /// should the over-stretched set empty again).
    const dealii::Point<3> &
    tip() const
    {
      return st.tip;
    }
    bool
    initiated() const
    {
      return st.initiated;
    }
    double
    initiation_time() const
    {
      return st.initiation_time;
    }
    /// Area-weighted centroid of the first observed facets.
    const dealii::Point<3> &
    initiation_position() const
    {
      return st.initiation_position;
    }
    /// The front's rate of advance (m/s) over the same 15 steps as speed().
    double
    front_speed() const
    {
      return st.front_speed;
    }
    double
    max_front_speed() const
    {
      return st.max_front_speed;
    }
    const CrackFront &
    front() const
    {
      return front_;
    }

    /// The local cells' facets at the last observation.
    const std::vector<Facet> &
    facets() const
    {
      return st.facets;
    }

    TrackerState
    state() const;
    /// Restores a state() of a tracker on the same lattice.
    void
    set_state(const TrackerState &s);

  private:
    const lattice::Lattice   &lat;
    const FractureParameters &prm;
    std::vector<double>       threshold, cutoff; // per material group
    /// what state() returns, but for `front`, which front_ keeps
    TrackerState              st;
    std::vector<std::uint8_t> cracked; // per cell, at the last observation
    CrackFront                front_;
  };
} // namespace clbc::fracture

#endif
