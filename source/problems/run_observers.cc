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

  namespace
  {
    using Clock = std::chrono::steady_clock;

    double
    seconds_since(const Clock::time_point t0)
    {
      return std::chrono::duration<double>(Clock::now() - t0).count();
    }

    /// Series k of a checkpoint back into `csv`, its columns checked.
    void
    restore_series(const CheckpointData &d,
                   const unsigned int    k,
                   io::CsvSeries        &csv,
                   const std::string    &file)
    {
      if (d.series.size() != 3)
        throw CheckpointError("checkpoint '" + file + "' holds " +
                              std::to_string(d.series.size()) +
                              " CSV series, expected 3");
      if (d.series[k].columns != csv.column_names())
        throw CheckpointError("checkpoint '" + file +
                              "': its CSV series " + std::to_string(k) +
                              " has other columns");
      csv.set_rows(d.series[k].rows);
    }

    void
    save_series(CheckpointData &d, const unsigned int k, const io::CsvSeries &csv)
    {
      if (d.series.size() < 3)
        d.series.resize(3);
      d.series[k] = {csv.column_names(), csv.all_rows()};
    }
  } // namespace


  // ---- CrackObserver

  CrackObserver::CrackObserver(const lattice::Lattice             &lattice,
                               const fracture::FractureParameters &prm,
                               const std::string                  &directory,
                               const double rayleigh_wave_speed,
                               const MPI_Comm                      comm)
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
           "n_branches"})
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
                 double(crack.front().n_branches())});
    last_row_area = crack.area();
  }

  std::string
  CrackObserver::observe(const StepState &s)
  {
    if (s.repeat)
      return "";
    const unsigned int step = s.solver.step_number();
    const double       t    = s.solver.time();
    if (step % check_interval == 0 || s.series || s.output)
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
    restore_series(d, 1, csv, "");
  }

  void
  CrackObserver::finish(const solvers::ExplicitSolver &solver,
                        io::Json                      &results)
  {
    // the crack face's roughness, from the facets of the last observation
    double rms_roughness = 0.;
    {
      const auto windows = crack.front().roughness(crack.facets(), rms_roughness);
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
      }
    else
      {
        results["crack_initiation_time"]     = nullptr;
        results["crack_initiation_position"] = nullptr;
      }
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
    results["mean_crack_speed"]               = mean_speed;
    results["mean_crack_speed_over_rayleigh"] = mean_speed / c_R;
  }


  // ---- EnergyBalance

  EnergyBalance::EnergyBalance(const lattice::Lattice        &lattice,
                               const solvers::ExplicitSolver &solver,
                               const double                   max_energy_growth,
                               const std::string             &directory,
                               const MPI_Comm                 comm)
    : csv(directory + "/energy.csv",
          {"time", "kinetic", "strain", "external_work", "residual"})
    , max_growth(max_energy_growth)
    , comm(comm)
    , K0(solver.kinetic_energy())
    , U0(solver.strain_energy())
  {
    // A floor for the balance's scale at the round-off level of the strain
    // energy, a sum of small differences of bond energies of order a (J): a
    // body at rest has K0 = U0 = W = 0 but for that noise.
    double bond_energy_scale = 0.;
    for (const double a : lattice.arrays().edge_a)
      bond_energy_scale += std::abs(a);
    energy_floor = 1e-12 * Utilities::MPI::sum(bond_energy_scale, comm);
  }

  std::string
  EnergyBalance::observe(const StepState &s)
  {
    if (!s.series)
      return "";
    const auto  &solver = s.solver;
    const double K = solver.kinetic_energy(), U = solver.strain_energy(),
                 W        = solver.external_work();
    const double residual = K + U - K0 - U0 - W;
    csv.add_row({solver.time(), K, U, W, residual});
    max_work           = std::max(max_work, std::abs(W));
    const double scale = std::max({std::abs(W), K0 + U0, energy_floor});
    max_relative_residual =
      std::max(max_relative_residual, std::abs(residual) / scale);
    if (max_growth > 0. && residual > max_growth * scale)
      {
        char buf[512];
        std::snprintf(buf,
                      sizeof(buf),
                      "the energy balance residual K + U - K0 - U0 - W_ext = "
                      "%.3e J exceeds %g ('Time/Max energy growth') of %.3e J "
                      "at step %u, t = %.6e s: energy is being created (an "
                      "instability)",
                      residual,
                      max_growth,
                      scale,
                      solver.step_number(),
                      solver.time());
        return buf;
      }
    return "";
  }

  void
  EnergyBalance::write_files()
  {
    csv.write(comm);
  }

  void
  EnergyBalance::save(CheckpointData &d) const
  {
    d.run.K0                    = K0;
    d.run.U0                    = U0;
    d.run.energy_floor          = energy_floor;
    d.run.max_relative_residual = max_relative_residual;
    d.run.max_work              = max_work;
    save_series(d, 0, csv);
  }

  void
  EnergyBalance::restore(const CheckpointData &d, bool)
  {
    K0                    = d.run.K0;
    U0                    = d.run.U0;
    energy_floor          = d.run.energy_floor;
    max_relative_residual = d.run.max_relative_residual;
    max_work              = d.run.max_work;
    restore_series(d, 0, csv, "");
  }

  void
  EnergyBalance::finish(const solvers::ExplicitSolver &,
                        io::Json &results)
  {
    results["max_energy_residual_relative"] = max_relative_residual;
  }


  // ---- ProbeSeries

  ProbeSeries::ProbeSeries(const lattice::DofLayout            &layout,
                           const std::vector<dealii::Point<3>> &points,
                           const std::string                   &directory,
                           const MPI_Comm                       comm)
    : local(3 * points.size(), -1)
    , csv(directory + "/probes.csv",
          [&]() {
            std::vector<std::string> columns{"time"};
            for (unsigned int k = 0; k < points.size(); ++k)
              for (const char *c : {"_ux", "_uy", "_uz"})
                columns.push_back("p" + std::to_string(k) + c);
            return columns;
          }())
    , comm(comm)
  {
    const auto        &X       = layout.reference_positions();
    const unsigned int n_owned = layout.partitioner()->locally_owned_size();
    for (unsigned int k = 0; k < points.size(); ++k)
      {
        double best = std::numeric_limits<double>::max();
        int    node = -1;
        for (unsigned int i = 0; i < layout.n_nodes(); ++i)
          if (layout.node_local_index()[3 * i] < n_owned)
            {
              const double d = points[k].distance(
                Point<3>(X[3 * i], X[3 * i + 1], X[3 * i + 2]));
              if (d < best)
                best = d, node = i;
            }
        const auto mm = Utilities::MPI::min_max_avg(best, comm);
        if (Utilities::MPI::this_mpi_process(comm) == mm.min_index && node >= 0)
          for (unsigned int c = 0; c < 3; ++c)
            local[3 * k + c] = layout.node_local_index()[3 * node + c];
      }
  }

  std::string
  ProbeSeries::observe(const StepState &s)
  {
    if (!s.series || local.empty())
      return "";
    std::vector<double> row(local.size(), 0.);
    for (unsigned int k = 0; k < row.size(); ++k)
      if (local[k] >= 0)
        row[k] = s.solver.displacement().local_element(local[k]);
    MPI_Allreduce(MPI_IN_PLACE, row.data(), row.size(), MPI_DOUBLE, MPI_SUM, comm);
    row.insert(row.begin(), s.solver.time());
    csv.add_row(row);
    return "";
  }

  void
  ProbeSeries::write_files()
  {
    if (!local.empty())
      csv.write(comm);
  }

  void
  ProbeSeries::save(CheckpointData &d) const
  {
    save_series(d, 2, csv);
  }

  void
  ProbeSeries::restore(const CheckpointData &d, bool)
  {
    restore_series(d, 2, csv, "");
  }


  // ---- FieldOutputObserver

  FieldOutputObserver::FieldOutputObserver(
    const lattice::Lattice       &lattice,
    const fracture::CrackTracker &tracker,
    const io::OutputParameters   &prm,
    const MPI_Comm                comm)
    : lattice(lattice)
    , tracker(tracker)
    , prm(prm)
    , vtu_steps(prm.output_time_interval > 0. ? 0 : prm.vtu_interval)
    , next_output_time(prm.output_time_interval)
  {
    if (prm.write_vtu)
      {
        const bool background = prm.write_in_background;
        vtu = std::make_unique<io::FieldOutput>(prm, comm, background);
        crack_vtu =
          std::make_unique<io::CrackSurfaceOutput>(prm, comm, background);
      }
  }

  bool
  FieldOutputObserver::due(const unsigned int next,
                           const double       t_next,
                           const bool         last) const
  {
    return last ||
           (prm.write_vtu &&
            (vtu_steps > 0 ? next % vtu_steps == 0 :
                             t_next >= next_output_time * (1. - 1e-12)));
  }

  std::string
  FieldOutputObserver::observe(const StepState &s)
  {
    wrote_now = false;
    if (!s.output)
      return "";
    const auto t0 = Clock::now();
    const auto &solver = s.solver;
    last_step          = solver.step_number();
    if (vtu)
      {
        vtu->write(lattice,
                   solver.displacement(),
                   solver.ghosted_velocity(),
                   solver.step_number(),
                   solver.time());
        crack_vtu->write(tracker.facets(), solver.step_number(), solver.time());
        ++n_outputs;
      }
    if (s.loop && vtu_steps == 0)
      while (next_output_time <= solver.time() * (1. + 1e-12))
        next_output_time += prm.output_time_interval;
    wrote_now = true;
    seconds += seconds_since(t0);
    return "";
  }

  void
  FieldOutputObserver::save(CheckpointData &d) const
  {
    d.run.n_outputs        = n_outputs;
    d.run.last_output_step = last_step;
    d.run.next_output_time = next_output_time;
    if (vtu) // (a background write finished: its step recorded)
      d.outputs = {vtu->records(), crack_vtu->records()};
  }

  void
  FieldOutputObserver::restore(const CheckpointData &d, const bool same_partition)
  {
    n_outputs        = d.run.n_outputs;
    last_step        = d.run.last_output_step;
    next_output_time = d.run.next_output_time;
    if (vtu && d.outputs.size() == 2)
      {
        vtu->restore(d.outputs[0], same_partition);
        crack_vtu->restore(d.outputs[1]);
      }
  }

  void
  FieldOutputObserver::finish(const solvers::ExplicitSolver &,
                              io::Json &results)
  {
    if (vtu) // the records of the last output written in the background
      {
        const auto t0 = Clock::now();
        vtu->finish();
        crack_vtu->finish();
        seconds += seconds_since(t0);
      }
    results["n_vtu_outputs"] = n_outputs;
  }


  // ---- ProgressReport

  ProgressReport::ProgressReport(dealii::ConditionalOStream   &log,
                                 const fracture::CrackTracker &tracker,
                                 const double                  interval,
                                 const double                  n_cells,
                                 const double                  end_time,
                                 const solvers::StabilityWatch &watch,
                                 const MPI_Comm                comm)
    : log(log)
    , tracker(tracker)
    , watch(watch)
    , interval(interval)
    , n_cells(n_cells)
    , t_end(end_time)
    , comm(comm)
    , last_clock(Clock::now())
    , last_step(0)
    , last_t(0.)
  {}

  std::string
  ProgressReport::observe(const StepState &s)
  {
    printed_now = false;
    if (!s.loop)
      return "";
    const unsigned int step = s.solver.step_number();
    const double       t    = s.solver.time();
    // Progress lines write the CSVs (collectively): the wall clock of rank
    // 0 decides for all, or ranks would part ways.
    const double since = seconds_since(last_clock);
    bool         due   = s.last;
    if (s.series && !s.last)
      due = Utilities::MPI::broadcast(comm, since >= interval, 0);
    if (!due)
      return "";
    const double rate     = (step - last_step) / std::max(since, 1e-9);
    const double sim_rate = (t - last_t) / std::max(since, 1e-9);
    const double eta      = (t_end - t) / std::max(sim_rate, 1e-300);
    const double dt       = watch.time_step();
    char         note[64] = "";
    if (dt < watch.state().dt_nominal)
      std::snprintf(note, sizeof(note), "  (dt %.3g s)", dt);
    log << "  " << std::setw(7) << step << "  " << std::scientific
        << std::setprecision(4) << t << std::defaultfloat << "  "
        << std::setw(9) << std::setprecision(4) << rate << "  "
        << std::setw(12) << std::setprecision(4) << rate * n_cells << "   "
        << std::setw(14) << std::setprecision(4) << tracker.area() << "   "
        << std::setprecision(3) << eta << " s" << note << std::endl;
    printed_now = true;
    last_clock  = Clock::now();
    last_step   = step;
    last_t      = t;
    return "";
  }

  void
  ProgressReport::start(const unsigned int step, const double t)
  {
    last_clock = Clock::now();
    last_step  = step;
    last_t     = t;
  }
} // namespace clbc::problems
