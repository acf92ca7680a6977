// The crack bookkeeping of a dynamic run (paper Eq. 39, post-processing only:
// it never changes the forces). Every few steps: the over-stretched cells (at
// least 3 of 6 bonds past their threshold, Lattice::crack_thresholds), their
// crack facets (model::crack_facet, in the reference configuration, so the
// area is a material measure), the crack area A(t), the apparent crack speed
// dA/dt over 15 steps divided by the thickness (every site, all branches
// summed); the crack sites (CrackSites) and, of the main crack alone, the
// tip, the initiation place, the front, its speed and branches
// (CrackFront).
#ifndef clbc_fracture_crack_tracker_h
#define clbc_fracture_crack_tracker_h

#include <clbc/fracture/crack_front.h>
#include <clbc/fracture/crack_sites.h>
#include <clbc/fracture/fracture_parameters.h>
#include <clbc/lattice/lattice.h>
#include <clbc/model/crack_facet.h>

#include <deal.II/base/point.h>

#include <array>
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
    /// crack sites at the last observation; the main crack's area (m^2)
    unsigned int n_sites   = 0;
    double       main_area = 0.;
    /// the sites' area-weighted centroids at initiation, the main crack's
    /// first
    std::vector<dealii::Point<3>> initiation_positions;
    /// (time, main crack front position) of every observation since
    /// initiation with a front
    std::vector<std::array<double, 2>> front_track;
    double smoothed_front_speed = 0., max_smoothed_front_speed = 0.;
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
    /// The main crack's facet centroid farthest from the notch tip along
    /// the tip direction; NaN until the first crack facet (then the last
    /// tip seen, should the over-stretched set empty again).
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
    /// Area-weighted centroid of the main crack's first observed facets.
    const dealii::Point<3> &
    initiation_position() const
    {
      return st.initiation_position;
    }
    /// Those of every site then, the main crack's first.
    const std::vector<dealii::Point<3>> &
    initiation_positions() const
    {
      return st.initiation_positions;
    }
    /// Connected components of the facets (CrackSites), the main crack
    /// one of them.
    unsigned int
    n_sites() const
    {
      return st.n_sites;
    }
    double
    main_area() const
    {
      return st.main_area;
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
    /// The main crack's front speed (m/s): the least-squares slope of its
    /// position over the observations of the last smoothing_time() (at
    /// least half of it observed; 0 before).
    double
    smoothed_front_speed() const
    {
      return st.smoothed_front_speed;
    }
    double
    max_smoothed_front_speed() const
    {
      return st.max_smoothed_front_speed;
    }
    /// 20 h / c_R (s), h the main crack's cell size: the time a front at
    /// c_R takes to cross 20 cells, so any front crosses several in it.
    double
    smoothing_time() const;
    /// The main crack's tip speed before its first branch (m/s): the
    /// least-squares slope of the front position from initiation to the
    /// time the front passed the first branch point (to the last
    /// observation without a branch); NaN with fewer than 3 observations.
    double
    speed_before_first_branch() const;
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
    /// Those of the main crack.
    const std::vector<Facet> &
    main_facets() const
    {
      return main;
    }

    TrackerState
    state() const;
    /// Restores a state() of a tracker on the same lattice; collective.
    void
    set_state(const TrackerState &s);

  private:
    /// the sites of st.facets, main and the front's lengths from them
    void
    find_sites();
    /// the front track and its smoothed speed after an observation at t
    void
    smooth_front_speed(double t);

    const lattice::Lattice   &lat;
    const FractureParameters &prm;
    std::vector<double>       cutoff; // per material group
    /// what state() returns, but for `front`, which front_ keeps
    TrackerState              st;
    std::vector<std::uint8_t> cracked;   // per cell, at the last observation
    CrackSiteFinder           site_finder;
    CrackSites                sites;
    std::vector<Facet>        main; // of st.facets, those of site 0
    CrackFront                front_;
    double                    c_R; // m/s, the smallest of the materials
  };
} // namespace clbc::fracture

#endif
