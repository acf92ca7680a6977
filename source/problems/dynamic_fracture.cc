#include <clbc/fracture/crack_tracker.h>
#include <clbc/io/crack_surface_output.h>
#include <clbc/io/csv_series.h>
#include <clbc/io/field_output.h>
#include <clbc/io/stop_signals.h>
#include <clbc/loads/dynamic_loads.h>
#include <clbc/problems/checkpoint.h>
#include <clbc/problems/dynamic_fracture.h>
#include <clbc/solvers/explicit_solver.h>
#include <clbc/solvers/stability_watch.h>
#include <clbc/utilities/agreed_error.h>
#include <clbc/model/stable_time_step.h>

#include <deal.II/base/mpi.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <iomanip>
#include <limits>
#include <memory>
#include <sstream>
#include <unistd.h>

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

    std::string
    fixed_format(const char *format, double v)
    {
      char buf[64];
      std::snprintf(buf, sizeof(buf), format, v);
      return buf;
    }

    std::string
    describe_point(const Point<3> &p)
    {
      std::ostringstream m;
      m << "(" << p[0] << ", " << p[1] << ", " << p[2] << ") m";
      return m.str();
    }

    // The time step of a run from t = 0: the user's, checked against the
    // initial state's bound, made to end exactly at the end time.
    double
    start_time_step(solvers::ExplicitSolver       &solver,
                    const solvers::TimeParameters &tp,
                    ConditionalOStream            &log,
                    solvers::StableStep           &initial,
                    unsigned int                  &n_steps_total)
    {
      initial   = solver.stable_time_step();
      double dt = tp.time_step;
      if (dt == 0. ||
          (tp.limit_to_stable && dt > tp.safety_factor * initial.dt))
        {
          if (dt > 0.)
            log << "  'Time/Time step' " << dt << " s reduced to "
                << tp.safety_factor << " x the stable estimate " << initial.dt
                << " s ('Time/Limit to stable estimate')" << std::endl;
          dt = tp.safety_factor * initial.dt;
        }
      else if (dt > tp.safety_factor * initial.dt)
        {
          std::ostringstream m;
          m << "entry 'Time/Time step' = " << dt << " s is above the stable "
            << "estimate of the initial state: " << tp.safety_factor
            << " ('Time/Safety factor') x " << initial.dt
            << " s = " << tp.safety_factor * initial.dt
            << " s, set by the cell at " << describe_point(initial.worst_cell)
            << " (material id " << initial.worst_material
            << "); choose a step at most that, or 0 for it";
          if (!tp.allow_unstable)
            throw Agreed<std::invalid_argument>(
              m.str() +
              " ('Time/Limit to stable estimate' takes the estimate instead, "
              "'Time/Allow unstable time step' runs it anyway)");
          log << "  warning: " << m.str() << std::endl;
        }
      // equal steps that end exactly at the end time
      n_steps_total =
        static_cast<unsigned int>(std::ceil(tp.end_time / dt * (1. - 1e-12)));
      dt = tp.end_time / n_steps_total;
      solver.set_time_step(dt);
      solver.initialize();
      return dt;
    }
  } // namespace

  bool
  run_dynamic_fracture(Simulation           &sim,
                       io::Json             &results,
                       RegressionLines      &regression,
                       const RestartOptions &restart)
  {
    const auto    &prm  = sim.prm;
    const MPI_Comm comm = sim.comm;
    auto          &log  = sim.log;

    const loads::DynamicLoads loads(
      prm.loads,
      *sim.layout,
      [&](const loads::Target &target, unsigned int c, const std::string &entry) {
        return target.is_boundary ?
                 sim.boundary_dofs(target.boundary_id, c, entry) :
                 sim.node_set_dofs(target.node_set, c, entry);
      });
    log << "Dynamic fracture: " << loads.n_prescribed_global
        << " prescribed degrees of freedom, " << loads.n_traction_global
        << " loaded by tractions" << std::endl;
    for (unsigned int k = 0; k < loads.traction_area.size(); ++k)
      log << "  traction '" << prm.loads.traction[k].text << "' on "
          << loads.traction_area[k] << " m^2" << std::endl;
    results["traction_areas"] = loads.traction_area;

    // a restart: the whole state from a checkpoint of this mesh and input
    const DynamicCheckpoint checkpoint(sim, loads, restart.parameters);
    const bool              restarting = !restart.restart_file.empty();
    CheckpointData          restored;
    bool                    same_partition = true;
    const auto             &tp = prm.time;
    if (restarting)
      {
        restored = checkpoint.read(restart.restart_file, same_partition);
        log << "  restart from " << restart.restart_file << " at step "
            << restored.solver.n_steps << ", t = " << restored.solver.t
            << " s ("
            << (!restored.same_build ?
                  "another build: continues, no longer bit for bit" :
                  same_partition ? "the same partition: continues bit for bit" :
                                   "another partition: continues to round-off")
            << ")" << std::endl;
        results["restarted_from"]     = restart.restart_file;
        results["restarted_at_step"]  = restored.solver.n_steps;
        results["restart_same_build"] = restored.same_build;
        results["restart_written_by"] = restored.written_by.describe();
      }
    else
      {
        results["restarted_from"]     = nullptr;
        results["restarted_at_step"]  = nullptr;
        results["restart_same_build"] = nullptr;
        results["restart_written_by"] = nullptr;
      }

    solvers::ExplicitSolver solver(*sim.lattice,
                                   loads,
                                   tp.time_step > 0. ? tp.time_step : 1e-12);
    solver.initialize();
    solvers::StableStep initial;
    double              dt = tp.time_step;
    unsigned int        n_steps_total;
    if (restarting)
      {
        initial.dt = restored.run.stable_dt_initial;
        dt         = restored.run.dt;
        solver.set_state(restored.solver);
        n_steps_total =
          solver.step_number() +
          static_cast<unsigned int>(std::ceil(
            std::max(tp.end_time - solver.time(), 0.) / dt * (1. - 1e-12)));
      }
    else
      dt = start_time_step(solver, tp, log, initial, n_steps_total);
    // the stable-step watch, its sensitivity the largest of the potentials'
    double sensitivity = 0.;
    std::visit(
      [&](const auto &pots) {
        for (const auto &p : pots)
          sensitivity = std::max(sensitivity, model::compression_sensitivity(p));
      },
      sim.lattice->potentials());
    solvers::StabilityWatch watch(tp, sensitivity, prm.output.verbosity, log);
    if (restarting)
      {
        const auto &r = restored.run;
        solver.set_watch_arrays(restored.watch);
        watch.start(solver,
                    solvers::WatchState{r.dt,
                                        r.dt_nominal,
                                        r.min_dt,
                                        r.n_reductions,
                                        r.warned_dt,
                                        r.n_full_checks,
                                        r.n_trips,
                                        r.n_rollbacks,
                                        r.n_backstop_finds},
                    !restored.watch.w2.empty());
      }
    else
      watch.start(solver, initial, dt);
    const double n_cells = sim.mesh_info.n_cells;
    log << "  time step " << dt << " s (stable estimate " << initial.dt
        << " s), " << n_steps_total << " steps to " << tp.end_time << " s"
        << (tp.adapt ? " (more if the stable step falls)" : "")
        << std::endl;

    const auto &material = sim.lattice->materials();
    double      c_R      = material.front().rayleigh_wave_speed();
    for (const auto &m : material)
      c_R = std::min(c_R, m.rayleigh_wave_speed());

    fracture::CrackTracker tracker(*sim.lattice, prm.fracture);
    std::unique_ptr<io::FieldOutput>        vtu;
    std::unique_ptr<io::CrackSurfaceOutput> crack_vtu;
    if (prm.output.write_vtu)
      {
        const bool background = prm.output.write_in_background;
        vtu = std::make_unique<io::FieldOutput>(prm.output, comm, background);
        crack_vtu =
          std::make_unique<io::CrackSurfaceOutput>(prm.output, comm, background);
      }
    io::CsvSeries energy_csv(prm.output.directory + "/energy.csv",
                             {"time", "kinetic", "strain", "external_work", "residual"});
    io::CsvSeries crack_csv(prm.output.directory + "/crack.csv",
                            {"time",
                             "crack_area",
                             "n_overstretched_cells",
                             "crack_speed",
                             "tip_x",
                             "tip_y",
                             "tip_z",
                             "front_position",
                             "front_speed",
                             "n_branches"});

    // probes: the owner of the nearest vertex records it
    const auto            &probe_points = prm.output.probe_points;
    std::vector<int>       probe_local(3 * probe_points.size(), -1);
    std::vector<std::string> probe_columns{"time"};
    {
      const auto        &layout  = *sim.layout;
      const auto        &X       = layout.reference_positions();
      const unsigned int n_owned = layout.partitioner()->locally_owned_size();
      for (unsigned int k = 0; k < probe_points.size(); ++k)
        {
          double best = std::numeric_limits<double>::max();
          int    node = -1;
          for (unsigned int i = 0; i < layout.n_nodes(); ++i)
            if (layout.node_local_index()[3 * i] < n_owned)
              {
                const double d = probe_points[k].distance(
                  Point<3>(X[3 * i], X[3 * i + 1], X[3 * i + 2]));
                if (d < best)
                  best = d, node = i;
              }
          const auto mm = Utilities::MPI::min_max_avg(best, comm);
          if (Utilities::MPI::this_mpi_process(comm) == mm.min_index && node >= 0)
            for (unsigned int c = 0; c < 3; ++c)
              probe_local[3 * k + c] = layout.node_local_index()[3 * node + c];
          for (const char *c : {"_ux", "_uy", "_uz"})
            probe_columns.push_back("p" + std::to_string(k) + c);
        }
    }
    io::CsvSeries probe_csv(prm.output.directory + "/probes.csv", probe_columns);
    auto          probe_row = [&]() {
      if (probe_points.empty())
        return;
      std::vector<double> row(probe_local.size(), 0.);
      for (unsigned int k = 0; k < row.size(); ++k)
        if (probe_local[k] >= 0)
          row[k] = solver.displacement().local_element(probe_local[k]);
      MPI_Allreduce(MPI_IN_PLACE, row.data(), row.size(), MPI_DOUBLE, MPI_SUM, comm);
      row.insert(row.begin(), solver.time());
      probe_csv.add_row(row);
    };

    double       output_time      = 0.; // in output steps
    unsigned int n_outputs        = restored.run.n_outputs;
    unsigned int last_output_step = restored.run.last_output_step;
    auto         write_output     = [&]() {
      const auto t0    = Clock::now();
      last_output_step = solver.step_number();
      if (vtu)
        {
          vtu->write(*sim.lattice,
                     solver.displacement(),
                     solver.ghosted_velocity(),
                     solver.step_number(),
                     solver.time());
          crack_vtu->write(tracker.facets(), solver.step_number(), solver.time());
          ++n_outputs;
        }
      energy_csv.write(comm);
      crack_csv.write(comm);
      if (!probe_points.empty())
        probe_csv.write(comm);
      output_time += seconds_since(t0);
    };

    const double K0 = restarting ? restored.run.K0 : solver.kinetic_energy();
    const double U0 = restarting ? restored.run.U0 : solver.strain_energy();
    // A floor for the balance's scale at the round-off level of the strain
    // energy, a sum of small differences of bond energies of order a (J): a
    // body at rest has K0 = U0 = W = 0 but for that noise.
    double bond_energy_scale = 0.;
    for (const double a : sim.lattice->arrays().edge_a)
      bond_energy_scale += std::abs(a);
    const double energy_floor =
      restarting ? restored.run.energy_floor :
                   1e-12 * Utilities::MPI::sum(bond_energy_scale, comm);
    double       max_relative_residual = restored.run.max_relative_residual;
    double       max_work              = restored.run.max_work;
    auto         energy_row = [&]() {
      const double K = solver.kinetic_energy(), U = solver.strain_energy(),
                   W = solver.external_work();
      const double residual = K + U - K0 - U0 - W;
      energy_csv.add_row({solver.time(), K, U, W, residual});
      max_work = std::max(max_work, std::abs(W));
      const double scale = std::max({std::abs(W), K0 + U0, energy_floor});
      max_relative_residual = std::max(max_relative_residual, std::abs(residual) / scale);
      return std::make_pair(residual, scale);
    };
    double last_crack_row_area = restored.run.last_crack_row_area;
    auto   crack_row           = [&]() {
      const auto &tip = tracker.tip();
      crack_csv.add_row({solver.time(),
                         tracker.area(),
                         double(tracker.n_overstretched()),
                         tracker.speed(),
                         tip[0],
                         tip[1],
                         tip[2],
                         tracker.front().position(),
                         tracker.front_speed(),
                         double(tracker.front().n_branches())});
      last_crack_row_area = tracker.area();
    };

    if (!restarting)
      {
        tracker.observe(solver.positions(), 0., 0);
        probe_row();
        energy_row();
        crack_row();
        write_output();
      }
    else
      {
        // the series and records as they were at the checkpoint: the files
        // are rewritten from them, later rows of the earlier run dropped
        tracker.set_state(restored.tracker);
        std::vector<io::CsvSeries *> series{&energy_csv,
                                            &crack_csv,
                                            &probe_csv};
        if (restored.series.size() != series.size())
          throw CheckpointError(
            "checkpoint '" + restart.restart_file + "' holds " +
            std::to_string(restored.series.size()) + " CSV series, expected " +
            std::to_string(series.size()));
        for (unsigned int k = 0; k < series.size(); ++k)
          {
            if (restored.series[k].columns != series[k]->column_names())
              throw CheckpointError("checkpoint '" + restart.restart_file +
                                    "': its CSV series " + std::to_string(k) +
                                    " has other columns");
            series[k]->set_rows(restored.series[k].rows);
          }
        if (vtu && restored.outputs.size() == 2)
          {
            vtu->restore(restored.outputs[0], same_partition);
            crack_vtu->restore(restored.outputs[1]);
          }
        energy_csv.write(comm);
        crack_csv.write(comm);
        if (!probe_points.empty())
          probe_csv.write(comm);
      }

    const unsigned int series = prm.output.series_interval;
    const unsigned int check  = prm.fracture.check_interval;
    const unsigned int vtu_steps =
      prm.output.output_time_interval > 0. ? 0 : prm.output.vtu_interval;
    const double dt_nominal       = watch.state().dt_nominal;
    double       next_output_time = restarting ? restored.run.next_output_time :
                                                 prm.output.output_time_interval;
    std::string  stop_reason;
    unsigned int last_series_step         = restored.run.last_series_step;
    double       fracture_s               = 0.;
    output_time                           = 0.; // of the loop only
    const auto         loop_start         = Clock::now();
    auto               last_progress      = loop_start;
    double             last_progress_t    = solver.time();
    const unsigned int first_step         = solver.step_number();
    unsigned int       last_progress_step = first_step;
    const double       t_end              = tp.end_time;

    // Checkpoints: every 'Every steps', every 'Every wall seconds' (rank 0's
    // clock decides) and at a stop signal to any rank: one collective per
    // step tells every rank.
    const auto     &cp = prm.checkpoint;
    io::StopSignals stop_signals;
    auto            last_checkpoint_clock = loop_start;
    unsigned int    n_checkpoints         = 0;
    std::string     last_checkpoint;
    double          checkpoint_s = 0.;
    int             stop_signal  = 0;
    const bool      root         = Utilities::MPI::this_mpi_process(comm) == 0;
    auto            write_checkpoint = [&]() {
      const auto     t0 = Clock::now();
      CheckpointData d;
      const auto &w = watch.state();
      d.solver  = solver.state();
      d.tracker = tracker.state();
      d.run     = {w.dt,
                   w.dt_nominal,
                   w.min_dt,
                   initial.dt,
                   K0,
                   U0,
                   energy_floor,
                   max_relative_residual,
                   max_work,
                   last_crack_row_area,
                   next_output_time,
                   w.n_reductions,
                   n_outputs,
                   last_output_step,
                   last_series_step,
                   w.warned_dt,
                   w.n_full_checks,
                   w.n_trips,
                   w.n_rollbacks,
                   w.n_backstop_finds};
      d.watch = solver.watch_arrays();
      for (const io::CsvSeries *c : {&energy_csv, &crack_csv, &probe_csv})
        d.series.push_back({c->column_names(), c->all_rows()});
      if (vtu) // (a background write finished: its step recorded)
        d.outputs = {vtu->records(), crack_vtu->records()};
      last_checkpoint = checkpoint.write(d, prm.output.directory, cp.keep);
      ++n_checkpoints;
      last_checkpoint_clock = Clock::now();
      checkpoint_s += seconds_since(t0);
      if (prm.output.verbosity >= 2 || stop_signals.received() != 0)
        log << "  step " << solver.step_number() << ": checkpoint "
            << last_checkpoint << " (" << seconds_since(t0) << " s)"
            << std::endl;
    };
    log << "  SIGTERM, SIGINT or SIGUSR1 to a clbc process (rank 0: pid "
        << ::getpid()
        << "), or SIGUSR1 to mpirun, writes a checkpoint at the next step and "
           "stops (repeats are ignored)"
        << std::endl;

    log << "  step        time (s)    steps/s   cell-steps/s   crack area (m^2)   ETA" << std::endl;
    while (solver.time() < t_end * (1. - 1e-12))
      {
        // the last step ends exactly at the end time
        const double dt        = watch.time_step();
        const double remaining = t_end - solver.time();
        const bool   last      = remaining <= dt * (1. + 1e-9);
        const unsigned int next = solver.step_number() + 1;
        const bool is_series = next % series == 0 || last;
        const bool is_output =
          last || (prm.output.write_vtu && (vtu_steps > 0 ?
                     next % vtu_steps == 0 :
                     solver.time() + (last ? remaining : dt) >=
                       next_output_time * (1. - 1e-12)));
        solver.keep_state();
        solver.set_time_step(last ? remaining : dt);
        solver.step(is_series || is_output);
        const unsigned int step = solver.step_number();
        const double       t    = solver.time();

        if (!solver.state_is_finite())
          {
            solver.roll_back();
            stop_reason = "a force, velocity or the external work became NaN "
                          "or infinite at step " +
                          std::to_string(step) + ", t = " +
                          fixed_format("%.6e", t) +
                          " s: the state of that step is not written (the last "
                          "state is step " +
                          std::to_string(solver.step_number()) +
                          "); reduce 'Time/Time step'";
            break;
          }
        const solvers::StepVerdict verdict = watch.check(solver);
        if (verdict == solvers::StepVerdict::retry)
          continue;
        if (verdict == solvers::StepVerdict::stop)
          {
            stop_reason = watch.stop_reason();
            break;
          }
        if (step % check == 0 || is_series || is_output)
          {
            const auto t0 = Clock::now();
            tracker.observe(solver.positions(), t, step);
            if (tracker.area() != last_crack_row_area && !is_series)
              crack_row();
            fracture_s += seconds_since(t0);
          }
        if (is_series)
          {
            last_series_step = step;
            crack_row();
            probe_row();
            const auto [residual, scale] = energy_row();
            if (tp.max_energy_growth > 0. && residual > tp.max_energy_growth * scale)
              {
                stop_reason = "the energy balance residual K + U - K0 - U0 - W_ext = " +
                              fixed_format("%.3e", residual) + " J exceeds " +
                              fixed_format("%g", tp.max_energy_growth) +
                              " ('Time/Max energy growth') of " +
                              fixed_format("%.3e", scale) + " J at step " +
                              std::to_string(step) + ", t = " +
                              fixed_format("%.6e", t) +
                              " s: energy is being created (an instability)";
                break;
              }
          }
        if (is_output)
          {
            write_output();
            if (vtu_steps == 0)
              while (next_output_time <= t * (1. + 1e-12))
                next_output_time += prm.output.output_time_interval;
          }
        // Progress lines write the CSVs (collectively): the wall clock of
        // rank 0 decides for all, or ranks would part ways.
        const double since = seconds_since(last_progress);
        bool         progress = last;
        if (is_series && !last)
          progress = Utilities::MPI::broadcast(
            comm, since >= prm.output.progress_interval, 0);
        if (progress)
          {
            const double rate = (step - last_progress_step) / std::max(since, 1e-9);
            const double sim_rate = (t - last_progress_t) / std::max(since, 1e-9);
            const double eta      = (t_end - t) / std::max(sim_rate, 1e-300);
            log << "  " << std::setw(7) << step << "  " << std::scientific
                << std::setprecision(4) << t << std::defaultfloat << "  "
                << std::setw(9) << std::setprecision(4) << rate << "  "
                << std::setw(12) << std::setprecision(4) << rate * n_cells
                << "   " << std::setw(14) << std::setprecision(4)
                << tracker.area() << "   " << std::setprecision(3) << eta
                << " s" << (watch.time_step() < dt_nominal ? "  (dt " + fixed_format("%.3g", watch.time_step()) + " s)" : std::string())
                << std::endl;
            const auto t0 = Clock::now();
            energy_csv.write(comm);
            crack_csv.write(comm);
            if (!probe_points.empty())
              probe_csv.write(comm);
            output_time += seconds_since(t0);
            last_progress      = Clock::now();
            last_progress_step = step;
            last_progress_t    = t;
          }

        int due[3] = {cp.every_steps > 0 && step % cp.every_steps == 0,
                      root && cp.every_wall_seconds > 0. &&
                        seconds_since(last_checkpoint_clock) >=
                          cp.every_wall_seconds,
                      io::StopSignals::received()};
        MPI_Allreduce(MPI_IN_PLACE, due, 3, MPI_INT, MPI_MAX, comm);
        // (a signal at the last step: the run is complete anyway)
        if (due[0] || ((due[1] || due[2]) && !last))
          write_checkpoint();
        if (due[2] && !last)
          {
            stop_signal = due[2];
            stop_reason =
              std::string("stopped by ") + io::StopSignals::name(stop_signal) +
              " at step " + std::to_string(step) +
              ", t = " + fixed_format("%.6e", t) + " s; the state is in " +
              last_checkpoint + ": continue with clbc --restart " +
              last_checkpoint + " and the same input";
            break;
          }
      }
    const double loop_s     = seconds_since(loop_start);
    const double stepping_s = loop_s - output_time - fracture_s - checkpoint_s;
    const bool   completed  = stop_reason.empty();
    if (!completed)
      log << "  stopped: " << stop_reason << std::endl;
    // the last state (when the loop ended before writing it), unless it is
    // not finite, or the run goes on from a checkpoint of it
    if (solver.state_is_finite() && last_output_step != solver.step_number() &&
        stop_signal == 0)
      {
        if (solver.step_number() != last_series_step)
          {
            solver.update_strain_energy();
            tracker.observe(solver.positions(), solver.time(), solver.step_number());
            crack_row();
            probe_row();
            energy_row();
          }
        write_output();
      }
    else
      {
        energy_csv.write(comm);
        crack_csv.write(comm);
        if (!probe_points.empty())
          probe_csv.write(comm);
      }
    if (vtu) // the records of the last output written in the background
      {
        const auto t0 = Clock::now();
        vtu->finish();
        crack_vtu->finish();
        output_time += seconds_since(t0);
      }

    // the crack face's roughness, from the facets of the last observation
    double rms_roughness = 0.;
    {
      const auto windows = tracker.front().roughness(tracker.facets(), rms_roughness);
      io::CsvSeries roughness_csv(prm.output.directory + "/roughness.csv",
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

    // results
    const unsigned int steps   = solver.step_number();
    const unsigned int steps_here        = steps - first_step;
    const double       n_ranks = Utilities::MPI::n_mpi_processes(comm);
    const auto        &tm      = solver.timings();
    results["time_step"]                 = dt_nominal;
    results["min_time_step"]             = watch.state().min_dt;
    results["final_time_step"]           = watch.time_step();
    results["n_time_step_reductions"]    = watch.state().n_reductions;
    results["n_stability_checks"]        = watch.state().n_full_checks;
    results["n_stability_trips"]         = watch.state().n_trips;
    results["n_steps_rolled_back"]       = watch.state().n_rollbacks;
    results["n_stability_backstop_finds"] = watch.state().n_backstop_finds;
    results["stable_time_step_initial"]  = initial.dt;
    results["n_time_steps"]              = steps;
    results["end_time"]                  = tp.end_time;
    results["time_reached"]              = solver.time();
    results["end_time_reached"]          = completed;
    results["stop_reason"]               = completed ? std::string("") : stop_reason;
    results["rayleigh_wave_speed"]       = c_R;
    results["crack_initiated"]           = tracker.initiated();
    if (tracker.initiated())
      {
        const auto &p = tracker.initiation_position();
        results["crack_initiation_time"]     = tracker.initiation_time();
        results["crack_initiation_position"] = std::vector<double>{p[0], p[1], p[2]};
      }
    else
      {
        results["crack_initiation_time"]     = nullptr;
        results["crack_initiation_position"] = nullptr;
      }
    results["final_crack_area"]            = tracker.area();
    results["final_overstretched_cells"]   = tracker.n_overstretched();
    results["max_crack_speed"]             = tracker.max_speed();
    results["max_crack_speed_over_rayleigh"] = tracker.max_speed() / c_R;
    // the 15-step speed is noisy (cells enter and leave the over-stretched
    // set); the mean from initiation to the end is the steadier figure
    const double mean_speed =
      tracker.initiated() && solver.time() > tracker.initiation_time() ?
        tracker.area() / (solver.time() - tracker.initiation_time()) /
          prm.fracture.thickness :
        0.;
    const auto &front = tracker.front().state();
    results["max_front_speed"]               = tracker.max_front_speed();
    results["max_front_speed_over_rayleigh"] = tracker.max_front_speed() / c_R;
    results["max_branches"]                  = front.max_branches;
    if (!std::isnan(front.first_branch_time))
      {
        const auto &p = front.first_branch_position;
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
    results["branch_section_width"] = tracker.front().section_width();
    results["branch_section_lag"]   = tracker.front().section_lag();
    results["min_branch_width"]     = tracker.front().min_branch_width();
    results["roughness_window"]     = tracker.front().roughness_window();
    results["mean_crack_speed"]              = mean_speed;
    results["mean_crack_speed_over_rayleigh"] = mean_speed / c_R;
    results["final_kinetic_energy"]        = solver.kinetic_energy();
    results["final_strain_energy"]         = solver.strain_energy();
    results["final_external_work"]         = solver.external_work();
    results["max_energy_residual_relative"] = max_relative_residual;
    results["ns_per_cell_step"] =
      steps_here > 0 ? 1e9 * stepping_s * n_ranks / (n_cells * steps_here) : 0.;
    results["stepping_wall_time_s"] = stepping_s;
    results["n_vtu_outputs"]        = n_outputs;
    results["interrupted"]          = stop_signal != 0;
    results["checkpoints_written"]  = n_checkpoints;
    results["last_checkpoint"] =
      last_checkpoint.empty() ? io::Json(nullptr) : io::Json(last_checkpoint);
    auto &times = results["timings_rank0"];
    times["forces_s"]        = tm.forces;
    times["communication_s"] = tm.communication;
    times["update_s"]        = tm.update;
    times["stability_checks_s"] = tm.stability;
    times["fracture_s"]      = fracture_s;
    times["output_s"]        = output_time;
    times["checkpoint_s"]       = checkpoint_s;
    times["loop_s"]          = loop_s;

    regression.emplace_back("n_time_steps", std::to_string(steps));
    regression.emplace_back("crack_initiated", tracker.initiated() ? "yes" : "no");
    log << "  " << steps_here << " steps in " << loop_s << " s ("
        << results["ns_per_cell_step"].get<double>()
        << " ns per cell-step and core, output excluded); crack "
        << (tracker.initiated() ?
              "initiated at t = " +
                fixed_format("%.4e", tracker.initiation_time()) + " s at " +
                describe_point(tracker.initiation_position()) :
              std::string("not initiated"))
        << "; final crack area " << tracker.area() << " m^2, max speed "
        << tracker.max_speed() << " m/s (" << tracker.max_speed() / c_R
        << " c_R); "
        << (tracker.max_front_speed() > c_R ?
              // a front moves by whole cells between crack checks: over a
              // few checks its estimate can pass c_R, which no crack does
              "front speed not resolved (its estimate reached " +
                fixed_format("%.3g", tracker.max_front_speed() / c_R) +
                " c_R, above c_R: the front advances by whole cells between "
                "crack checks, 'Fracture/Check interval')" :
              "front speed up to " +
                fixed_format("%.3g", tracker.max_front_speed() / c_R) + " c_R")
        << "; "
        << (std::isnan(front.first_branch_time) ?
              std::string("no branch") :
              "first branch at t = " +
                fixed_format("%.4e", front.first_branch_time) + " s at " +
                describe_point(front.first_branch_position) + ", up to " +
                std::to_string(front.max_branches) + " branches")
        << std::endl;
    return completed;
  }
} // namespace clbc::problems
