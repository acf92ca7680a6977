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
        const bool          background = prm.write_in_background;
        const std::uint64_t n_cells    = lattice.layout()
                                        .dof_handler()
                                        .get_triangulation()
                                        .n_global_active_cells();
        vtu = std::make_unique<io::FieldOutput>(prm, comm, n_cells, background);
        crack_vtu = std::make_unique<io::CrackSurfaceOutput>(prm,
                                                             comm,
                                                             n_cells,
                                                             background);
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
    const auto  t0     = Clock::now();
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
  FieldOutputObserver::restore(const CheckpointData &d,
                               const bool            same_partition)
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
} // namespace clbc::problems
