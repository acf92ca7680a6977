#include <clbc/fracture/crack_tracker.h>

#include <deal.II/base/mpi.h>

#include <algorithm>
#include <cmath>
#include <limits>

namespace clbc::fracture
{
  using namespace dealii;

  namespace
  {
    // the least-squares slope of track[first, end) (position against time)
    double
    slope(const std::vector<std::array<double, 2>> &track,
          const std::size_t                         first,
          const std::size_t                         end)
    {
      double mt = 0., mx = 0.;
      for (std::size_t k = first; k < end; ++k)
        mt += track[k][0], mx += track[k][1];
      mt /= end - first, mx /= end - first;
      double stt = 0., stx = 0.;
      for (std::size_t k = first; k < end; ++k)
        stt += (track[k][0] - mt) * (track[k][0] - mt),
          stx += (track[k][0] - mt) * (track[k][1] - mx);
      return stt > 0. ? stx / stt : std::numeric_limits<double>::quiet_NaN();
    }
  } // namespace

  CrackTracker::CrackTracker(const lattice::Lattice   &lattice,
                             const FractureParameters &prm)
    : lat(lattice)
    , prm(prm)
    , cracked(lattice.arrays().n_cells(), 0)
    , site_finder(lattice, prm)
    , front_(lattice, prm)
    , c_R(std::numeric_limits<double>::infinity())
  {
    for (const auto &m : lat.materials())
      {
        cutoff.push_back(std::holds_alternative<std::vector<model::LinearSW>>(
                           lat.potentials()) ?
                           std::numeric_limits<double>::infinity() :
                           m.shape.r0);
        c_R = std::min(c_R, m.rayleigh_wave_speed());
      }
    st.first_time.assign(lat.arrays().n_cells(),
                         std::numeric_limits<double>::quiet_NaN());
    const double nan = std::numeric_limits<double>::quiet_NaN();
    st.tip           = Point<3>(nan, nan, nan);
  }

  void
  CrackTracker::observe(const std::vector<double> &x,
                        const double               t,
                        const unsigned int         step)
  {
    const auto &A = lat.arrays();
    st.facets.clear();
    std::fill(cracked.begin(), cracked.end(), 0);
    double local_area = 0.;
    // a cell needs 3 bonds past their thresholds: only the cells with 3
    // flagged bonds can have them (the same cells, far fewer evaluated),
    // from the list the step's edge passes made
    for (const unsigned int c : lat.crack_candidate_cells(x.data(), 3))
      {
        double rt[6], threshold[6];
        lat.reduced_stretches(c, x.data(), rt);
        lat.crack_thresholds(c, threshold);
        const int g        = A.cell_group[c];
        int       n_over_c = 0, n_broken = 0;
        for (int e = 0; e < 6; ++e)
          {
            n_over_c += rt[e] > threshold[e];
            n_broken += rt[e] >= cutoff[g];
          }
        if (n_over_c < 3)
          continue;
        // the facet in the reference configuration
        double Xc[12], il[6];
        A.gather_cell(c, A.X.data(), Xc, il);
        Facet f;
        if (!model::crack_facet(Xc, rt, threshold, f.geometry))
          continue;
        if (std::isnan(st.first_time[c]))
          st.first_time[c] = t;
        f.time_appeared = st.first_time[c];
        f.damage        = n_broken / 6.;
        f.cell          = c;
        local_area += f.geometry.area;
        st.facets.push_back(f);
        cracked[c] = 1;
      }

    // the area and count of every rank (in rank order, as the sum always
    // was), then the sites: the tip, the start and the front are the main
    // crack's
    const MPI_Comm      comm = lat.layout().communicator();
    const double        mine[2] = {local_area, double(st.facets.size())};
    std::vector<double> all(2 * Utilities::MPI::n_mpi_processes(comm));
    MPI_Allgather(mine, 2, MPI_DOUBLE, all.data(), 2, MPI_DOUBLE, comm);
    st.area            = 0.;
    st.n_overstretched = 0;
    for (std::size_t r = 0; r < all.size(); r += 2)
      {
        st.area += all[r];
        st.n_overstretched += static_cast<unsigned int>(all[r + 1]);
      }
    // without a cracked cell on any rank the sites and the front need no
    // collective (most checks before a crack starts)
    const bool uncracked = st.n_overstretched == 0;
    if (uncracked)
      {
        sites = CrackSites();
        main.clear();
        st.n_sites   = 0;
        st.main_area = 0.;
      }
    else
      find_sites();
    if (st.n_overstretched > 0)
      st.tip = sites.tip;
    if (st.n_overstretched > 0 && !st.initiated)
      {
        st.initiated            = true;
        st.initiation_time      = t;
        st.initiation_positions = sites.centroid;
        st.initiation_position  = sites.centroid.front();
      }

    if (uncracked)
      front_.observe_uncracked();
    else
      front_.observe(main, cracked, t);
    smooth_front_speed(t);

    // speed over the last 15 steps (their actual duration: the time step
    // may have been reduced)
    auto &history =
      st.history; // a few observations: erasing the first is cheap
    history.push_back({step, t, st.area, front_.position()});
    while (history.size() > 1 && history.front().step + 15 < step)
      history.erase(history.begin());
    // between windows (an observation off the check interval) the last
    // speeds stand
    const Observation &then = history.front();
    if (then.step + 15 == step && t > then.time)
      {
        st.speed = (st.area - then.area) / (t - then.time) / prm.thickness;
        if (!std::isnan(then.front_position) && !std::isnan(front_.position()))
          st.front_speed =
            (front_.position() - then.front_position) / (t - then.time);
      }
    st.max_speed       = std::max(st.max_speed, st.speed);
    st.max_front_speed = std::max(st.max_front_speed, st.front_speed);
  }

  void
  CrackTracker::find_sites()
  {
    sites = site_finder.find(st.facets);
    main.clear();
    for (std::size_t i = 0; i < st.facets.size(); ++i)
      if (sites.site[i] == 0)
        main.push_back(st.facets[i]);
    st.n_sites   = sites.n_sites();
    st.main_area = st.n_sites > 0 ? sites.area.front() : 0.;
  }

  double
  CrackTracker::smoothing_time() const
  {
    return 20. * front_.cell_size() / c_R;
  }

  void
  CrackTracker::smooth_front_speed(const double t)
  {
    auto &track = st.front_track;
    if (st.initiated && !std::isnan(front_.position()) &&
        (track.empty() || t > track.back()[0]))
      track.push_back({{t, front_.position()}});
    // the observations of the last smoothing time, once half of it is
    // covered (the first few checks of a crack are its whole cells)
    const double tau   = smoothing_time();
    std::size_t  first = track.size();
    while (first > 0 && track[first - 1][0] >= t - tau)
      --first;
    if (track.size() - first >= 3 && !track.empty() &&
        t - track[first][0] >= 0.5 * tau)
      st.smoothed_front_speed = slope(track, first, track.size());
    st.max_smoothed_front_speed =
      std::max(st.max_smoothed_front_speed, st.smoothed_front_speed);
  }

  double
  CrackTracker::speed_before_first_branch() const
  {
    const auto &track = st.front_track;
    const auto &front = front_.state();
    std::size_t end   = track.size();
    if (!std::isnan(front.first_branch_time))
      {
        // to the first observation at or past the branch point (the
        // branch is seen a section lag later)
        const double reach =
          (front.first_branch_position - prm.notch_tip) * prm.tip_direction;
        end = 0;
        while (end < track.size() && track[end][1] < reach &&
               track[end][0] < front.first_branch_time)
          ++end;
        end = std::min(end + 1, track.size());
      }
    return end >= 3 ? slope(track, 0, end) :
                      std::numeric_limits<double>::quiet_NaN();
  }

  TrackerState
  CrackTracker::state() const
  {
    TrackerState s = st;
    s.front        = front_.state();
    return s;
  }

  void
  CrackTracker::set_state(const TrackerState &s)
  {
    AssertThrow(s.first_time.size() == st.first_time.size(),
                ExcMessage("CrackTracker::set_state: the state is of another "
                           "lattice"));
    st = s;
    front_.set_state(s.front);
    // the flags of the facets' cells and the sites, as observe() left them
    std::fill(cracked.begin(), cracked.end(), 0);
    for (const auto &f : st.facets)
      cracked[f.cell] = 1;
    find_sites();
  }
} // namespace clbc::fracture
