// What watches a dynamic run (ASPECT's postprocessors): the crack
// bookkeeping, the energy balance, the probes, the field and crack-surface
// output, the progress report and the checkpoints, behind one interface. The time loop
// (dynamic_fracture.cc) owns time, the stability watch and the roll-back:
// observers see kept states only, never change the forces, and none needs to
// know another (the field output reads the crack tracker's facets through a
// reference given at construction).
#ifndef clbc_problems_run_observer_h
#define clbc_problems_run_observer_h

#include <clbc/io/summary.h>
#include <clbc/problems/checkpoint.h>
#include <clbc/solvers/explicit_solver.h>

#include <string>

namespace clbc::problems
{
  /// A kept state and what is due at it.
  struct StepState
  {
    const solvers::ExplicitSolver &solver;
    /// 'Output/Series interval' step, the last step, the initial and the
    /// final state: a row of every series (the strain energy was evaluated)
    bool series;
    /// a field-output step (and the initial and final state)
    bool output;
    /// the final state when the loop ended on a series step: observed
    /// already, only the output is due
    bool repeat = false;
    /// a step of the time loop (not the initial or final state), and the
    /// one that reaches the end time
    bool loop = false;
    bool last = false;
  };

  class RunObserver
  {
  public:
    virtual ~RunObserver() = default;

    /// A kept state (collective). Returns why the run must stop, or "".
    virtual std::string
    observe(const StepState &state) = 0;

    /// Writes its files now (collective): at output steps, progress lines
    /// and the end, so that a user watching a long run sees them grow.
    virtual void
    write_files()
    {}

    /// Its part of a checkpoint, and of a restart (collective).
    virtual void
    save(CheckpointData &) const
    {}
    virtual void
    restore(const CheckpointData &, bool /*same_partition*/)
    {}

    /// After the last state: files that only the end has, and its keys of
    /// summary.json.
    virtual void
    finish(const solvers::ExplicitSolver & /*solver*/, io::Json & /*results*/)
    {}

    /// Wall time (s, this rank) spent in observe() and write_files().
    double seconds = 0.;
  };
} // namespace clbc::problems

#endif
