#include <clbc/problems/observer_helpers.h>
#include <clbc/problems/run_observers.h>

#include <deal.II/base/mpi.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <iomanip>
#include <limits>

namespace clbc::problems
{
  using namespace dealii;
  using namespace internal;

  CrackObserver::CrackObserver(const lattice::Lattice             &lattice,
                               const fracture::FractureParameters &prm,
                               const std::string                  &directory,
                               const double   rayleigh_wave_speed,
                               const MPI_Comm comm)
    : crack(lattice, prm)
    , csv(directory + "/crack.csv",
          {"time",
           "crack_area",
           "n_overstretched_cells",
           "crack_speed",
           "tip_x",
           "tip_y",
           "tip_z",
           "front_position",
           "front_speed",
           "n_branches",
           "n_crack_sites",
           "main_crack_area",
           "smoothed_front_speed"})
    , directory(directory)
    , thickness(prm.thickness)
    , c_R(rayleigh_wave_speed)
    , check_interval(prm.check_interval)
    , comm(comm)
  {}

  void
  CrackObserver::row(const double t)
  {
    const auto &tip = crack.tip();
    csv.add_row({t,
                 crack.area(),
                 double(crack.n_overstretched()),
                 crack.speed(),
                 tip[0],
                 tip[1],
                 tip[2],
                 crack.front().position(),
                 crack.front_speed(),
                 double(crack.front().n_branches()),
                 double(crack.n_sites()),
                 crack.main_area(),
                 crack.smoothed_front_speed()});
    last_row_area = crack.area();
  }

  std::string
  CrackObserver::observe(const StepState &s)
  {
    if (s.repeat)
      return "";
    const unsigned int step = s.solver.step_number();
    const double       t    = s.solver.time();
    if (scans(step, s.series, s.output))
      {
        const auto t0 = Clock::now();
        crack.observe(s.solver.positions(), t, step);
        // a row whenever the area changed, not only at series steps
        if (crack.area() != last_row_area && !s.series)
          row(t);
        seconds += seconds_since(t0);
      }
    if (s.series)
      row(t);
    return "";
  }

  void
  CrackObserver::write_files()
  {
    csv.write(comm);
  }

  void
  CrackObserver::save(CheckpointData &d) const
  {
    d.tracker                 = crack.state();
    d.run.last_crack_row_area = last_row_area;
    save_series(d, 1, csv);
  }

  void
  CrackObserver::restore(const CheckpointData &d, bool)
  {
    crack.set_state(d.tracker);
    last_row_area = d.run.last_crack_row_area;
    restore_series(d, 1, csv);
  }

  void
  CrackObserver::finish(const solvers::ExplicitSolver &solver,
                        io::Json                      &results)
  {
    // the crack face's roughness, from the main crack's facets of the last
    // observation
    double rms_roughness = 0.;
    {
      const auto windows =
        crack.front().roughness(crack.main_facets(), rms_roughness);
      io::CsvSeries roughness_csv(directory + "/roughness.csv",
                                  {"window_start",
                                   "window_end",
                                   "n_facets",
                                   "facet_area",
                                   "rms_roughness",
                                   "mean_time_appeared"});
      for (const auto &w : windows)
        roughness_csv.add_row(
          {w.start, w.end, double(w.n_facets), w.area, w.rms, w.mean_time});
      roughness_csv.write(comm);
    }
    results["crack_initiated"] = crack.initiated();
    if (crack.initiated())
      {
        const auto &p                        = crack.initiation_position();
        results["crack_initiation_time"]     = crack.initiation_time();
        results["crack_initiation_position"] = std::vector<double>{p[0], p[1], p[2]};
        io::Json sites                       = io::Json::array();
        for (const auto &q : crack.initiation_positions())
          sites.push_back(std::vector<double>{q[0], q[1], q[2]});
        results["crack_initiation_positions"] = sites;
      }
    else
      {
        results["crack_initiation_time"]      = nullptr;
        results["crack_initiation_position"]  = nullptr;
        results["crack_initiation_positions"] = nullptr;
      }
    results["n_crack_sites"]                 = crack.n_sites();
    results["final_main_crack_area"]         = crack.main_area();
    results["final_crack_area"]              = crack.area();
    results["final_overstretched_cells"]     = crack.n_overstretched();
    results["max_crack_speed"]               = crack.max_speed();
    results["max_crack_speed_over_rayleigh"] = crack.max_speed() / c_R;
    // the 15-step speed is noisy (cells enter and leave the over-stretched
    // set); the mean from initiation to the end is the steadier figure
    const double t_end = solver.time();
    const double mean_speed =
      crack.initiated() && t_end > crack.initiation_time() ?
        crack.area() / (t_end - crack.initiation_time()) / thickness :
        0.;
    const auto &front                        = crack.front().state();
    results["max_front_speed"]               = crack.max_front_speed();
    results["max_front_speed_over_rayleigh"] = crack.max_front_speed() / c_R;
    results["max_smoothed_front_speed"]      = crack.max_smoothed_front_speed();
    results["max_smoothed_front_speed_over_rayleigh"] =
      crack.max_smoothed_front_speed() / c_R;
    results["front_speed_smoothing_time"] = crack.smoothing_time();
    const double before_branch            = crack.speed_before_first_branch();
    results["speed_before_first_branch"] =
      std::isnan(before_branch) ? io::Json(nullptr) : io::Json(before_branch);
    results["speed_before_first_branch_over_rayleigh"] =
      std::isnan(before_branch) ? io::Json(nullptr) :
                                  io::Json(before_branch / c_R);
    results["max_branches"]                  = front.max_branches;
    if (!std::isnan(front.first_branch_time))
      {
        const auto &p                    = front.first_branch_position;
        results["first_branch_time"]     = front.first_branch_time;
        results["first_branch_position"] = std::vector<double>{p[0], p[1], p[2]};
      }
    else
      {
        results["first_branch_time"]     = nullptr;
        results["first_branch_position"] = nullptr;
      }
    results["rms_roughness"] =
      std::isnan(rms_roughness) ? io::Json(nullptr) : io::Json(rms_roughness);
    results["branch_section_width"]           = crack.front().section_width();
    results["branch_section_lag"]             = crack.front().section_lag();
    results["min_branch_width"]               = crack.front().min_branch_width();
    results["roughness_window"]               = crack.front().roughness_window();
    results["crack_cell_size"]                = crack.front().cell_size();
    results["mean_crack_speed"]               = mean_speed;
    results["mean_crack_speed_over_rayleigh"] = mean_speed / c_R;
  }
} // namespace clbc::problems
