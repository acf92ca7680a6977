#include <clbc/loads/dynamic_loads.h>
#include <clbc/problems/checkpoint.h>
#include <clbc/problems/dynamic_fracture.h>
#include <clbc/problems/observer_helpers.h>
#include <clbc/problems/run_observers.h>
#include <clbc/solvers/explicit_solver.h>
#include <clbc/solvers/stability_watch.h>
#include <clbc/utilities/agreed_error.h>
#include <clbc/model/stable_time_step.h>

#include <deal.II/base/mpi.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <limits>
#include <sstream>

namespace clbc::problems
{
  using namespace dealii;

  namespace
  {
    using internal::Clock;
    using internal::seconds_since;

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
        dt         = restored.run.watch.dt;
        solver.set_state(restored.solver);
        n_steps_total =
          solver.step_number() +
          static_cast<unsigned int>(std::ceil(
            std::max(tp.end_time - solver.time(), 0.) / dt * (1. - 1e-12)));
      }
    else
      dt = start_time_step(solver, tp, log, initial, n_steps_total);
    // the stable-step watch, its sensitivity the largest of the potentials';
    // a post-peak stretch s < 1 steepens the law there by 1 / s
    double sensitivity = 0.;
    std::visit(
      [&](const auto &pots) {
        for (unsigned int g = 0; g < pots.size(); ++g)
          {
            const double s_min = sim.lattice->min_stretch_scale(g);
            sensitivity =
              std::max(sensitivity,
                       model::compression_sensitivity(pots[g]) /
                         std::min(1., s_min));
          }
      },
      sim.lattice->potentials());
    solvers::StabilityWatch watch(tp, sensitivity, prm.output.verbosity, log);
    if (restarting)
      {
        solver.set_watch_arrays(restored.watch);
        watch.start(solver, restored.run.watch, !restored.watch.w2.empty());
      }
    else
      watch.start(solver, dt); // the bounds of start_time_step()'s estimate
    const double n_cells = sim.mesh_info.n_cells;
    log << "  time step " << dt << " s (stable estimate " << initial.dt
        << " s), " << n_steps_total << " steps to " << tp.end_time << " s"
        << (tp.adapt ? " (more if the stable step falls)" : "")
        << std::endl;

    const auto &material = sim.lattice->materials();
    double      c_R      = material.front().rayleigh_wave_speed();
    for (const auto &m : material)
      c_R = std::min(c_R, m.rayleigh_wave_speed());

    // what watches the run
    CrackObserver crack(
      *sim.lattice, prm.fracture, prm.output.directory, c_R, comm);
    const auto   &tracker = crack.tracker();
    EnergyBalance energy(*sim.lattice,
                         tracker,
                         solver,
                         tp.max_energy_growth,
                         prm.output.directory,
                         comm);
    ProbeSeries         probes(*sim.layout,
                       prm.output.probe_points,
                       prm.output.directory,
                       comm);
    FieldOutputObserver field(*sim.lattice, tracker, prm.output, comm);
    ProgressReport      progress(log,
                            tracker,
                            prm.output.progress_interval,
                            n_cells,
                            tp.end_time,
                            watch,
                            comm);
    unsigned int last_series_step = restored.run.last_series_step;
    // in this order: the field output draws the facets the tracker found,
    // the checkpoint holds what all others saw
    std::vector<RunObserver *> observers{
      &crack, &probes, &energy, &field, &progress};
    CheckpointObserver checkpoints(checkpoint,
                                   prm.checkpoint,
                                   prm.output.directory,
                                   prm.output.verbosity,
                                   log,
                                   watch,
                                   initial.dt,
                                   last_series_step,
                                   observers,
                                   comm);
    observers.push_back(&checkpoints);
    double     series_time = 0.; // writing the series files
    const auto write_files = [&]() {
      const auto t0 = Clock::now();
      for (RunObserver *o : observers)
        o->write_files();
      series_time += seconds_since(t0);
    };
    // all observers, until one says the run must stop
    const auto observe = [&](const StepState &state) {
      for (RunObserver *o : observers)
        if (std::string why = o->observe(state); !why.empty())
          return why;
      return std::string();
    };

    if (!restarting)
      {
        observe({solver, true, true});
        write_files();
      }
    else
      {
        // the series and records as they were at the checkpoint: the files
        // are rewritten from them, later rows of the earlier run dropped
        for (RunObserver *o : observers)
          o->restore(restored, same_partition);
        write_files();
      }

    const unsigned int series = prm.output.series_interval;
    const double       dt_nominal       = watch.state().dt_nominal;
    std::string        stop_reason;
    // the totals at the loop's start: the loop's shares are what they grow
    // by in it (the initial and final states' output and forces are not in
    // it)
    const solvers::ExplicitTimings tm0 = solver.timings();
    const double series0 = series_time, field0 = field.seconds,
                 crack0 = crack.seconds, checkpoint0 = checkpoints.seconds;
    const auto         loop_start       = Clock::now();
    const unsigned int first_step       = solver.step_number();
    const double       t_end            = tp.end_time;
    progress.start(first_step, solver.time());

    // The time loop: a step, the watch keeps it or takes it again, the
    // observers see it, a checkpoint when one is due.
    log << "  step        time (s)    steps/s   cell-steps/s   crack area (m^2)   ETA" << std::endl;
    while (solver.time() < t_end * (1. - 1e-12))
      {
        // the last step ends exactly at the end time
        const double       dt        = watch.time_step();
        const double       remaining = t_end - solver.time();
        const bool         last      = remaining <= dt * (1. + 1e-9);
        const double       step_dt   = last ? remaining : dt;
        const unsigned int next      = solver.step_number() + 1;
        const bool is_series = next % series == 0 || last;
        const bool is_output =
          field.due(next, solver.time() + step_dt, last);
        // the crack candidates listed by the force pass where they are read
        sim.lattice->list_crack_candidates(
          crack.scans(next, is_series, is_output));
        solver.keep_state();
        solver.set_time_step(step_dt);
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

        if (is_series)
          last_series_step = step;
        StepState state{solver, is_series, is_output};
        state.loop  = true;
        state.last  = last;
        stop_reason = observe(state);
        if (!stop_reason.empty())
          break;
        if (field.wrote() || progress.printed())
          write_files();
      }
    // The stepping: the whole loop (forces, crack bookkeeping, stability
    // watch, loads, communication, series output) but the field output and
    // checkpoints, both timed inside it, so that it cannot be negative (but
    // for rounding). Output before or after the loop is no part of it.
    const double loop_s       = seconds_since(loop_start);
    const double field_loop_s = field.seconds - field0;
    const double stepping_s =
      std::max(0., loop_s - field_loop_s - (checkpoints.seconds - checkpoint0));
    const double series_loop_s = series_time - series0;
    const bool completed = stop_reason.empty();
    if (!completed)
      log << "  stopped: " << stop_reason << std::endl;
    // the last state (when the loop ended before writing it), unless it is
    // not finite, or the run goes on from a checkpoint of it
    if (solver.state_is_finite() && field.last_output_step() != solver.step_number() &&
        !checkpoints.interrupted())
      {
        StepState state{solver, true, true};
        if (solver.step_number() != last_series_step)
          solver.update_strain_energy();
        else // observed already: the output only
          state.series = false, state.repeat = true;
        observe(state); // (a reason to stop: the run has ended anyway)
      }
    write_files();

    // results
    const unsigned int steps      = solver.step_number();
    const unsigned int steps_here = steps - first_step;
    const double       n_ranks    = Utilities::MPI::n_mpi_processes(comm);
    const auto        &tm1        = solver.timings();
    results["time_step"]                  = dt_nominal;
    results["min_time_step"]              = watch.state().min_dt;
    results["final_time_step"]            = watch.time_step();
    results["n_time_step_reductions"]     = watch.state().n_reductions;
    results["n_stability_checks"]         = watch.state().n_full_checks;
    results["n_stability_trips"]          = watch.state().n_trips;
    results["n_steps_rolled_back"]        = watch.state().n_rollbacks;
    results["n_stability_backstop_finds"] = watch.state().n_backstop_finds;
    // the cells the trips gave a full bound, over all ranks (since this
    // run's start: a restart counts from its checkpoint)
    results["n_cells_rechecked"] =
      Utilities::MPI::sum(solver.n_cells_rechecked(), comm);
    // (this invocation's, as the cells rechecked)
    results["n_stability_checks_skipped"] =
      watch.state().n_growth_checks_skipped;
    results["stable_time_step_initial"]   = initial.dt;
    results["n_time_steps"]               = steps;
    results["end_time"]                   = tp.end_time;
    results["time_reached"]               = solver.time();
    results["end_time_reached"]           = completed;
    results["stop_reason"] = completed ? std::string("") : stop_reason;
    results["rayleigh_wave_speed"] = c_R;
    field.finish(solver, results); // (background writes done)
    crack.finish(solver, results);
    results["final_kinetic_energy"] = solver.kinetic_energy();
    results["final_strain_energy"]  = solver.strain_energy();
    results["final_external_work"]  = solver.external_work();
    energy.finish(solver, results);
    results["ns_per_cell_step"] =
      steps_here > 0 ? 1e9 * stepping_s * n_ranks / (n_cells * steps_here) : 0.;
    results["stepping_wall_time_s"] = stepping_s;
    checkpoints.finish(solver, results);
    auto &times                 = results["timings_rank0"];
    // the stepping's parts (in the loop), then the output and checkpoints
    // of this invocation and the whole loop
    times["forces_s"]           = tm1.forces - tm0.forces;
    times["communication_s"]    = tm1.communication - tm0.communication;
    times["update_s"]           = tm1.update - tm0.update;
    times["stability_checks_s"] = tm1.stability - tm0.stability;
    times["loads_s"]            = tm1.loads - tm0.loads;
    times["fracture_s"]         = crack.seconds - crack0;
    times["series_output_s"]    = series_loop_s;
    times["output_s"]           = series_time + field.seconds;
    times["checkpoint_s"]       = checkpoints.seconds;
    times["loop_s"]             = loop_s;
    // the same on the rank that spent longest in each (a rank waiting in a
    // collective for another shows the wait as its own time: compare the
    // two to see where the ranks are out of balance)
    {
      std::vector<std::string> keys;
      std::vector<double>      values;
      for (const auto &[key, value] : times.items())
        keys.push_back(key), values.push_back(value.get<double>());
      MPI_Allreduce(MPI_IN_PLACE,
                    values.data(),
                    static_cast<int>(values.size()),
                    MPI_DOUBLE,
                    MPI_MAX,
                    comm);
      auto &max_times = results["timings_max_over_ranks"];
      for (unsigned int k = 0; k < keys.size(); ++k)
        max_times[keys[k]] = values[k];
    }
    const auto &front           = tracker.front().state();

    regression.emplace_back("n_time_steps", std::to_string(steps));
    regression.emplace_back("crack_initiated", tracker.initiated() ? "yes" : "no");
    log << "  " << steps_here << " steps in " << loop_s << " s ("
        << results["ns_per_cell_step"].get<double>()
        << " ns per cell-step and core, field output and checkpoints "
           "excluded); crack "
        << (tracker.initiated() ?
              "initiated at t = " +
                fixed_format("%.4e", tracker.initiation_time()) + " s at " +
                describe_point(tracker.initiation_position()) :
              std::string("not initiated"))
        << "; final crack area " << tracker.area() << " m^2, max speed "
        << tracker.max_speed() << " m/s (" << tracker.max_speed() / c_R
        << " c_R); "
        // the 15-step front speed jumps by whole cells (it can pass c_R);
        // the figures a reader can take are fitted to the front's track
        << "front speed (main crack, smoothed over "
        << fixed_format("%.3g", 1e6 * tracker.smoothing_time()) << " us) up to "
        << fixed_format("%.3g", tracker.max_smoothed_front_speed() / c_R)
        << " c_R, "
        << (std::isnan(tracker.speed_before_first_branch()) ?
              std::string("not measured") :
              fixed_format("%.3g", tracker.speed_before_first_branch() / c_R) +
                " c_R")
        << " before the first branch; " << tracker.n_sites() << " crack site"
        << (tracker.n_sites() == 1 ? "" : "s") << "; "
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
