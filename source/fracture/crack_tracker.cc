#include <clbc/fracture/crack_tracker.h>

#include <deal.II/base/mpi.h>

#include <algorithm>
#include <cmath>
#include <limits>

namespace clbc::fracture
{
  using namespace dealii;

  CrackTracker::CrackTracker(const lattice::Lattice   &lattice,
                             const FractureParameters &prm)
    : lat(lattice)
    , prm(prm)
    , cracked(lattice.arrays().n_cells(), 0)
    , front_(lattice, prm)
  {
    for (const auto &m : lat.materials())
      {
        threshold.push_back(m.overstretch_threshold());
        cutoff.push_back(std::holds_alternative<std::vector<model::LinearSW>>(
                           lat.potentials()) ?
                           std::numeric_limits<double>::infinity() :
                           m.shape.r0);
      }
    first_time.assign(lat.arrays().n_cells(),
                      std::numeric_limits<double>::quiet_NaN());
    const double nan = std::numeric_limits<double>::quiet_NaN();
    tip_             = Point<3>(nan, nan, nan);
  }

  void
  CrackTracker::observe(const std::vector<double> &x,
                        const double               t,
                        const unsigned int         step)
  {
    const auto &A = lat.arrays();
    local_facets.clear();
    std::fill(cracked.begin(), cracked.end(), 0);
    double   local_area = 0.;
    double   best_reach = -std::numeric_limits<double>::infinity();
    Point<3> best_tip;
    Point<3> weighted_centroid;
    for (unsigned int c = 0; c < A.n_cells(); ++c)
      {
        double rt[6];
        A.cell_stretches(c, x.data(), rt);
        const int g        = A.cell_group[c];
        int       n_over_c = 0, n_broken = 0;
        for (int e = 0; e < 6; ++e)
          {
            n_over_c += rt[e] > threshold[g];
            n_broken += rt[e] >= cutoff[g];
          }
        if (n_over_c < 3)
          continue;
        // the facet in the reference configuration
        double Xc[12], il[6];
        A.gather_cell(c, A.X.data(), Xc, il);
        Facet f;
        if (!model::crack_facet(Xc, rt, threshold[g], f.geometry))
          continue;
        if (std::isnan(first_time[c]))
          first_time[c] = t;
        f.time_appeared = first_time[c];
        f.damage        = n_broken / 6.;
        f.cell          = c;
        local_area += f.geometry.area;
        const Point<3> centroid(f.geometry.centroid[0],
                                f.geometry.centroid[1],
                                f.geometry.centroid[2]);
        weighted_centroid += f.geometry.area * centroid;
        const double reach = (centroid - prm.notch_tip) * prm.tip_direction;
        if (reach > best_reach)
          best_reach = reach, best_tip = centroid;
        local_facets.push_back(f);
        cracked[c] = 1;
      }

    // one collective: area, count, the farthest facet and the weighted
    // centroid of every rank
    const MPI_Comm      comm = lat.layout().communicator();
    std::vector<double> mine{local_area,
                             double(local_facets.size()),
                             best_reach,
                             best_tip[0],
                             best_tip[1],
                             best_tip[2],
                             weighted_centroid[0],
                             weighted_centroid[1],
                             weighted_centroid[2]};
    const auto          all = Utilities::MPI::all_gather(comm, mine);
    area_                   = 0.;
    n_over                  = 0;
    double   reach          = -std::numeric_limits<double>::infinity();
    Point<3> centroid_sum;
    for (const auto &r : all)
      {
        area_ += r[0];
        n_over += static_cast<unsigned int>(r[1]);
        if (r[1] > 0 && r[2] > reach)
          reach = r[2], tip_ = Point<3>(r[3], r[4], r[5]);
        centroid_sum += Point<3>(r[6], r[7], r[8]);
      }
    if (n_over > 0 && !initiated_)
      {
        initiated_           = true;
        initiation_time_     = t;
        initiation_position_ = centroid_sum / area_;
      }

    front_.observe(local_facets, cracked, t);

    // speed over the last 15 steps (their actual duration: the time step
    // may have been reduced)
    history.push_back({step, t, area_, front_.position()});
    while (history.size() > 1 && history.front().step + 15 < step)
      history.pop_front();
    // between windows (an observation off the check interval) the last
    // speed stands
    if (history.front().step + 15 == step && t > history.front().time)
      speed_ = (area_ - history.front().area) / (t - history.front().time) /
               prm.thickness;
    max_speed_ = std::max(max_speed_, speed_);
    if (history.front().step + 15 == step && t > history.front().time &&
        !std::isnan(history.front().front_position) &&
        !std::isnan(front_.position()))
      front_speed_ = (front_.position() - history.front().front_position) /
                     (t - history.front().time);
    max_front_speed_ = std::max(max_front_speed_, front_speed_);
  }

  TrackerState
  CrackTracker::state() const
  {
    TrackerState s;
    s.first_time = first_time;
    s.facets     = local_facets;
    s.history.assign(history.begin(), history.end());
    s.area                = area_;
    s.speed               = speed_;
    s.max_speed           = max_speed_;
    s.n_overstretched     = n_over;
    s.tip                 = tip_;
    s.initiated           = initiated_;
    s.initiation_time     = initiation_time_;
    s.initiation_position = initiation_position_;
    s.front               = front_.state();
    s.front_speed         = front_speed_;
    s.max_front_speed     = max_front_speed_;
    return s;
  }

  void
  CrackTracker::set_state(const TrackerState &s)
  {
    AssertThrow(s.first_time.size() == first_time.size(),
                ExcMessage("CrackTracker::set_state: the state is of another "
                           "lattice"));
    first_time   = s.first_time;
    local_facets = s.facets;
    history.assign(s.history.begin(), s.history.end());
    area_                = s.area;
    speed_               = s.speed;
    max_speed_           = s.max_speed;
    n_over               = s.n_overstretched;
    tip_                 = s.tip;
    initiated_           = s.initiated;
    initiation_time_     = s.initiation_time;
    initiation_position_ = s.initiation_position;
    front_.set_state(s.front);
    front_speed_     = s.front_speed;
    max_front_speed_ = s.max_front_speed;
    // the flags of the facets' cells, as observe() left them
    std::fill(cracked.begin(), cracked.end(), 0);
    for (const auto &f : local_facets)
      cracked[f.cell] = 1;
  }
} // namespace clbc::fracture
